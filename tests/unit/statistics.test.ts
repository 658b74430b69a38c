import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import {
  bootstrapCi,
  coefficientOfVariation,
  mean,
  median,
  mulberry32,
  pairDeltas,
  precisionReached,
  quantile,
  relativeHalfWidth,
  sampleStdDev,
  unpairedMedianDifferenceCi,
} from '../../server/stats/statistics.js';

const finite = fc.double({ noNaN: true, noDefaultInfinity: true });

describe('quantile', () => {
  it('interpolates between order statistics (R type 7)', () => {
    // [1,2,3,4], q=0.25: h = 3*0.25 = 0.75 -> 1 + 0.75*(2-1) = 1.75
    expect(quantile([4, 1, 3, 2], 0.25)).toBe(1.75);
    // q=0.95: h = 2.85 -> 3 + 0.85*(4-3) = 3.85
    expect(quantile([1, 2, 3, 4], 0.95)).toBeCloseTo(3.85, 12);
    // [10..50], q=0.9: h = 4*0.9 = 3.6 -> 40 + 0.6*10 = 46
    expect(quantile([50, 10, 40, 20, 30], 0.9)).toBeCloseTo(46, 12);
    expect(quantile([1, 2, 3, 4], 0)).toBe(1);
    expect(quantile([1, 2, 3, 4], 1)).toBe(4);
  });

  it('does not mutate its input', () => {
    const xs = [3, 1, 2];
    quantile(xs, 0.5);
    expect(xs).toEqual([3, 1, 2]);
  });

  it('returns NaN for empty input and the value for one sample', () => {
    expect(quantile([], 0.5)).toBeNaN();
    expect(quantile([7], 0.3)).toBe(7);
  });

  it('rejects non-finite values by index and q outside [0, 1]', () => {
    expect(() => quantile([1, NaN, 3], 0.5)).toThrow(RangeError);
    expect(() => quantile([1, NaN, 3], 0.5)).toThrow(/values\[1\]/);
    expect(() => quantile([1, 2, Infinity], 0.5)).toThrow(/values\[2\]/);
    expect(() => quantile([1, 2], -0.01)).toThrow(RangeError);
    expect(() => quantile([1, 2], 1.01)).toThrow(RangeError);
    expect(() => quantile([1, 2], NaN)).toThrow(RangeError);
  });

  it('handles huge values without overflow', () => {
    // h = 0.5 -> 1e300 + 0.5*(3e300 - 1e300) = 2e300
    expect(quantile([1e300, 3e300], 0.5)).toBeCloseTo(2e300, -288);
    // b - a = 3.4e308 overflows; the two-product form gives 0.5*(-1.7e308) + 0.5*1.7e308 = 0
    expect(quantile([-1.7e308, 1.7e308], 0.5)).toBe(0);
  });

  it('handles quantized values', () => {
    // Timer quantized to 0.1 ms: sorted [1.0,1.0,1.1,1.1,1.1,1.2]; p50: h = 2.5 -> 1.1; p95: h = 4.75 -> 1.1 + 0.75*0.1 = 1.175
    const xs = [1.1, 1.0, 1.2, 1.1, 1.0, 1.1];
    expect(median(xs)).toBe(1.1);
    expect(quantile(xs, 0.95)).toBeCloseTo(1.175, 12);
  });

  it('is monotone in q and lies within [min, max] (property)', () => {
    fc.assert(
      fc.property(
        fc.array(finite, { minLength: 1, maxLength: 40 }),
        fc.double({ min: 0, max: 1, noNaN: true }),
        fc.double({ min: 0, max: 1, noNaN: true }),
        (xs, q1, q2) => {
          const [lo, hi] = q1 <= q2 ? [q1, q2] : [q2, q1];
          const a = quantile(xs, lo);
          const b = quantile(xs, hi);
          const min = Math.min(...xs);
          const max = Math.max(...xs);
          return a <= b && a >= min && b <= max;
        },
      ),
    );
  });
});

