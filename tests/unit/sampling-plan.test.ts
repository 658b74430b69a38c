import { describe, it, expect } from 'vitest';
import { roundOrder, pairedDeltas, armTimes, groupValues, decideStop, type TimedSample, type TimingGroup } from '../../server/run/sampling-plan.js';
import type { FramePolicy } from '../../schemas/manifest.js';

const pair: TimingGroup = { metric: 'delta', baseline: 'base', candidate: 'cand', thresholds: [] };
const solo: TimingGroup = { metric: 'solo.p50', baseline: null, candidate: 'solo', thresholds: [] };

describe('roundOrder', () => {
  it('is ABBA for a pair and four frames of a single arm', () => {
    expect(roundOrder({ ...pair, baseline: 'no-ao', candidate: 'ao' })).toEqual(['no-ao', 'ao', 'ao', 'no-ao']);
    expect(roundOrder(solo)).toEqual(['solo', 'solo', 'solo', 'solo']);
  });
});

/** One ABBA round of group 0: base, cand, cand, base. */
type Ms = number | null;
function round(r: number, [b0, c1, c2, b3]: [Ms, Ms, Ms, Ms], group = 0): TimedSample[] {
  return [
    { arm: 'base', group, round: r, gpuMs: b0 },
    { arm: 'cand', group, round: r, gpuMs: c1 },
    { arm: 'cand', group, round: r, gpuMs: c2 },
    { arm: 'base', group, round: r, gpuMs: b3 },
  ];
}

describe('pairedDeltas', () => {
  it('pairs positions (0,1) and (3,2) within each round', () => {
    // round 0: 13 - 10 = 3, 12.5 - 10.5 = 2; round 1: 11 - 11 = 0, 14 - 12 = 2
    const samples = [...round(0, [10, 13, 12.5, 10.5]), ...round(1, [11, 11, 14, 12])];
    expect(pairedDeltas(samples, 0, pair)).toEqual([3, 2, 0, 2]);
    // swapping the roles negates every delta
    expect(pairedDeltas(samples, 0, { ...pair, baseline: 'cand', candidate: 'base' })).toEqual([-3, -2, 0, -2]);
  });

  it('drops a pair with a null gpuMs, never fills it in', () => {
    // round 0: (0,1) 13 - 10 = 3, (3,2) dropped (cand null); round 1: (0,1) dropped (base null), (3,2) 14 - 12 = 2
    const samples = [...round(0, [10, 13, null, 10.5]), ...round(1, [null, 11, 14, 12]), ...round(2, [null, null, null, null])];
    expect(pairedDeltas(samples, 0, pair)).toEqual([3, 2]);
  });

  it('does not pair across rounds or across groups', () => {
    // round 0 holds only a baseline frame, round 1 only a candidate frame: nothing pairs
    const samples: TimedSample[] = [
      { arm: 'base', group: 0, round: 0, gpuMs: 10 },
      { arm: 'cand', group: 0, round: 1, gpuMs: 12 },
    ];
    expect(pairedDeltas(samples, 0, pair)).toEqual([]);
    // the same round of another group (a sweep variant sharing the baseline) is not this group's
    expect(pairedDeltas(round(0, [10, 13, 12, 10], 1), 0, pair)).toEqual([]);
  });
});

describe('armTimes and groupValues', () => {
  const samples = [...round(0, [10, 13, null, 10.5])];
  it('armTimes skips missing timestamps', () => {
    expect(armTimes(samples, 'base')).toEqual([10, 10.5]);
    expect(armTimes(samples, 'cand')).toEqual([13]);
  });
  it('groupValues is the frame times of a single arm and the paired deltas of a pair', () => {
    expect(groupValues(samples, 0, { ...solo, candidate: 'base' })).toEqual([10, 10.5]);
    expect(groupValues(samples, 0, pair)).toEqual([3]); // 13 - 10; the (3,2) pair has a null
  });
});

