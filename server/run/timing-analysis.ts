import type { WorkloadManifest } from '../../schemas/manifest.js';
import { bootstrapCi, median, relativeHalfWidth, summarize, type BootstrapCi, type Summary } from '../stats/statistics.js';
import type { Measurement } from './measure.js';
import { armTimes, pairedDeltas, type TimedSample } from './sampling-plan.js';

export interface TimingAnalysis {
  arms: { name: string; summary: Summary | null }[];
  delta: { metric: string; baseline: string; candidate: string; pairs: number; ci: BootstrapCi | null } | null;
  missingTimestamps: number;
  gpuMsSum: number;
  efficiency: number;
  /** Precision reached by the statistic sampling was driven by. */
  achieved: { relativeHalfWidth: number; halfWidthMs: number } | null;
}

/** Final statistics with the full bootstrap; the same seed as the manifest, so reruns agree. */
export function analyseTiming(m: Measurement, manifest: WorkloadManifest): TimingAnalysis {
  const samples = m.samples as TimedSample[];
  const seed = manifest.seed;
  const confidence = manifest.framePolicy.confidence;
  const arms = m.build.arms.map((a) => {
    const times = armTimes(samples, a.name);
    return { name: a.name, summary: times.length > 0 ? summarize(times, seed) : null };
  });
  let delta: TimingAnalysis['delta'] = null;
  let driven: BootstrapCi | null = null;
  if (manifest.comparison) {
    const { baseline, candidate, metric } = manifest.comparison;
    const deltas = pairedDeltas(samples, baseline.name, candidate.name);
    const ci = deltas.length > 0 ? bootstrapCi(deltas, median, { seed, confidence }) : null;
    delta = { metric, baseline: baseline.name, candidate: candidate.name, pairs: deltas.length, ci };
    driven = ci;
  } else {
    const times = armTimes(samples, m.build.arms[0]!.name);
    driven = times.length > 0 ? bootstrapCi(times, median, { seed, confidence }) : null;
  }
  const gpuMsSum = m.samples.reduce((s, x) => s + (x.gpuMs ?? 0), 0);
  return {
    arms,
    delta,
    missingTimestamps: m.samples.filter((s) => s.gpuMs === null).length,
    gpuMsSum,
    efficiency: m.samplingWallMs > 0 ? gpuMsSum / m.samplingWallMs : NaN,
    achieved: driven ? { relativeHalfWidth: relativeHalfWidth(driven), halfWidthMs: (driven.high - driven.low) / 2 } : null,
  };
}
