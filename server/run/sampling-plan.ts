import type { ArmPlan } from '../../schemas/arm-plan.js';
import type { GateComparison, ResolvedFramePolicy } from '../../schemas/manifest.js';
import { compareInterval } from '../gates/evaluate-gates.js';
import type { GroupStop, MedianSequenceInterval, StopReason, Threshold, TimingGroup } from '../measurement.js';
import { medianConfidenceSequence, seededCoin } from '../stats/confidence-sequence.js';
import { median, precisionReached } from '../stats/statistics.js';

export interface TimedSample {
  arm: string;
  group: number;
  round: number;
  /** Place of the frame in its round (0-3 in a pair's, 0-1 in a single arm's): the position effect is measured against it. */
  position: number;
  gpuMs: number | null;
}

export function timingGroups(
  plan: ArmPlan,
  gates: { metric: string; comparison: GateComparison; threshold: { value: number }; tolerance?: number }[],
): TimingGroup[] {
  const thresholdsOf = (metric: string) =>
    gates
      .filter((g) => g.metric === `timing.${metric}`)
      .map((g) => ({
        comparison: g.comparison,
        value: g.threshold.value,
        ...(g.tolerance !== undefined ? { tolerance: g.tolerance } : {}),
      }));
  const groups: TimingGroup[] = plan.pairs.map((p) => ({
    metric: p.metric,
    baseline: p.baseline,
    candidate: p.candidate,
    thresholds: thresholdsOf(p.metric),
  }));
  if (plan.single)
    groups.push({ metric: `${plan.single}.p50`, baseline: null, candidate: plan.single, thresholds: thresholdsOf(`${plan.single}.p50`) });
  return groups;
}

/**
 * One round of a group. A pair runs ABBA or BAAB, drawn per round from the manifest seed: each
 * order cancels linear drift within the round, and drawing it (rather than always ABBA) stops a
 * slow first frame from always landing on the same arm, so the round deltas of identical arms are
 * symmetric about 0 and independent across rounds. The draw depends only on (seed, group, round),
 * so it is the same whether a look covers one round or a block of many. A single arm runs two frames:
 * its frames are its units, and a longer round would only draw past a small frame cap.
 */
export function roundOrder(g: TimingGroup, seed: number, group: number, round: number): string[] {
  if (g.baseline === null) return [g.candidate, g.candidate];
  return seededCoin(seed, group, round)
    ? [g.baseline, g.candidate, g.candidate, g.baseline]
    : [g.candidate, g.baseline, g.baseline, g.candidate];
}

export interface PlannedFrame {
  arm: string;
  group: number;
  round: number;
  position: number;
}

/** The frames of the next look: `rounds` rounds of every active group, from `firstRound` on. */
export function lookFrames(
  groups: readonly { g: TimingGroup; i: number }[],
  seed: number,
  firstRound: number,
  rounds: number,
): PlannedFrame[] {
  const frames: PlannedFrame[] = [];
  for (let round = firstRound; round < firstRound + rounds; round++) {
    for (const { g, i } of groups)
      roundOrder(g, seed, i, round).forEach((arm, position) => frames.push({ arm, group: i, round, position }));
  }
  return frames;
}

/** The warm-up frames drawn before sampling: `warmupFrames` of each timed arm, interleaved. */
export const warmupOrder = (warmupFrames: number, timed: readonly string[]): string[] =>
  Array.from({ length: warmupFrames * timed.length }, (_, i) => timed[i % timed.length]!);

/** Frames each arm of a group gets per round, a pair's or a single arm's. */
export const FRAMES_PER_ARM_PER_ROUND = 2;

/** Frames of one round of a group: four for a pair, two for a single arm. */
export const framesPerRound = (g: TimingGroup) => (g.baseline === null ? 1 : 2) * FRAMES_PER_ARM_PER_ROUND;

/** The most units a group can collect under the frame cap: one delta per round of a pair, one per frame of a single arm. */
export const horizonUnits = (g: TimingGroup, policy: ResolvedFramePolicy) =>
  g.baseline === null ? policy.maxSamples : Math.ceil(policy.maxSamples / FRAMES_PER_ARM_PER_ROUND);

const byRound = (samples: readonly TimedSample[], group: number) => {
  const rounds = new Map<number, TimedSample[]>();
  for (const s of samples) {
    if (s.group !== group) continue;
    const round = rounds.get(s.round);
    if (round) round.push(s);
    else rounds.set(s.round, [s]);
  }
  return rounds;
};

/**
 * One delta per complete round: mean(candidate frames) - mean(baseline frames). A round with a
 * missing timestamp is dropped whole, never filled in: half a round would keep its drift and its
 * position effect.
 */