describe('median, mean, sampleStdDev, coefficientOfVariation', () => {
  it('matches hand-computed values', () => {
    expect(median([3, 1, 2])).toBe(2);
    expect(median([4, 1, 3, 2])).toBe(2.5); // (2 + 3) / 2
    expect(mean([1, 2, 3, 4])).toBe(2.5); // 10 / 4
    // [2,4,4,4,5,5,7,9]: mean 5; squared deviations 9+1+1+1+0+0+4+16 = 32; sqrt(32/7) = 2.1380899352993950
    const xs = [2, 4, 4, 4, 5, 5, 7, 9];
    expect(mean(xs)).toBeCloseTo(5, 12);
    expect(sampleStdDev(xs)).toBeCloseTo(2.138089935299395, 12);
    // cv = 2.1380899352993950 / 5 = 0.4276179870598790; the sign of the mean does not matter
    expect(coefficientOfVariation(xs)).toBeCloseTo(0.427617987059879, 12);
    expect(coefficientOfVariation(xs.map((x) => -x))).toBeCloseTo(0.427617987059879, 12);
  });

  it('gives exactly zero spread for identical samples (zero variance)', () => {
    const xs = [0.1, 0.1, 0.1];
    expect(mean(xs)).toBe(0.1);
    expect(sampleStdDev(xs)).toBe(0);
    expect(coefficientOfVariation(xs)).toBe(0);
    expect(sampleStdDev([1e300, 1e300])).toBe(0);
  });

  it('treats one sample as unknown spread and empty input as NaN', () => {
    expect(mean([4])).toBe(4);
    expect(median([4])).toBe(4);
    expect(sampleStdDev([4])).toBeNaN();
    expect(coefficientOfVariation([4])).toBeNaN();
    expect(mean([])).toBeNaN();
    expect(median([])).toBeNaN();
    expect(sampleStdDev([])).toBeNaN();
    expect(coefficientOfVariation([])).toBeNaN();
  });

  it('returns NaN cv when the mean is zero', () => {
    expect(coefficientOfVariation([-1, 1])).toBeNaN();
    expect(coefficientOfVariation([0, 0])).toBeNaN();
  });

  it('rejects NaN input', () => {
    expect(() => mean([1, NaN])).toThrow(/values\[1\]/);
    expect(() => sampleStdDev([NaN, 1])).toThrow(/values\[0\]/);
    expect(() => coefficientOfVariation([1, -Infinity])).toThrow(RangeError);
  });

  it('handles huge values (1e300) without overflow', () => {
    // mean (1e300 + 3e300)/2 = 2e300; deviations ±1e300 -> sqrt((1e600 + 1e600)/1) = sqrt(2)*1e300
    expect(mean([1e300, 3e300])).toBeCloseTo(2e300, -288);
    expect(sampleStdDev([1e300, 3e300]) / 1e300).toBeCloseTo(Math.SQRT2, 12);
    expect(coefficientOfVariation([1e300, 3e300])).toBeCloseTo(Math.SQRT2 / 2, 12);
    // A plain sum would overflow: 1.7e308 + 1.7e308 = Infinity
    expect(mean([1.7e308, 1.7e308])).toBe(1.7e308);
    expect(mean([1.7e308, -1.7e308])).toBe(0);
  });
});

describe('mulberry32', () => {
  it('is deterministic, seed-dependent and in [0, 1)', () => {
    const a = mulberry32(42);
    const b = mulberry32(42);
    const xs = Array.from({ length: 1000 }, () => a());
    expect(Array.from({ length: 1000 }, () => b())).toEqual(xs);
    expect(xs.every((x) => x >= 0 && x < 1)).toBe(true);
    expect(mulberry32(43)()).not.toBe(xs[0]);
    // Mean of 1000 uniforms is 0.5 ± 0.0091 (sd 1/sqrt(12000)); allow ~5 sd
    expect(mean(xs)).toBeCloseTo(0.5, 1);
  });
});

