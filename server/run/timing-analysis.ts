import type { ResolvedFramePolicy, WorkloadManifest } from '../../schemas/manifest.js';
import { type ArmSummary, type DeltaShare, MDE_POWER, type Measurement, type TimingAnalysis, type TimingGroup } from '../measurement.js';
import { medianConfidenceSequence, minimumDetectableEffect } from '../stats/confidence-sequence.js';
import { coefficientOfVariation, mean, quantile, ratioBounds, relativeHalfWidth } from '../stats/statistics.js';
import { armTimes, FRAMES_PER_ARM_PER_ROUND, groupValues, horizonUnits, positionEffect, type TimedSample } from './sampling-plan.js';

/** Frame times of one arm: descriptive statistics and the median's confidence sequence. */
export function armSummary(times: readonly number[], policy: ResolvedFramePolicy): ArmSummary {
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
export function groupMde(units: readonly number[], g: TimingGroup, framesPerArm: number, policy: ResolvedFramePolicy): number {
  const n = g.baseline === null ? framesPerArm : Math.floor(framesPerArm / FRAMES_PER_ARM_PER_ROUND);
  const horizon = Math.max(n, horizonUnits(g, policy));
  return minimumDetectableEffect(units, n, { confidence: policy.confidence, horizon, power: MDE_POWER });
}

/**
 * The candidate's delta as a share of the reference delta, at the manifest's confidence jointly:
 * each median's confidence sequence at 1 - (1 - confidence) / 2 (Bonferroni), then the ratio's
 * corners. An equivalence gate on it is two one-sided tests (Schuirmann 1987): the interval inside
 * (-margin, margin) rejects both |share| >= margin hypotheses at once.
 */
export function deltaShare(
  metric: string,
  referenceMetric: string,
  delta: { units: number[]; horizon: number },
  ref: { units: number[]; horizon: number },
  confidence: number,
): DeltaShare {
  const each = 1 - (1 - confidence) / 2;
  const d = medianConfidenceSequence(delta.units, { confidence: each, horizon: delta.horizon });
  const r = medianConfidenceSequence(ref.units, { confidence: each, horizon: ref.horizon });
  const base = {
    metric: `${metric}.share-of-${referenceMetric}`,
    candidate: metric,
    reference: referenceMetric,
    estimate: d.estimate / r.estimate,
  };
  const bounds = ratioBounds(d, r);
  if (![d.low, d.high, r.low, r.high].every(Number.isFinite))
    return {
      ...base,
      interval: null,
      reason: `a ${each * 100}% confidence sequence is still unbounded (${d.n} and ${r.n} round deltas): more rounds are needed`,
    };
  if (!bounds)
    return {
      ...base,
      interval: null,
      reason: `the reference delta ${referenceMetric} is not above 0 at ${each * 100}% ([${r.low}, ${r.high}] ms): it states no cost to take a share of`,
    };
  return {
    ...base,
    interval: { ...bounds, confidence },
    reason: `median ${metric} / median ${referenceMetric}, each bounded by its ${each * 100}% confidence sequence (Bonferroni: ${confidence * 100}% jointly), interval arithmetic at the corners`,
  };
}

/** Final statistics: the intervals the stop rule decided on, the position effect and what more frames would buy. */
export function analyseTiming(m: Measurement, manifest: WorkloadManifest): TimingAnalysis {
  const samples = m.samples as TimedSample[];
  const { policy } = m.stop;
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
  const reference = manifest.comparison?.reference;
  const unitsOf = (metric: string) => {
    const i = m.groups.findIndex((g) => g.metric === metric);
    return { units: groupValues(samples, i, m.groups[i]!), horizon: m.stop.groups[i]!.horizon };
  };
  return {
    arms,
    groups,
    shares: reference
      ? [
          deltaShare(
            manifest.comparison!.metric,
            reference.metric,
            unitsOf(manifest.comparison!.metric),
            unitsOf(reference.metric),
            policy.confidence,
          ),
        ]
      : [],
    missingTimestamps: m.samples.filter((s) => s.gpuMs === null).length,
    gpuMsSum,
    efficiency: m.samplingWallMs > 0 ? gpuMsSum / m.samplingWallMs : NaN,
  };
}
