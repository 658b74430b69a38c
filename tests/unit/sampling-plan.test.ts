import { describe, expect, it } from 'vitest';
import type { ResolvedFramePolicy } from '../../schemas/manifest.js';
import type { TimingGroup } from '../../server/measurement.js';
import {
  armTimes,
  decideStop,
  FRAMES_PER_ARM_PER_ROUND,
  framesPerRound,
  groupValues,
  horizonUnits,
  lookFrames,
  positionEffect,
  roundDeltas,
  roundOrder,
  sampleUntilStopped,
  type TimedSample,
} from '../../server/run/sampling-plan.js';

const pair: TimingGroup = { metric: 'delta', baseline: 'base', candidate: 'cand', thresholds: [] };
const solo: TimingGroup = { metric: 'solo.p50', baseline: null, candidate: 'solo', thresholds: [] };

describe('roundOrder and lookFrames', () => {
  it('runs ABBA or BAAB per round for a pair and two frames of a single arm', () => {
    const g = { ...pair, baseline: 'no-ao', candidate: 'ao' };
    const orders = new Set(Array.from({ length: 64 }, (_, r) => roundOrder(g, 20250, 0, r).join(',')));
    expect(orders).toEqual(new Set(['no-ao,ao,ao,no-ao', 'ao,no-ao,no-ao,ao']));
    expect(roundOrder(solo, 1, 0, 0)).toEqual(['solo', 'solo']);
  });

  it('counterbalances: each arm opens about half the rounds, and the order depends only on (seed, group, round)', () => {
    const firsts = Array.from({ length: 2000 }, (_, r) => roundOrder(pair, 7, 0, r)[0]);
    const baseFirst = firsts.filter((a) => a === 'base').length;
    expect(Math.abs(baseFirst - 1000)).toBeLessThan(70); // 3 sigma of a fair coin over 2000 rounds: 67
    expect(roundOrder(pair, 7, 0, 5)).toEqual(roundOrder(pair, 7, 0, 5));
    expect(Array.from({ length: 32 }, (_, r) => roundOrder(pair, 7, 0, r)[0])).not.toEqual(
      Array.from({ length: 32 }, (_, r) => roundOrder(pair, 8, 0, r)[0]),
    );
  });

  it('gives the same frames whether a look covers one round or a block of many', () => {
    const groups = [
      { g: pair, i: 0 },
      { g: solo, i: 1 },
    ];
    const oneByOne = Array.from({ length: 6 }, (_, r) => lookFrames(groups, 3, r, 1)).flat();
    expect(lookFrames(groups, 3, 0, 6)).toEqual(oneByOne);
    expect(oneByOne).toHaveLength(6 * (4 + 2));
    expect(oneByOne.slice(0, 4).map((f) => [f.group, f.round, f.position])).toEqual([
      [0, 0, 0],
      [0, 0, 1],
      [0, 0, 2],
      [0, 0, 3],
    ]);
  });

  it('counts frames per round and the horizon in units', () => {
    const policy: ResolvedFramePolicy = {
      mode: 'explicit',
      frames: 'pipelined',
      warmupFrames: 0,
      minSamples: 16,
      maxSamples: 81,
      maxSeconds: 20,
      targetRelativeHalfWidth: 0.05,
      confidence: 0.95,
    };
    expect(FRAMES_PER_ARM_PER_ROUND).toBe(2);
    expect([framesPerRound(pair), framesPerRound(solo)]).toEqual([4, 2]);
    expect([horizonUnits(pair, policy), horizonUnits(solo, policy)]).toEqual([41, 81]);
  });
});

type Ms = number | null;
/** One round of group 0 in the given order (ABBA unless `baab`). */
function round(r: number, times: [Ms, Ms, Ms, Ms], baab = false, group = 0): TimedSample[] {
  const arms = baab ? ['cand', 'base', 'base', 'cand'] : ['base', 'cand', 'cand', 'base'];
  return times.map((gpuMs, position) => ({ arm: arms[position]!, group, round: r, position, gpuMs }));
}

