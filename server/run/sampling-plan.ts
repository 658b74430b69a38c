import type { ArmPlan } from '../../schemas/arm-plan.js';
import type { FramePolicy, GateComparison } from '../../schemas/manifest.js';
import { compareInterval, type Threshold } from '../gates/evaluate-gates.js';
import { bootstrapCi, median, precisionReached, type BootstrapCi } from '../stats/statistics.js';

/**
 * A timing group is what one statistic is driven to precision for: a paired comparison
 * (candidate - baseline, ABBA rounds) or one arm on its own (four frames a round).
 */
export interface TimingGroup {
  metric: string;
  baseline: string | null;
  candidate: string;
  /** Thresholds of the gates on this group's metric: sampling may stop once each is decided. */
  thresholds: Threshold[];
}

export interface TimedSample {
  arm: string;
  group: number;
  round: number;
  gpuMs: number | null;
}

export function timingGroups(plan: ArmPlan, gates: { metric: string; comparison: GateComparison; threshold: { value: number }; tolerance?: number }[]): TimingGroup[] {
  const thresholdsOf = (metric: string) =>
    gates.filter((g) => g.metric === `timing.${metric}`).map((g) => ({ comparison: g.comparison, value: g.threshold.value, ...(g.tolerance !== undefined ? { tolerance: g.tolerance } : {}) }));
  const groups: TimingGroup[] = plan.pairs.map((p) => ({ metric: p.metric, baseline: p.baseline, candidate: p.candidate, thresholds: thresholdsOf(p.metric) }));
  if (plan.single) groups.push({ metric: `${plan.single}.p50`, baseline: null, candidate: plan.single, thresholds: thresholdsOf(`${plan.single}.p50`) });
  return groups;
}

/** One round of a group: ABBA for a pair (cancels linear drift), four frames of a single arm. */
export function roundOrder(g: TimingGroup): string[] {
  return g.baseline === null ? [g.candidate, g.candidate, g.candidate, g.candidate] : [g.baseline, g.candidate, g.candidate, g.baseline];
}

/** Paired deltas (candidate - baseline) within each round of a group; a pair missing a timestamp is dropped. */
export function pairedDeltas(samples: readonly TimedSample[], group: number, g: TimingGroup): number[] {
  const byRound = new Map<number, TimedSample[]>();
  for (const s of samples) if (s.group === group) byRound.set(s.round, [...(byRound.get(s.round) ?? []), s]);
  const deltas: number[] = [];
  for (const round of byRound.values()) {
    const base = round.filter((s) => s.arm === g.baseline);
    const cand = round.filter((s) => s.arm === g.candidate);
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

/** The values a group's statistic (a median) is computed over. */
export function groupValues(samples: readonly TimedSample[], group: number, g: TimingGroup): number[] {
  return g.baseline === null ? samples.filter((s) => s.group === group && s.arm === g.candidate && s.gpuMs !== null).map((s) => s.gpuMs as number) : pairedDeltas(samples, group, g);
}

export type StopReason = 'precision-reached' | 'gates-decided' | 'frame-cap' | 'time-cap';

export interface StopDecision {
  stop: boolean;
  reason?: StopReason;
  ci?: BootstrapCi;
}

/** A gate is decided when its verdict no longer depends on more samples. */
const decided = (ci: BootstrapCi, t: Threshold) => compareInterval(ci.low, ci.high, t) !== 'INSUFFICIENT_EVIDENCE';

/**
 * Tachometer-style auto-sampling: continue until the CI is narrow enough, or every gate on the
 * statistic is decided by its CI, or a cap is hit (which leaves those gates insufficient, not PASS).
 */
export function decideStop(input: { values: readonly number[]; framesPerArm: number; elapsedSeconds: number; policy: FramePolicy; seed: number; thresholds?: TimingGroup['thresholds'] }): StopDecision {
  const { values, framesPerArm, elapsedSeconds, policy, seed } = input;
  const ci = values.length >= 2 ? bootstrapCi(values, median, { seed, confidence: policy.confidence, iterations: 1000 }) : undefined;
  if (framesPerArm >= policy.minSamples && ci) {
    if (precisionReached(ci, { relative: policy.targetRelativeHalfWidth, absolute: policy.targetAbsoluteHalfWidthMs })) return { stop: true, reason: 'precision-reached', ci };
    const thresholds = input.thresholds ?? [];
    if (thresholds.length > 0 && thresholds.every((t) => decided(ci, t))) return { stop: true, reason: 'gates-decided', ci };
  }
  if (framesPerArm >= policy.maxSamples) return { stop: true, reason: 'frame-cap', ci };
  if (elapsedSeconds >= policy.maxSeconds && framesPerArm >= Math.min(policy.minSamples, 2)) return { stop: true, reason: 'time-cap', ci };
  return { stop: false, ci };
}
