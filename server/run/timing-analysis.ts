import { resolveFramePolicy, type WorkloadManifest } from '../../schemas/manifest.js';
import { bootstrapCi, median, relativeHalfWidth, summarize, type BootstrapCi, type Summary } from '../stats/statistics.js';
import type { GroupStop, Measurement } from './measure.js';
import { armTimes, groupValues, type TimedSample } from './sampling-plan.js';

export interface GroupTiming {
  metric: string;
  baseline: string | null;
  candidate: string;
  /** Paired deltas for a pair, frame times for a single arm. */
  n: number;
  ci: BootstrapCi | null;
  stop: GroupStop;
  achieved: { relativeHalfWidth: number; halfWidthMs: number } | null;
}

export interface TimingAnalysis {
  arms: { name: string; summary: Summary | null }[];
  groups: GroupTiming[];
  missingTimestamps: number;
  gpuMsSum: number;
  efficiency: number;
}

/** Final statistics with the full bootstrap; seeded by the manifest, so reruns agree. */
export function analyseTiming(m: Measurement, manifest: WorkloadManifest): TimingAnalysis {
  const samples = m.samples as TimedSample[];
  const seed = manifest.seed;
  const { confidence } = resolveFramePolicy(manifest.framePolicy);
  const arms = m.plan.arms
    .filter((a) => a.timed)
    .map((a) => {
      const times = armTimes(samples, a.name);
      return { name: a.name, summary: times.length > 0 ? summarize(times, seed) : null };
    });
  const groups = m.groups.map((g, i) => {
    const values = groupValues(samples, i, g);
    const ci = values.length > 0 ? bootstrapCi(values, median, { seed, confidence }) : null;
    return {
      metric: g.metric,
      baseline: g.baseline,
      candidate: g.candidate,
      n: values.length,
      ci,
      stop: m.stop.groups[i]!,
      achieved: ci ? { relativeHalfWidth: relativeHalfWidth(ci), halfWidthMs: (ci.high - ci.low) / 2 } : null,
    };
  });
  const gpuMsSum = m.samples.reduce((s, x) => s + (x.gpuMs ?? 0), 0);
  return {
    arms,
    groups,
    missingTimestamps: m.samples.filter((s) => s.gpuMs === null).length,
    gpuMsSum,
    efficiency: m.samplingWallMs > 0 ? gpuMsSum / m.samplingWallMs : NaN,
  };
}