describe('roundDeltas', () => {
  it('is mean(candidate) - mean(baseline) per round, in either order', () => {
    // ABBA [10, 13, 12.5, 10.5]: (13 + 12.5) / 2 - (10 + 10.5) / 2 = 2.5; BAAB [11, 11, 14, 12]: (11 + 12) / 2 - (11 + 14) / 2 = -1
    const samples = [...round(0, [10, 13, 12.5, 10.5]), ...round(1, [11, 11, 14, 12], true)];
    expect(roundDeltas(samples, 0, pair)).toEqual([2.5, -1]);
    expect(roundDeltas(samples, 0, { ...pair, baseline: 'cand', candidate: 'base' })).toEqual([-2.5, 1]);
  });

  it('cancels linear drift in either order', () => {
    // frame k of the run costs 10 + 0.3 k: identical arms, rounds at k = 0..3 and 4..7
    const drift = (k: number) => 10 + 0.3 * k;
    const samples = [...round(0, [drift(0), drift(1), drift(2), drift(3)]), ...round(1, [drift(4), drift(5), drift(6), drift(7)], true)];
    for (const d of roundDeltas(samples, 0, pair)) expect(d).toBeCloseTo(0, 12);
  });

  it('drops a round with a missing timestamp whole, never fills it in', () => {
    const samples = [...round(0, [10, 13, null, 10.5]), ...round(1, [12, 14, 14, 12])];
    expect(roundDeltas(samples, 0, pair)).toEqual([2]);
  });

  it('does not mix rounds or groups', () => {
    const samples: TimedSample[] = [
      { arm: 'base', group: 0, round: 0, position: 0, gpuMs: 10 },
      { arm: 'cand', group: 0, round: 1, position: 1, gpuMs: 12 },
    ];
    expect(roundDeltas(samples, 0, pair)).toEqual([]);
    expect(roundDeltas(round(0, [10, 13, 12, 10], false, 1), 0, pair)).toEqual([]);
  });
});

describe('armTimes and groupValues', () => {
  const samples = [...round(0, [10, 13, null, 10.5]), ...round(1, [10, 12, 12, 10])];
  it('armTimes skips missing timestamps', () => {
    expect(armTimes(samples, 'base')).toEqual([10, 10.5, 10, 10]);
    expect(armTimes(samples, 'cand')).toEqual([13, 12, 12]);
  });
  it('groupValues is the frame times of a single arm and the round deltas of a pair', () => {
    expect(groupValues(samples, 0, { ...solo, candidate: 'base' })).toEqual([10, 10.5, 10, 10]);
    expect(groupValues(samples, 0, pair)).toEqual([2]);
  });
});

describe('positionEffect', () => {
  it('recovers a slow first frame under counterbalanced orders, with the arm difference taken out', () => {
    // candidate costs 1 ms more; the first frame of each round 0.8 ms more, whichever arm it is
    const t = (arm: string, position: number) => 10 + (arm === 'cand' ? 1 : 0) + (position === 0 ? 0.8 : 0);
    const samples = [0, 1, 2, 3].flatMap((r) => {
      const baab = r % 2 === 1;
      const arms = baab ? ['cand', 'base', 'base', 'cand'] : ['base', 'cand', 'cand', 'base'];
      return round(r, arms.map((a, k) => t(a, k)) as [number, number, number, number], baab);
    });
    // round deltas: ABBA 1 - 0.4 = 0.6, BAAB 1 + 0.4 = 1.4: median 1, so each frame moves by 0.5 towards the
    // other arm; then every round is [10.5 + 0.8, 10.5, 10.5, 10.5]: excess over the round median 0.8 first, 0 elsewhere
    const effect = positionEffect(samples, 0, pair);
    expect(effect[0]).toBeCloseTo(0.8, 12);
    for (const e of effect.slice(1)) expect(e).toBeCloseTo(0, 12);
    expect(positionEffect([], 0, pair).every(Number.isNaN)).toBe(true);
  });

  it("measures a single arm's two places against its round's median", () => {
    // the first frame of each round 0.8 ms slower: median of [10.8, 10] is 10.4, so +0.4 then -0.4
    const samples = [0, 1, 2].flatMap((r) =>
      [10.8, 10].map((gpuMs, position): TimedSample => ({ arm: 'solo', group: 0, round: r, position, gpuMs })),
    );
    const effect = positionEffect(samples, 0, solo);
    expect(effect).toHaveLength(2);
    expect(effect[0]).toBeCloseTo(0.4, 12);
    expect(effect[1]).toBeCloseTo(-0.4, 12);
  });
});