describe('bootstrapCi', () => {
  it('returns NaN for empty input', () => {
    const ci = bootstrapCi([], median, { seed: 1 });
    expect(ci).toMatchObject({ n: 0, iterations: 2000, confidence: 0.95 });
    expect(ci.estimate).toBeNaN();
    expect(ci.low).toBeNaN();
    expect(ci.high).toBeNaN();
  });

  it('collapses to the estimate for one sample and for identical samples', () => {
    expect(bootstrapCi([5], median, { seed: 1 })).toEqual({ estimate: 5, low: 5, high: 5, confidence: 0.95, iterations: 2000, n: 1 });
    expect(bootstrapCi([2.5, 2.5, 2.5, 2.5], median, { seed: 9 })).toMatchObject({ estimate: 2.5, low: 2.5, high: 2.5, n: 4 });
  });

  it('matches the hand-derived bootstrap distribution for two samples', () => {
    // For [0, 10] resampled medians are 0, 5, 10 with probability 1/4, 1/2, 1/4.
    // ~500 of 2000 replicates are 0 and ~500 are 10, so the 2.5% and 97.5% quantiles are 0 and 10.
    const ci = bootstrapCi([0, 10], median, { seed: 7 });
    expect(ci).toMatchObject({ estimate: 5, low: 0, high: 10, n: 2 });
  });

  it('honours iterations, confidence and the statistic', () => {
    const xs = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10];
    const wide = bootstrapCi(xs, mean, { seed: 3, iterations: 500, confidence: 0.99 });
    const narrow = bootstrapCi(xs, mean, { seed: 3, iterations: 500, confidence: 0.5 });
    expect(wide.estimate).toBe(5.5);
    expect(wide.iterations).toBe(500);
    expect(wide.high - wide.low).toBeGreaterThan(narrow.high - narrow.low);
  });

  it('stays within the data range for quantized values', () => {
    const ci = bootstrapCi([1, 1, 2, 2, 2, 3, 3, 4], median, { seed: 11 });
    expect(ci.estimate).toBe(2);
    expect(ci.low).toBeGreaterThanOrEqual(1);
    expect(ci.high).toBeLessThanOrEqual(4);
    expect(ci.low).toBeLessThanOrEqual(2);
    expect(ci.high).toBeGreaterThanOrEqual(2);
  });

  it('rejects bad options and NaN input', () => {
    expect(() => bootstrapCi([1, 2], median, { seed: 1, iterations: 0 })).toThrow(RangeError);
    expect(() => bootstrapCi([1, 2], median, { seed: 1, iterations: 1.5 })).toThrow(RangeError);
    expect(() => bootstrapCi([1, 2], median, { seed: 1, confidence: 1 })).toThrow(RangeError);
    expect(() => bootstrapCi([1, NaN], median, { seed: 1 })).toThrow(/values\[1\]/);
  });

  const samples = fc.array(fc.double({ min: -1e6, max: 1e6, noNaN: true }), { minLength: 1, maxLength: 30 });

  it('median CI contains the estimate (property)', () => {
    fc.assert(
      fc.property(samples, fc.integer(), (xs, seed) => {
        const ci = bootstrapCi(xs, median, { seed, iterations: 200 });
        return ci.low <= ci.estimate && ci.estimate <= ci.high;
      }),
    );
  });

  it('is deterministic for a seed (property)', () => {
    fc.assert(
      fc.property(samples, fc.integer(), (xs, seed) => {
        const opts = { seed, iterations: 100 };
        expect(bootstrapCi(xs, median, opts)).toEqual(bootstrapCi(xs, median, opts));
      }),
    );
  });
});

describe('pairDeltas', () => {
  it('subtracts baseline from candidate element-wise', () => {
    expect(pairDeltas([1, 2, 3], [1.5, 2, 2])).toEqual([0.5, 0, -1]);
    expect(pairDeltas([], [])).toEqual([]);
  });

  it('rejects mismatched lengths', () => {
    expect(() => pairDeltas([1, 2], [1])).toThrow(RangeError);
  });
});