export function roundDeltas(samples: readonly TimedSample[], group: number, g: TimingGroup): number[] {
  // One pass of running sums per round: this runs at every look over every sample so far.
  const rounds = new Map<number, { base: number; nBase: number; cand: number; nCand: number; missing: boolean }>();
  for (const s of samples) {
    if (s.group !== group || (s.arm !== g.baseline && s.arm !== g.candidate)) continue;
    let r = rounds.get(s.round);
    if (!r) {
      r = { base: 0, nBase: 0, cand: 0, nCand: 0, missing: false };
      rounds.set(s.round, r);
    }
    if (s.gpuMs === null) r.missing = true;
    else if (s.arm === g.candidate) {
      r.cand += s.gpuMs;
      r.nCand++;
    } else {
      r.base += s.gpuMs;
      r.nBase++;
    }
  }
  const deltas: number[] = [];
  for (const r of rounds.values()) if (!r.missing && r.nBase > 0 && r.nBase === r.nCand) deltas.push(r.cand / r.nCand - r.base / r.nBase);
  return deltas;
}

export function armTimes(samples: readonly TimedSample[], arm: string): number[] {
  return samples.filter((s) => s.arm === arm && s.gpuMs !== null).map((s) => s.gpuMs as number);
}

/** The units a group's statistic (a median) is computed over: frame times of a single arm, round deltas of a pair. */
export function groupValues(samples: readonly TimedSample[], group: number, g: TimingGroup): number[] {
  return g.baseline === null
    ? samples.filter((s) => s.group === group && s.arm === g.candidate && s.gpuMs !== null).map((s) => s.gpuMs as number)
    : roundDeltas(samples, group, g);
}

/**
 * Position effect of a group: per place in the round, the median over rounds of the frame's
 * excess over its round's median (robust to one spike in the round), after taking out the arm
 * difference (half the median round delta either way). Counterbalanced orders put each arm at each place equally often in expectation, so
 * what remains is the cost of the place itself (a slow first frame, say).
 */
export function positionEffect(samples: readonly TimedSample[], group: number, g: TimingGroup): number[] {
  const half = g.baseline === null ? 0 : median(roundDeltas(samples, group, g)) / 2;
  const places = framesPerRound(g);
  const excess: number[][] = Array.from({ length: places }, () => []);
  for (const round of byRound(samples, group).values()) {
    if (round.length !== places || round.some((s) => s.gpuMs === null)) continue;
    const adjusted = round.map((s) => ({
      position: s.position,
      ms: (s.gpuMs as number) + (g.baseline === null ? 0 : s.arm === g.candidate ? -half : half),
    }));
    const mid = median(adjusted.map((s) => s.ms));
    for (const s of adjusted) excess[s.position]?.push(s.ms - mid);
  }
  return excess.map((xs) => (xs.length > 0 ? median(xs) : NaN));
}

export interface StopDecision {
  stop: boolean;
  reason?: StopReason;
  /** The confidence sequence at this look: the same interval the bundle reports when sampling stops here. */
  ci: MedianSequenceInterval | undefined;
}

/** The confidence sequence's interval for the median over `values` (none without a unit). */
const sequenceInterval = (values: readonly number[], policy: ResolvedFramePolicy, horizon: number) =>
  values.length >= 1 ? medianConfidenceSequence(values, { confidence: policy.confidence, horizon }) : undefined;

/** A gate is decided when its verdict no longer depends on more samples. */
const decided = (ci: MedianSequenceInterval, t: Threshold) => compareInterval(ci.low, ci.high, t) !== 'INSUFFICIENT_EVIDENCE';

/**
 * Tachometer-style auto-sampling on a confidence sequence: continue until its interval is narrow
 * enough, or every gate on the statistic is decided by it, or a cap is hit (which leaves those
 * gates insufficient, not PASS). Because the sequence covers the median at every look at once,
 * stopping on the first decided look keeps the declared confidence (see confidence-sequence.ts).
 */
export function decideStop(input: {
  values: readonly number[];
  framesPerArm: number;
  elapsedSeconds: number;
  policy: ResolvedFramePolicy;
  horizon: number;
  thresholds?: TimingGroup['thresholds'];
}): StopDecision {
  const { values, framesPerArm, elapsedSeconds, policy } = input;
  const ci = sequenceInterval(values, policy, input.horizon);
  if (framesPerArm >= policy.minSamples && ci) {
    if (precisionReached(ci, { relative: policy.targetRelativeHalfWidth, absolute: policy.targetAbsoluteHalfWidthMs }))
      return { stop: true, reason: 'precision-reached', ci };
    const thresholds = input.thresholds ?? [];
    if (thresholds.length > 0 && thresholds.every((t) => decided(ci, t))) return { stop: true, reason: 'gates-decided', ci };
  }
  if (framesPerArm >= policy.maxSamples) return { stop: true, reason: 'frame-cap', ci };
  if (elapsedSeconds >= policy.maxSeconds && framesPerArm >= Math.min(policy.minSamples, 2)) return { stop: true, reason: 'time-cap', ci };
  return { stop: false, ci };
}