describe('decideStop', () => {
  const policy: ResolvedFramePolicy = {
    mode: 'explicit',
    frames: 'pipelined',
    warmupFrames: 0,
    minSamples: 8,
    maxSamples: 40,
    maxSeconds: 20,
    targetRelativeHalfWidth: 0.05,
    confidence: 0.95,
  };
  const horizon = 20;
  // 20 units at horizon 20 and 95%: the sequence is [X_(4), X_(17)] (medianSequenceRanks)
  // tight: 9.9..10.1, median 10, so the half-width is at most 0.1 and the relative half-width at most 0.01 <= 0.05
  const tight = Array.from({ length: 20 }, (_, i) => 10 + ((i % 5) - 2) * 0.05);
  // wide: 1..20, sequence [4, 17] around 10.5: relative half-width 6.5 / 10.5 > 0.05
  const wide = Array.from({ length: 20 }, (_, i) => i + 1);

  it('stops on precision only once minSamples frames per arm are in', () => {
    const early = decideStop({ values: tight, framesPerArm: 7, elapsedSeconds: 1, policy, horizon });
    expect(early.stop).toBe(false);
    expect(early.ci).toBeDefined();
    const done = decideStop({ values: tight, framesPerArm: 8, elapsedSeconds: 1, policy, horizon });
    expect(done).toMatchObject({ stop: true, reason: 'precision-reached' });
    expect(done.ci!.estimate).toBe(10);
    expect(done.ci!.low).toBeGreaterThanOrEqual(9.9);
    expect(done.ci!.high).toBeLessThanOrEqual(10.1);
  });

  it('precision is reported ahead of a cap reached at the same time', () => {
    expect(decideStop({ values: tight, framesPerArm: 40, elapsedSeconds: 30, policy, horizon }).reason).toBe('precision-reached');
  });

  it('stops at the frame cap when precision is not reached', () => {
    const d = decideStop({ values: wide, framesPerArm: 39, elapsedSeconds: 1, policy, horizon });
    expect(d.stop).toBe(false);
    expect([d.ci!.low, d.ci!.estimate, d.ci!.high]).toEqual([4, 10.5, 17]);
    expect(decideStop({ values: wide, framesPerArm: 40, elapsedSeconds: 1, policy, horizon })).toMatchObject({
      stop: true,
      reason: 'frame-cap',
    });
  });

  it('stops at the time cap, but not before two frames per arm', () => {
    expect(decideStop({ values: wide, framesPerArm: 2, elapsedSeconds: 19.99, policy, horizon }).stop).toBe(false);
    expect(decideStop({ values: wide, framesPerArm: 2, elapsedSeconds: 20, policy, horizon })).toMatchObject({
      stop: true,
      reason: 'time-cap',
    });
    expect(decideStop({ values: [5], framesPerArm: 1, elapsedSeconds: 100, policy, horizon }).stop).toBe(false);
  });

  it('zero-variance units stop on precision only once the sequence is bounded', () => {
    // 8 identical units: the sequence cannot be bounded yet (ranks 0 and 9 of 8), so no precision
    const flat8 = decideStop({ values: Array.from({ length: 8 }, () => 5.25), framesPerArm: 16, elapsedSeconds: 1, policy, horizon });
    expect(flat8.stop).toBe(false);
    expect([flat8.ci!.low, flat8.ci!.high]).toEqual([-Infinity, Infinity]);
    const d = decideStop({ values: Array.from({ length: 20 }, () => 5.25), framesPerArm: 40, elapsedSeconds: 1, policy, horizon });
    expect(d).toMatchObject({ stop: true, reason: 'precision-reached' });
    expect([d.ci!.low, d.ci!.estimate, d.ci!.high]).toEqual([5.25, 5.25, 5.25]);
    // a zero delta (identical arms): half-width 0 at estimate 0 is relative width 0
    expect(decideStop({ values: Array.from({ length: 20 }, () => 0), framesPerArm: 8, elapsedSeconds: 1, policy, horizon }).reason).toBe(
      'precision-reached',
    );
  });

  it('one unit never stops on precision', () => {
    const d = decideStop({ values: [5], framesPerArm: 8, elapsedSeconds: 1, policy, horizon });
    expect(d.stop).toBe(false);
    expect(d.ci!.high).toBe(Infinity);
    expect(decideStop({ values: [], framesPerArm: 8, elapsedSeconds: 1, policy, horizon }).ci).toBeUndefined();
    expect(decideStop({ values: [5], framesPerArm: 40, elapsedSeconds: 1, policy, horizon })).toMatchObject({
      stop: true,
      reason: 'frame-cap',
    });
  });

  it('an absolute half-width target stops a delta near zero', () => {
    // units in [-0.01, 0.01] around 0: half-width <= 0.01 <= 0.05 ms, relative width infinite
    const nearZero = Array.from({ length: 20 }, (_, i) => ((i % 3) - 1) * 0.01);
    expect(decideStop({ values: nearZero, framesPerArm: 8, elapsedSeconds: 1, policy, horizon }).stop).toBe(false);
    const d = decideStop({
      values: nearZero,
      framesPerArm: 8,
      elapsedSeconds: 1,
      policy: { ...policy, targetAbsoluteHalfWidthMs: 0.05 },
      horizon,
    });
    expect(d).toMatchObject({ stop: true, reason: 'precision-reached' });
  });
});

