import { describe, expect, it } from 'vitest';
import { logSeparation, meanAbsChange, monotoneBreaks, variationRate } from '../../mechanisms/reentry/field-rates.js';
import { correlation } from '../../server/stats/statistics.js';

const samples = (f: (t: number) => number, n = 1001) => {
  const t = Array.from({ length: n }, (_, i) => i / (n - 1));
  // Shuffled order: the rate sorts by t itself.
  const order = t.map((_, i) => (i * 7919) % n);
  return { t: order.map((i) => t[i]!), v: order.map((i) => f(t[i]!)) };
};

describe('variationRate', () => {
  it('is the mean |dv/dt|: 4 f for sin(2 pi f t) over f whole cycles', () => {
    // TV of sin(2 pi f t) over [0, 1] with f whole cycles is 4 f.
    expect(
      variationRate(
        samples((t) => Math.sin(2 * Math.PI * 2 * t)),
        0,
        1,
      ),
    ).toBeCloseTo(8, 3);
    expect(
      variationRate(
        samples((t) => Math.sin(2 * Math.PI * 5 * t)),
        0,
        1,
      ),
    ).toBeCloseTo(20, 2);
  });
  it('is |slope| for a line, over a sub-range', () => {
    expect(
      variationRate(
        samples((t) => 3 - 2 * t),
        0.25,
        0.75,
      ),
    ).toBeCloseTo(2, 9);
  });
  it('is 0 for a constant and NaN with fewer than two samples or no span', () => {
    expect(
      variationRate(
        samples(() => 0.5),
        0,
        1,
      ),
    ).toBe(0);
    expect(variationRate({ t: [0.5], v: [1] }, 0, 1)).toBeNaN();
    expect(
      variationRate(
        samples((t) => t),
        0.5,
        0.5,
      ),
    ).toBeNaN();
  });
});

describe('meanAbsChange, logSeparation', () => {
  it('mean |b - a| of pairs', () => {
    expect(meanAbsChange([0, 1, 2], [1, 1, 0])).toBeCloseTo(1, 12);
    expect(meanAbsChange([], [])).toBeNaN();
    expect(meanAbsChange([1], [1, 2])).toBeNaN();
  });
  it('|ln(a / b)|, symmetric, NaN for non-positive rates', () => {
    expect(logSeparation(2, 1)).toBeCloseTo(Math.LN2, 12);
    expect(logSeparation(1, 2)).toBeCloseTo(Math.LN2, 12);
    expect(logSeparation(3, 3)).toBe(0);
    expect(logSeparation(0, 1)).toBeNaN();
    expect(logSeparation(Number.NaN, 1)).toBeNaN();
  });
});

describe('monotoneBreaks', () => {
  it('sums the drops of a rising field and the rises of a falling one, in t order', () => {
    const s = { t: [0.3, 0, 0.2, 0.1], v: [0.5, 0, 0.6, 0.2] };
    // In t order: 0, 0.2, 0.6, 0.5: one drop of 0.1.
    expect(monotoneBreaks(s, true)).toBeCloseTo(0.1, 12);
    expect(monotoneBreaks(s, false)).toBeCloseTo(0.6, 12);
    expect(
      monotoneBreaks(
        samples((t) => t * t),
        true,
      ),
    ).toBe(0);
  });
});

describe('correlation', () => {
  it('is +1 and -1 for exact lines, NaN for zero variance or one sample', () => {
    expect(correlation([1, 2, 3], [2, 4, 6])).toBeCloseTo(1, 12);
    expect(correlation([1, 2, 3], [3, 2, 1])).toBeCloseTo(-1, 12);
    // Hand-computed: x = (0, 1, 2), y = (0, 2, 1): sxy = 1, sxx = 2, syy = 2 -> 0.5.
    expect(correlation([0, 1, 2], [0, 2, 1])).toBeCloseTo(0.5, 12);
    expect(correlation([1, 2, 3], [5, 5, 5])).toBeNaN();
    expect(correlation([1], [1])).toBeNaN();
  });
});