describe('relativeHalfWidth and precisionReached', () => {
  const ci = { low: 9, high: 11, estimate: 10 }; // half-width 1, relative 1/10

  it('computes the relative half-width', () => {
    expect(relativeHalfWidth(ci)).toBe(0.1);
    expect(relativeHalfWidth({ low: -11, high: -9, estimate: -10 })).toBe(0.1);
    expect(relativeHalfWidth({ low: -1, high: 1, estimate: 0 })).toBe(Infinity);
    expect(relativeHalfWidth({ low: 0, high: 0, estimate: 0 })).toBe(0);
  });

  it('accepts either target', () => {
    expect(precisionReached(ci, { relative: 0.1 })).toBe(true);
    expect(precisionReached(ci, { relative: 0.05 })).toBe(false);
    expect(precisionReached(ci, { absolute: 1 })).toBe(true);
    expect(precisionReached(ci, { absolute: 0.5 })).toBe(false);
    expect(precisionReached(ci, { absolute: 0.5, relative: 0.1 })).toBe(true);
    expect(precisionReached(ci, { absolute: 2, relative: 0.01 })).toBe(true);
  });

  it('is false with no target or a non-finite CI', () => {
    expect(precisionReached(ci, {})).toBe(false);
    expect(precisionReached({ low: NaN, high: NaN, estimate: NaN }, { absolute: 1 })).toBe(false);
    expect(precisionReached({ low: -Infinity, high: 1, estimate: 0 }, { relative: 1 })).toBe(false);
  });
});

describe('unpairedMedianDifferenceCi', () => {
  it('estimates median(candidate) - median(baseline) and brackets it', () => {
    // medians: baseline [1, 2, 3] -> 2, candidate [11, 12, 13] -> 12: difference 10
    const ci = unpairedMedianDifferenceCi([1, 2, 3], [11, 12, 13], { seed: 3 });
    expect(ci.estimate).toBe(10);
    expect(ci.low).toBeLessThanOrEqual(10);
    expect(ci.high).toBeGreaterThanOrEqual(10);
  });
  it('is wider than the paired CI when a shared drift dominates the spread', () => {
    // both arms drift together from 0 to 99; the candidate is always exactly 1 slower
    const base = Array.from({ length: 100 }, (_, i) => i);
    const cand = base.map((x) => x + 1);
    const unpaired = unpairedMedianDifferenceCi(base, cand, { seed: 1 });
    const paired = bootstrapCi(pairDeltas(base, cand), median, { seed: 1 });
    expect(paired.high - paired.low).toBe(0);
    expect(unpaired.high - unpaired.low).toBeGreaterThan(10);
  });
  it('is NaN for an empty arm and refuses NaN samples', () => {
    expect(Number.isNaN(unpairedMedianDifferenceCi([], [1], { seed: 1 }).estimate)).toBe(true);
    expect(() => unpairedMedianDifferenceCi([NaN], [1], { seed: 1 })).toThrow(RangeError);
  });
});

describe('quantized timestamps (property)', () => {
  it('bootstrap CIs of 0.1 ms-quantized samples stay within the data range and are deterministic', () => {
    fc.assert(
      fc.property(fc.array(fc.integer({ min: 0, max: 500 }), { minLength: 2, maxLength: 60 }), fc.integer(), (ticks, seed) => {
        const values = ticks.map((t) => t / 10);
        const a = bootstrapCi(values, median, { seed, iterations: 200 });
        const b = bootstrapCi(values, median, { seed, iterations: 200 });
        expect(a).toEqual(b);
        expect(a.low).toBeGreaterThanOrEqual(Math.min(...values));
        expect(a.high).toBeLessThanOrEqual(Math.max(...values));
      }),
    );
  });
});
