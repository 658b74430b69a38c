import { readFile } from 'node:fs/promises';
import path from 'node:path';
import type { PerformanceEnvelope } from '../../schemas/bundle-files.js';
import { type ResolvedFramePolicy, WorkloadManifest } from '../../schemas/manifest.js';
import { readBundleFile } from '../bundle/bundle-file.js';
import { sha256 } from '../bundle/digest.js';
import type { StopReason, TimingGroup } from '../measurement.js';
import { clopperPearson } from '../stats/confidence-sequence.js';
import { median } from '../stats/statistics.js';
import { groupValues, type TimedSample } from './sampling-plan.js';
import { groupMde } from './timing-analysis.js';

/** The paired statistic of an A/A run: identical arms a and b. */
export const AA_GROUP: TimingGroup = {
  metric: 'aa',
  baseline: 'a',
  candidate: 'b',
  thresholds: [
    { comparison: '>', value: 0 },
    { comparison: '<', value: 0 },
  ],
};

/**
 * The A/A manifest of a workload: its measured arm (the comparison's candidate, else the graph's
 * own features) against an identical copy, gated both ways on the paired delta, so that any
 * decided gate is a false decision. Run i draws its round orders from seed + i, so runs differ.
 */
export function aaManifest(m: WorkloadManifest, run: number): WorkloadManifest {
  const arm = m.comparison?.candidate ?? { name: 'main', features: m.features };
  const { sweep: _sweep, extremes: _extremes, requires: _requires, calibration: _calibration, comparison: _comparison, ...rest } = m;
  const gate = (id: string, comparison: '>' | '<') => ({
    id,
    claim: 'gpuAttribution' as const,
    metric: `timing.${AA_GROUP.metric}`,
    comparison,
    threshold: {
      value: 0,
      unit: 'ms',
      label: 'Gated' as const,
      source: 'A/A self-check: the arms are identical, so deciding this gate either way is a false decision',
    },
  });
  return WorkloadManifest.parse({
    ...rest,
    id: `${m.id}-aa`.slice(0, 80),
    title: `A/A self-check of ${m.id}: arm ${arm.name} against itself`,
    seed: (m.seed + run) >>> 0,
    comparison: { metric: AA_GROUP.metric, baseline: { ...arm, name: AA_GROUP.baseline }, candidate: { ...arm, name: AA_GROUP.candidate } },
    gates: [gate('aa-b-slower', '>'), gate('aa-b-faster', '<')],
  });
}

/** What calibration reads back from one A/A bundle's own files. */
export interface AaRun {
  bundleId: string;
  dir: string;
  envelopeSha256: string;
  decided: boolean;
  stop: StopReason;
  framesPerArm: number;
  estimate: number | undefined;
  units: number[];
  positionEffectMs: (number | undefined)[];
  framePolicy: PerformanceEnvelope['framePolicy'];
}

/** Decided when the reported interval excludes 0; an absent end is unbounded. */
export function intervalExcludesZero(stat: PerformanceEnvelope['statistics'][number]): boolean {
  const i = stat.interval;
  return i !== undefined && ((i.low !== undefined && i.low.value > 0) || (i.high !== undefined && i.high.value < 0));
}

/** Read one A/A bundle: its interval and stop from performance-envelope.json, its round deltas re-derived from frame-trace.json. */
export async function readAaRun(dir: string): Promise<AaRun> {
  const perf = await readBundleFile(dir, 'performance-envelope.json');
  const trace = await readBundleFile(dir, 'frame-trace.json');
  const stat = perf.statistics.find((s) => s.metric === AA_GROUP.metric);
  if (!stat) throw new Error(`${dir}: performance-envelope.json has no ${AA_GROUP.metric} statistic`);
  const samples: TimedSample[] = trace.samples.map((s) => ({
    arm: s.arm,
    group: s.group.value,
    round: s.round.value,
    position: s.position.value,
    gpuMs: s.gpuMs?.value ?? null,
  }));
  return {
    bundleId: perf.bundleId,
    dir,
    envelopeSha256: sha256(await readFile(path.join(dir, 'evidence-manifest.json'))),
    decided: intervalExcludesZero(stat),
    stop: stat.stop,
    framesPerArm: stat.framesPerArm.value,
    estimate: stat.estimate?.value,
    units: groupValues(samples, 0, AA_GROUP),
    positionEffectMs: [0, 1, 2, 3].map((p) => stat.positionEffect.find((e) => e.position.value === p)?.ms.value),
    framePolicy: perf.framePolicy,
  };
}

/** Frame counts the MDE table covers: doubling from the minimum to four times the cap, the cap itself included. */
export function mdeFrameCounts(policy: ResolvedFramePolicy): number[] {
  const counts = new Set<number>([policy.maxSamples]);
  for (let f = Math.max(2, policy.minSamples); f <= 4 * policy.maxSamples; f *= 2) counts.add(f);
  return [...counts].sort((a, b) => a - b);
}

export interface CalibrationSummary {
  runs: number;
  falseDecisions: number;
  rate: number;
  interval: { low: number; high: number };
  nominal: number;
  positionEffectMs: { position: number; ms: number }[];
  mde: { framesPerArm: number; ms: number }[];
}

/**
 * The self-check's numbers: false decisions among the runs with an exact binomial interval at the
 * manifest's confidence, the median position effect over runs, and the MDE per frame count from
 * every run's round deltas about that run's own median (pooled, so drift between runs does not
 * widen it).
 */
export function calibrationSummary(runs: readonly AaRun[], policy: ResolvedFramePolicy): CalibrationSummary {
  const falseDecisions = runs.filter((r) => r.decided).length;
  const pooled = runs.flatMap((r) => {
    const m = r.units.length > 0 ? median(r.units) : 0;
    return r.units.map((u) => u - m);
  });
  const positionEffectMs = [0, 1, 2, 3].flatMap((position) => {
    const xs = runs.map((r) => r.positionEffectMs[position]).filter((v): v is number => v !== undefined);
    return xs.length > 0 ? [{ position, ms: median(xs) }] : [];
  });
  return {
    runs: runs.length,
    falseDecisions,
    rate: falseDecisions / runs.length,
    interval: clopperPearson(falseDecisions, runs.length, policy.confidence),
    nominal: 1 - policy.confidence,
    positionEffectMs,
    mde: mdeFrameCounts(policy).map((framesPerArm) => ({ framesPerArm, ms: groupMde(pooled, AA_GROUP, framesPerArm, policy) })),
  };
}
