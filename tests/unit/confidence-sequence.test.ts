import { describe, expect, it } from 'vitest';
import {
  binomialCdf,
  medianConfidenceSequence,
  medianSequenceRanks,
  minimumDetectableEffect,
  mixSeed,
  normalMixtureBoundary,
  seededCoin,
  tunedRho,
} from '../../server/stats/confidence-sequence.js';
import { mulberry32 } from '../../server/stats/statistics.js';

describe('normalMixtureBoundary and tunedRho', () => {
  it('matches the closed form', () => {
    // v = 2, rho = 2, alpha = 0.05: sqrt(4 * ln(4 / (2 * 0.0025))) = sqrt(4 * ln 800) = 5.170923...
    expect(normalMixtureBoundary(2, 2, 0.05)).toBeCloseTo(Math.sqrt(4 * Math.log(800)), 12);
    expect(normalMixtureBoundary(2, 2, 0.05)).toBeCloseTo(5.170923216474183, 12);
  });

  it('tunes rho to the smallest boundary at the horizon, near Howard et al.s approximation', () => {
    const v = 10;
    const rho = tunedRho(v, 0.05);
    for (const k of [0.8, 0.95, 1.05, 1.25])
      expect(normalMixtureBoundary(v, rho, 0.05)).toBeLessThanOrEqual(normalMixtureBoundary(v, rho * k, 0.05));
    // approximation rho = v / (2 ln(1/alpha) + ln(1 + 2 ln(1/alpha))) = 10 / 7.93 = 1.26
    const approx = v / (2 * Math.log(20) + Math.log(1 + 2 * Math.log(20)));
    expect(Math.abs(rho / approx - 1)).toBeLessThan(0.05);
  });
});

describe('medianConfidenceSequence', () => {
  const opts = { confidence: 0.95, horizon: 40 };

  it('bounds the median by order statistics floor(n/2 - u) + 1 and ceil(n/2 + u)', () => {
    // n = 40 at its horizon: u = 9.70..., ranks floor(20 - 9.70) + 1 = 11 and ceil(29.70) = 30
    const u = normalMixtureBoundary(10, tunedRho(10, 0.05), 0.05);
    expect(u).toBeGreaterThan(9);
    expect(u).toBeLessThan(10);
    expect(medianSequenceRanks(40, opts)).toEqual({ lowRank: 11, highRank: 30 });
    const xs = Array.from({ length: 40 }, (_, i) => 40 - i); // 40..1, order does not matter
    expect(medianConfidenceSequence(xs, opts)).toEqual({
      estimate: 20.5,
      low: 11,
      high: 30,
      confidence: 0.95,
      n: 40,
      lowRank: 11,
      highRank: 30,
    });
  });

  it('is unbounded while too few units are in, and for none', () => {
    const few = medianConfidenceSequence([1, 2, 3, 4, 5, 6, 7, 8], opts);
    expect(few.low).toBe(-Infinity);
    expect(few.high).toBe(Infinity);
    expect(few.estimate).toBe(4.5);
    const none = medianConfidenceSequence([], opts);
    expect(none.estimate).toBeNaN();
    expect([none.low, none.high, none.n]).toEqual([-Infinity, Infinity, 0]);
    expect(medianConfidenceSequence([5], opts).high).toBe(Infinity);
  });

  it('collapses to the value for identical units once bounded', () => {
    expect(
      medianConfidenceSequence(
        Array.from({ length: 40 }, () => 5.25),
        opts,
      ),
    ).toMatchObject({ estimate: 5.25, low: 5.25, high: 5.25 });
  });

  it('is wider at higher confidence and narrower with more units', () => {
    const xs = Array.from({ length: 100 }, (_, i) => i);
    const a = medianConfidenceSequence(xs, { confidence: 0.9, horizon: 100 });
    const b = medianConfidenceSequence(xs, { confidence: 0.99, horizon: 100 });
    expect(b.low).toBeLessThan(a.low);
    expect(b.high).toBeGreaterThan(a.high);
    const half = medianConfidenceSequence(
      xs.filter((_, i) => i % 2 === 0),
      { confidence: 0.9, horizon: 100 },
    );
    expect(half.high - half.low).toBeGreaterThan(a.high - a.low);
  });

  it('rejects non-finite units and bad options', () => {
    expect(() => medianConfidenceSequence([1, NaN], opts)).toThrow(/values\[1\]/);
    expect(() => medianConfidenceSequence([1], { confidence: 1, horizon: 4 })).toThrow(RangeError);
    expect(() => medianConfidenceSequence([1], { confidence: 0.9, horizon: 0 })).toThrow(RangeError);
  });

  it('covers the median at every n at once in at least the declared share of sequences (Cauchy units)', () => {
    // 1000 sequences of 200 standard Cauchy units (median 0, no mean), looked at every 10 units: a
    // sequence fails if any look excludes 0. The time-uniform bound allows 5%; 3 sigma of Monte Carlo error is 2 points.
    const rand = mulberry32(42);
    let failed = 0;
    for (let run = 0; run < 1000; run++) {
      const xs: number[] = [];
      let miss = false;
      for (let n = 1; n <= 200 && !miss; n++) {
        xs.push(Math.tan(Math.PI * (rand() - 0.5)));
        if (n % 10 === 0) {
          const ci = medianConfidenceSequence(xs, { confidence: 0.95, horizon: 200 });
          miss = ci.low > 0 || ci.high < 0;
        }
      }
      if (miss) failed++;
    }
    expect(failed / 1000).toBeLessThanOrEqual(0.05 + 0.02);
  });
});

