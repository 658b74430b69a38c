import { resolveFramePolicy, type FramePolicy, type WorkloadManifest } from '../../schemas/manifest.js';
import { medianConfidenceSequence, minimumDetectableEffect, type MedianSequenceInterval } from '../stats/confidence-sequence.js';
import { coefficientOfVariation, mean, quantile, relativeHalfWidth } from '../stats/statistics.js';
import type { GroupStop, Measurement } from './measure.js';
import { armTimes, framesPerArmPerRound, groupValues, positionEffect, type TimedSample, type TimingGroup } from './sampling-plan.js';

/** The power a minimum detectable effect is stated at (the usual 80%, Cohen 1988). */
export const MDE_POWER = 0.8;

export interface ArmSummary {
  n: number;
  mean: number;
  p50: number;
  p95: number;
  min: number;
  max: number;
  cv: number;
  /** The median's confidence sequence at the manifest's confidence. */
  medianCi: MedianSequenceInterval;
}

export interface GroupTiming {
  metric: string;
  baseline: string | null;
  candidate: string;
  /** Round deltas for a pair, frame times for a single arm. */
  n: number;
  /** The interval the stop was decided on (absent when no unit was measured). */
  ci: MedianSequenceInterval | null;
  stop: GroupStop;
  achieved: { relativeHalfWidth: number; halfWidthMs: number } | null;
  /** Median excess of each place in the round over the round mean (ms), NaN where no round was complete. */
  positionEffectMs: number[];
  /** Minimum detectable effect at the run's frames per arm and at multiples of it (ms, Infinity where none is decidable). */
  mde: { framesPerArm: number; ms: number }[];
}

export interface TimingAnalysis {
  arms: { name: string; summary: ArmSummary | null }[];
  groups: GroupTiming[];
  missingTimestamps: number;
  gpuMsSum: number;
  efficiency: number;
}

/** Frame times of one arm: descriptive statistics and the median's confidence sequence. */
export function armSummary(times: readonly number[], policy: FramePolicy): ArmSummary {
  return {
    n: times.length,
    mean: mean(times),
    p50: quantile(times, 0.5),
    p95: quantile(times, 0.95),
    min: quantile(times, 0),
    max: quantile(times, 1),
    cv: coefficientOfVariation(times),
    medianCi: medianConfidenceSequence(times, { confidence: policy.confidence, horizon: Math.max(policy.maxSamples, times.length) }),
  };
}

/**
 * MDE of a group's statistic at a frame count per arm, from its own units about their median.
 * At the run's frame cap the sequence is the one the run used; a larger count projects a run whose
 * cap (and so whose sequence) is that count.
 */
export function groupMde(units: readonly number[], g: TimingGroup, framesPerArm: number, policy: FramePolicy): number {
  const n = g.baseline === null ? framesPerArm : Math.floor(framesPerArm / framesPerArmPerRound(g));
  const horizon = Math.max(n, g.baseline === null ? policy.maxSamples : Math.ceil(policy.maxSamples / framesPerArmPerRound(g)));
  return minimumDetectableEffect(units, n, { confidence: policy.confidence, horizon, power: MDE_POWER });
}

/** Final statistics: the intervals the stop rule decided on, the position effect and what more frames would buy. */
export function analyseTiming(m: Measurement, manifest: WorkloadManifest): TimingAnalysis {
  const samples = m.samples as TimedSample[];
  const policy = resolveFramePolicy(manifest.framePolicy);
  const arms = m.plan.arms
    .filter((a) => a.timed)
    .map((a) => {
      const times = armTimes(samples, a.name);
      return { name: a.name, summary: times.length > 0 ? armSummary(times, policy) : null };
    });
  const groups = m.groups.map((g, i) => {
    const stop = m.stop.groups[i]!;
    const units = groupValues(samples, i, g);
    const ci = stop.ci && stop.ci.n > 0 ? stop.ci : null;
    const bounded = ci !== null && Number.isFinite(ci.low) && Number.isFinite(ci.high);
    return {
      metric: g.metric,
      baseline: g.baseline,
      candidate: g.candidate,
      n: units.length,
      ci,
      stop,
      achieved: ci && bounded ? { relativeHalfWidth: relativeHalfWidth(ci), halfWidthMs: (ci.high - ci.low) / 2 } : null,
      positionEffectMs: positionEffect(samples, i, g),
      mde: [1, 2, 4].map((k) => ({ framesPerArm: k * stop.framesPerArm, ms: groupMde(units, g, k * stop.framesPerArm, policy) })),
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