describe('decideStop on gate thresholds', () => {
  const policy: ResolvedFramePolicy = {
    mode: 'explicit',
    frames: 'pipelined',
    warmupFrames: 0,
    minSamples: 4,
    maxSamples: 400,
    maxSeconds: 60,
    targetRelativeHalfWidth: 0.001,
    confidence: 0.95,
  };
  it('stops once every gate on the statistic is decided, even before the precision target', () => {
    // 40 units 9..11: the sequence [~9.5, ~10.5] is far from the 0.1% precision target but wholly above 2
    const values = Array.from({ length: 40 }, (_, i) => 9 + (i % 21) / 10);
    const d = decideStop({
      values,
      framesPerArm: 80,
      elapsedSeconds: 1,
      policy,
      horizon: 200,
      thresholds: [{ comparison: '<=', value: 2 }],
    });
    expect(d).toMatchObject({ stop: true, reason: 'gates-decided' });
    const undecided = decideStop({
      values,
      framesPerArm: 80,
      elapsedSeconds: 1,
      policy,
      horizon: 200,
      thresholds: [
        { comparison: '<=', value: 2 },
        { comparison: '<=', value: 10 },
      ],
    });
    expect(undecided.stop).toBe(false);
  });
});

describe('sampleUntilStopped with blocks rendered ahead', () => {
  const policy: ResolvedFramePolicy = {
    mode: 'explicit',
    frames: 'pipelined',
    warmupFrames: 0,
    minSamples: 8,
    maxSamples: 24,
    maxSeconds: 20,
    targetRelativeHalfWidth: 0.05,
    confidence: 0.95,
  };
  // solo settles (10 ms give or take 0.1%); the pair's deltas swing by up to ±8 ms and never settle.
  const frameMs = (arm: string, k: number) => (arm === 'solo' ? 10 + (k % 3) * 0.01 : arm === 'cand' ? 10 + ((k * 37) % 17) - 8 : 10);
  const run = async (ahead: boolean) => {
    const calls: string[][] = [];
    let previous: string[] = [];
    let k = 0;
    const draw = (arms: string[]) => arms.map((arm) => ({ arm, gpuMs: frameMs(arm, k++) }));
    const result = await sampleUntilStopped({
      groups: [solo, pair],
      policy,
      seed: 3,
      roundsPerLook: 1,
      ahead,
      render: async (arms) => {
        calls.push(arms);
        const frames = draw(ahead ? previous : arms);
        previous = arms;
        return frames;
      },
      elapsedSeconds: () => 1,
    });
    return { ...result, calls };
  };

  it('looks at each block while the next renders, gives a stopped group the block in flight, and never passes the frame cap', async () => {
    const now = await run(false);
    const ahead = await run(true);
    // One call more: the first returns nothing, the last only returns the block in flight.
    expect(ahead.calls).toHaveLength(now.calls.length + 1);
    expect(ahead.calls.at(-1)).toEqual([]);
    expect(ahead.samples.map((s) => s.arm)).toEqual(ahead.calls.flat());
    expect(ahead.stops.map((s) => s.reason)).toEqual(now.stops.map((s) => s.reason));
    expect(now.stops.map((s) => s.reason)).toEqual(['precision-reached', 'frame-cap']);
    // solo stopped at a look while its next round was already drawn: it keeps that round.
    expect(ahead.stops[0]!.framesPerArm).toBe(now.stops[0]!.framesPerArm + FRAMES_PER_ARM_PER_ROUND);
    expect(ahead.samples.filter((s) => s.arm === 'solo')).toHaveLength(ahead.stops[0]!.framesPerArm);
    expect(ahead.stops[0]!.ci!.n).toBe(ahead.stops[0]!.framesPerArm);
    // The pair ends exactly at its cap, in both modes.
    expect(ahead.stops[1]!.framesPerArm).toBe(policy.maxSamples);
    expect(now.stops[1]!.framesPerArm).toBe(policy.maxSamples);
    expect(ahead.stops[1]!.ci!.n).toBe(policy.maxSamples / 2);
  });
});