describe('binomialCdf', () => {
  it('matches hand-computed values and edges', () => {
    expect(binomialCdf(1, 4, 0.5)).toBeCloseTo(5 / 16, 14); // (1 + 4) / 16
    expect(binomialCdf(0, 3, 0.2)).toBeCloseTo(0.512, 14); // 0.8^3
    expect(binomialCdf(-1, 3, 0.2)).toBe(0);
    expect(binomialCdf(3, 3, 0.2)).toBe(1);
    expect(binomialCdf(1, 3, 0)).toBe(1);
    expect(binomialCdf(1, 3, 1)).toBe(0);
    expect(binomialCdf(500, 1000, 0.5)).toBeCloseTo(0.5126125, 6); // 0.5 + P(X = 500) / 2
  });
});

describe('minimumDetectableEffect', () => {
  // 400 units evenly over [-2, 2): a uniform distribution with median 0
  const units = Array.from({ length: 400 }, (_, i) => (i - 199.5) / 100);
  const opts = (n: number) => ({ confidence: 0.95, horizon: n, power: 0.8 });

  it('is the distance from the median to the quantile the binomial power bound needs', () => {
    // n = 40: lowRank 11, so at most 10 of 40 units may fall at or below 0; P(Bin(40, pi) <= 10) >= 0.8
    // holds up to pi = 0.2062..., whose quantile of U[-2, 2) is -2 + 4 pi = -1.175: an MDE of 1.165-1.175
    const pi = 0.2062;
    expect(binomialCdf(10, 40, pi)).toBeGreaterThan(0.8);
    expect(binomialCdf(10, 40, pi + 0.01)).toBeLessThan(0.8);
    const mde = minimumDetectableEffect(units, 40, opts(40));
    expect(mde).toBeGreaterThan(1.15);
    expect(mde).toBeLessThan(1.18);
  });

  it('shrinks with more units and is Infinity where the sequence cannot be bounded', () => {
    const at = [20, 40, 80, 160].map((n) => minimumDetectableEffect(units, n, opts(n)));
    for (let i = 1; i < at.length; i++) expect(at[i]!).toBeLessThan(at[i - 1]!);
    expect(minimumDetectableEffect(units, 8, opts(8))).toBe(Infinity);
    expect(minimumDetectableEffect([1], 40, opts(40))).toBe(Infinity);
    expect(
      minimumDetectableEffect(
        Array.from({ length: 40 }, () => 3),
        40,
        opts(40),
      ),
    ).toBe(0);
    expect(() => minimumDetectableEffect(units, 40, { ...opts(40), power: 1 })).toThrow(RangeError);
  });
});

describe('mixSeed and seededCoin', () => {
  it('is deterministic per (seed, a, b) and about fair', () => {
    expect(mixSeed(7, 1, 2)).toBe(mixSeed(7, 1, 2));
    expect(mixSeed(7, 1, 2)).not.toBe(mixSeed(7, 2, 1));
    let heads = 0;
    for (let r = 0; r < 4000; r++) if (seededCoin(20250, 0, r)) heads++;
    // 3 sigma of a fair coin over 4000 flips: 95
    expect(Math.abs(heads - 2000)).toBeLessThan(95);
  });
});