/** Where the sampling loop is: rounds planned so far, and the frames submitted but not yet looked at. */
export interface LoopState {
  roundsDone: number;
  framesInFlight: number;
}

interface Submitted {
  frames: PlannedFrame[];
  groups: number[];
  rounds: number;
}

/**
 * The sampling loop: each look renders `roundsPerLook` rounds of every unsettled group through
 * `render` (one call, the arms back to back), then asks decideStop of each. A group stops on its
 * own; the loop ends when all have. `roundsPerLook` may be chosen look by look from the rounds done
 * and the groups still sampling (the run sizes its blocks so: block-plan.ts).
 *
 * `ahead`: `render` returns the frames of the block it was given the call before (none on the
 * first call; an empty list of arms only returns them), so the next block is already rendering
 * while a look decides on the last one. A group then gets the frames of the block in flight when
 * it stopped as well, and its interval is the sequence's over all of them: the sequence covers the
 * median at every number of units at once, so at this later stopping time too. No group gets
 * rounds past its frame cap.
 */
export async function sampleUntilStopped<F extends { gpuMs: number | null }>(input: {
  groups: readonly TimingGroup[];
  policy: ResolvedFramePolicy;
  seed: number;
  roundsPerLook: number | ((state: LoopState, active: readonly TimingGroup[]) => number);
  render: (arms: string[]) => Promise<F[]>;
  ahead?: boolean;
  elapsedSeconds: () => number;
  onLook?: (frames: number, settled: number, elapsedSeconds: number) => void;
}): Promise<{ samples: (F & PlannedFrame)[]; stops: GroupStop[] }> {
  const { groups, policy } = input;
  const samples: (F & PlannedFrame)[] = [];
  const reasons: (StopReason | undefined)[] = groups.map(() => undefined);
  const plannedRounds = groups.map(() => 0);
  const lookedRounds = groups.map(() => 0);
  let inFlight: Submitted | null = null;
  for (let round = 0; ; ) {
    const open = groups
      .map((g, i) => ({ g, i }))
      .filter(({ i }) => reasons[i] === undefined && plannedRounds[i]! * FRAMES_PER_ARM_PER_ROUND < policy.maxSamples);
    let next: Submitted | null = null;
    if (open.length > 0) {
      const state: LoopState = { roundsDone: round, framesInFlight: inFlight?.frames.length ?? 0 };
      const rounds: number =
        typeof input.roundsPerLook === 'number'
          ? input.roundsPerLook
          : input.roundsPerLook(
              state,
              open.map(({ g }) => g),
            );
      next = { frames: lookFrames(open, input.seed, round, rounds), groups: open.map(({ i }) => i), rounds };
      for (const { i } of open) plannedRounds[i]! += rounds;
      round += rounds;
    }
    if (!next && !inFlight) break;
    const frames = await input.render(next?.frames.map((o) => o.arm) ?? []);
    const looked: Submitted | null = input.ahead ? inFlight : next;
    inFlight = input.ahead ? next : null;
    if (!looked) {
      if (frames.length !== 0) throw new RangeError(`asked for no frames yet, got ${frames.length}`);
      continue;
    }
    if (frames.length !== looked.frames.length) throw new RangeError(`asked for ${looked.frames.length} frames, got ${frames.length}`);
    frames.forEach((f, k) => samples.push({ ...f, ...looked.frames[k]! }));
    const elapsedSeconds = input.elapsedSeconds();
    for (const i of looked.groups) {
      lookedRounds[i]! += looked.rounds;
      if (reasons[i] !== undefined) continue;
      const g = groups[i]!;
      const d = decideStop({
        values: groupValues(samples, i, g),
        framesPerArm: lookedRounds[i]! * FRAMES_PER_ARM_PER_ROUND,
        elapsedSeconds,
        policy,
        horizon: horizonUnits(g, policy),
        thresholds: g.thresholds,
      });
      if (d.stop) reasons[i] = d.reason!;
    }
    input.onLook?.(samples.length, reasons.filter(Boolean).length, elapsedSeconds);
  }
  const stops = groups.map((g, i): GroupStop => {
    const horizon = horizonUnits(g, policy);
    const values = groupValues(samples, i, g);
    return {
      reason: reasons[i]!,
      framesPerArm: lookedRounds[i]! * FRAMES_PER_ARM_PER_ROUND,
      ci: sequenceInterval(values, policy, horizon),
      horizon,
    };
  });
  return { samples, stops };
}