describe('decideStop', () => {
  const policy: FramePolicy = { warmupFrames: 0, minSamples: 8, maxSamples: 40, maxSeconds: 20, targetRelativeHalfWidth: 0.05, confidence: 0.95 };
  const seed = 7;
  // median of [9.9, 9.9, 10, 10, 10, 10, 10.1, 10.1] = 10; every bootstrap median lies in [9.9, 10.1],
  // so the half-width is at most 0.1 and the relative half-width at most 0.1 / 10 = 0.01 <= 0.05
  const tight = [10, 10.1, 9.9, 10, 10.1, 9.9, 10, 10];
  // n = 2: resamples {1,1} -> 1, {1,3}/{3,1} -> 2, {3,3} -> 3, each end with probability 1/4, so the
  // 2.5% and 97.5% quantiles of 1000 replicates are 1 and 3: half-width 1, relative 1 / 2 = 0.5 > 0.05
  const wide = [1, 3];

  it('stops on precision only once minSamples frames per arm are in', () => {
    const early = decideStop({ values: tight, framesPerArm: 7, elapsedSeconds: 1, policy, seed });
    expect(early.stop).toBe(false);
    expect(early.ci).toBeDefined();
    const done = decideStop({ values: tight, framesPerArm: 8, elapsedSeconds: 1, policy, seed });
    expect(done).toMatchObject({ stop: true, reason: 'precision-reached' });
    expect(done.ci!.estimate).toBe(10);
    expect(done.ci!.low).toBeGreaterThanOrEqual(9.9);
    expect(done.ci!.high).toBeLessThanOrEqual(10.1);
  });

  it('precision is reported ahead of a cap reached at the same time', () => {
    expect(decideStop({ values: tight, framesPerArm: 40, elapsedSeconds: 30, policy, seed }).reason).toBe('precision-reached');
  });

  it('stops at the frame cap when precision is not reached', () => {
    const d = decideStop({ values: wide, framesPerArm: 39, elapsedSeconds: 1, policy, seed });
    expect(d.stop).toBe(false);
    expect([d.ci!.low, d.ci!.estimate, d.ci!.high]).toEqual([1, 2, 3]);
    expect(decideStop({ values: wide, framesPerArm: 40, elapsedSeconds: 1, policy, seed })).toMatchObject({ stop: true, reason: 'frame-cap' });
  });

  it('stops at the time cap, but not before two frames per arm', () => {
    expect(decideStop({ values: wide, framesPerArm: 2, elapsedSeconds: 19.99, policy, seed }).stop).toBe(false);
    expect(decideStop({ values: wide, framesPerArm: 2, elapsedSeconds: 20, policy, seed })).toMatchObject({ stop: true, reason: 'time-cap' });
    expect(decideStop({ values: [5], framesPerArm: 1, elapsedSeconds: 100, policy, seed }).stop).toBe(false);
  });

  it('zero-variance samples stop at minSamples with a CI of width 0', () => {
    const flat = Array.from({ length: 8 }, () => 5.25);
    expect(decideStop({ values: flat.slice(0, 7), framesPerArm: 7, elapsedSeconds: 1, policy, seed }).stop).toBe(false);
    const d = decideStop({ values: flat, framesPerArm: 8, elapsedSeconds: 1, policy, seed });
    expect(d).toMatchObject({ stop: true, reason: 'precision-reached' });
    expect([d.ci!.low, d.ci!.estimate, d.ci!.high]).toEqual([5.25, 5.25, 5.25]);
    // a zero delta (identical arms): half-width 0 at estimate 0 is relative width 0
    expect(decideStop({ values: Array.from({ length: 8 }, () => 0), framesPerArm: 8, elapsedSeconds: 1, policy, seed }).reason).toBe('precision-reached');
  });

  it('one sample never stops on precision', () => {
    const d = decideStop({ values: [5], framesPerArm: 8, elapsedSeconds: 1, policy, seed });
    expect(d.stop).toBe(false);
    expect(d.ci).toBeUndefined();
    expect(decideStop({ values: [5], framesPerArm: 40, elapsedSeconds: 1, policy, seed })).toMatchObject({ stop: true, reason: 'frame-cap' });
  });

  it('an absolute half-width target stops a delta near zero', () => {
    // median of [-0.01, -0.01, 0, 0, 0, 0, 0.01, 0.01] = 0; half-width <= (0.01 - -0.01) / 2 = 0.01 <= 0.05 ms
    const nearZero = [0.01, -0.01, 0, 0, 0.01, -0.01, 0, 0];
    const d = decideStop({ values: nearZero, framesPerArm: 8, elapsedSeconds: 1, policy: { ...policy, targetAbsoluteHalfWidthMs: 0.05 }, seed });
    expect(d).toMatchObject({ stop: true, reason: 'precision-reached' });
  });
});

describe('decideStop on gate thresholds', () => {
  const policy: FramePolicy = { warmupFrames: 0, minSamples: 4, maxSamples: 400, maxSeconds: 60, targetRelativeHalfWidth: 0.001, confidence: 0.95 };
  it('stops once every gate on the statistic is decided, even before the precision target', () => {
    // values around 10 with spread 1: the CI [~9.5, ~10.5] is far from the precision target 0.1% but wholly above 2
    const values = [9, 10, 11, 9.5, 10.5, 10, 9.8, 10.2];
    const d = decideStop({ values, framesPerArm: 8, elapsedSeconds: 1, policy, seed: 1, thresholds: [{ comparison: '<=', value: 2 }] });
    expect(d).toMatchObject({ stop: true, reason: 'gates-decided' });
    const undecided = decideStop({ values, framesPerArm: 8, elapsedSeconds: 1, policy, seed: 1, thresholds: [{ comparison: '<=', value: 10 }] });
    expect(undecided.stop).toBe(false);
  });
});
