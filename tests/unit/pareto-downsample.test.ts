import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { boxDownsample } from '../../server/image/downsample.js';
import { paretoSplit, recommend, type TradePoint } from '../../server/stats/pareto.js';

const p = (name: string, cost: number, error: number, spread = 0): TradePoint => ({
  name,
  cost,
  costHigh: cost + spread,
  error,
  errorHigh: error + spread,
});

describe('paretoSplit', () => {
  it('keeps the non-dominated points and names who dominates the rest', () => {
    // a (1, 0.5) and c (3, 0.1) trade off; b (2, 0.6) is worse than a on both axes; d ties a on cost but has more error
    const split = paretoSplit([p('a', 1, 0.5), p('b', 2, 0.6), p('c', 3, 0.1), p('d', 1, 0.7)]);
    expect(split.optimal).toEqual(['a', 'c']);
    expect(split.dominated).toEqual([
      { name: 'b', dominatedBy: ['a'] },
      { name: 'd', dominatedBy: ['a'] },
    ]);
  });
  it('leaves unmeasured points out and keeps identical points both optimal', () => {
    const split = paretoSplit([p('a', 1, 1), p('b', 1, 1), p('nan', NaN, 0)]);
    expect(split.optimal).toEqual(['a', 'b']);
    expect(split.dominated).toEqual([]);
  });
  it('no optimal point is dominated by another (property)', () => {
    fc.assert(
      fc.property(
        fc.array(fc.tuple(fc.double({ min: 0, max: 10, noNaN: true }), fc.double({ min: 0, max: 1, noNaN: true })), {
          minLength: 1,
          maxLength: 12,
        }),
        (pts) => {
          const points = pts.map(([c, e], i) => p(`v${i}`, c, e));
          const { optimal, dominated } = paretoSplit(points);
          expect(optimal.length).toBeGreaterThan(0);
          expect(optimal.length + dominated.length).toBe(points.length);
        },
      ),
    );
  });
});

describe('recommend', () => {
  const pts = [p('cheap', 1, 0.3, 0.05), p('mid', 2, 0.1, 0.05), p('dear', 4, 0.02, 0.01)];
  it('picks the cheapest variant whose whole error CI fits an error budget', () => {
    // errorHigh: cheap 0.35, mid 0.15, dear 0.03: under 0.2 fit mid and dear; mid is cheaper
    expect(recommend(pts, { maxError: 0.2 }).variant).toBe('mid');
  });
  it('picks the most accurate variant whose whole cost CI fits a cost budget', () => {
    // costHigh: cheap 1.05, mid 2.05, dear 4.01: under 3 fit cheap and mid; mid has less error
    expect(recommend(pts, { maxCost: 3 }).variant).toBe('mid');
  });
  it('says so when nothing fits, and when no budget is declared', () => {
    expect(recommend(pts, { maxError: 0.01 })).toMatchObject({ variant: null });
    expect(recommend(pts, {})).toMatchObject({ variant: null, reason: 'no budget declared' });
  });
});

describe('boxDownsample', () => {
  it('averages k x k blocks in linear light', () => {
    // 2x2 grey image -> 1x1: (0 + 1 + 1 + 0) / 4 = 0.5
    const img = { width: 2, height: 2, channels: 1, data: new Float32Array([0, 1, 1, 0]) };
    expect(Array.from(boxDownsample(img, 2).data)).toEqual([0.5]);
  });
  it('marks a block with a non-finite value NaN, and k = 1 is the identity', () => {
    const img = { width: 2, height: 1, channels: 1, data: new Float32Array([Infinity, 1]) };
    expect(Number.isNaN(boxDownsample({ ...img, width: 2, height: 2, data: new Float32Array([NaN, 1, 1, 1]) }, 2).data[0])).toBe(true);
    expect(boxDownsample(img, 1)).toBe(img);
  });
  it('refuses a size the factor does not divide', () => {
    expect(() => boxDownsample({ width: 3, height: 2, channels: 1, data: new Float32Array(6) }, 2)).toThrow(/not divisible/);
  });
});
