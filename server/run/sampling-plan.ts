import type { FramePolicy } from '../../schemas/manifest.js';
import { bootstrapCi, median, precisionReached, relativeHalfWidth, type BootstrapCi } from '../stats/statistics.js';

/** One round of frames: ABBA for a comparison (cancels linear drift), four frames of one arm otherwise. */
export function roundOrder(arms: readonly string[]): string[] {
  const [a, b] = arms;
  if (a === undefined) throw new RangeError('no arms');
  return b === undefined ? [a, a, a, a] : [a, b, b, a];
}

export interface TimedSample {
  arm: string;
  round: number;
  gpuMs: number | null;
}

/**
 * Paired deltas (candidate - baseline) within each ABBA round: positions (0,1) and (3,2).
 * A pair with a missing timestamp is dropped, never filled in.
 */
export function pairedDeltas(samples: readonly TimedSample[], baseline: string, candidate: string): number[] {
  const byRound = new Map<number, TimedSample[]>();
  for (const s of samples) byRound.set(s.round, [...(byRound.get(s.round) ?? []), s]);
  const deltas: number[] = [];
  for (const round of byRound.values()) {
    const base = round.filter((s) => s.arm === baseline);
    const cand = round.filter((s) => s.arm === candidate);
    for (let i = 0; i < Math.min(base.length, cand.length); i++) {
      const b = base[i]!.gpuMs;
      const c = cand[i]!.gpuMs;
      if (b !== null && c !== null) deltas.push(c - b);
    }
  }
  return deltas;
}

export function armTimes(samples: readonly TimedSample[], arm: string): number[] {
  return samples.filter((s) => s.arm === arm && s.gpuMs !== null).map((s) => s.gpuMs as number);
}

export type StopReason = 'precision-reached' | 'frame-cap' | 'time-cap';

export interface StopDecision {
  stop: boolean;
  reason?: StopReason;
  ci?: BootstrapCi;
}

/** The statistic sampling drives to precision: the paired delta's median, or the single arm's median. */
export function targetValues(samples: readonly TimedSample[], arms: readonly string[]): number[] {
  const [a, b] = arms;
  return b === undefined ? armTimes(samples, a!) : pairedDeltas(samples, a!, b);
}

/** Tachometer-style auto-sampling: continue until the CI is narrow enough or a cap is hit. */
export function decideStop(input: { values: readonly number[]; framesPerArm: number; elapsedSeconds: number; policy: FramePolicy; seed: number }): StopDecision {
  const { values, framesPerArm, elapsedSeconds, policy, seed } = input;
  const ci = values.length >= 2 ? bootstrapCi(values, median, { seed, confidence: policy.confidence, iterations: 1000 }) : undefined;
  if (framesPerArm >= policy.minSamples && ci && precisionReached(ci, { relative: policy.targetRelativeHalfWidth, absolute: policy.targetAbsoluteHalfWidthMs })) {
    return { stop: true, reason: 'precision-reached', ci };
  }
  if (framesPerArm >= policy.maxSamples) return { stop: true, reason: 'frame-cap', ci };
  if (elapsedSeconds >= policy.maxSeconds && framesPerArm >= Math.min(policy.minSamples, 2)) return { stop: true, reason: 'time-cap', ci };
  return { stop: false, ci };
}

export { relativeHalfWidth };
