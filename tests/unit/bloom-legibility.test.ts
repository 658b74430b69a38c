import { describe, expect, it } from 'vitest';
import { bloomLegibility } from '../../server/metrics/bloom-legibility.js';

/** A 7 x 7 frame (one 7 x 7 window) over a base of 1, the effect's log contrast given per pixel. */
const frame = (contrast: (i: number) => number) => Float64Array.from({ length: 49 }, (_, i) => Math.exp(contrast(i)));
const base = new Float64Array(49).fill(1);
const stripes = (i: number) => (i % 7) % 2;

describe('bloom legibility: SSIM structure term and peak contrast of an effect without and with bloom', () => {
  it('a bloom that scales and lifts the raw contrast keeps its structure: correlation 1, peak ratio by hand', () => {
    // ln contrast a (0 or 1) without bloom, 2a + 1 with: perfectly correlated, peaks 1 and 3.
    const l = bloomLegibility(
      frame(stripes),
      frame((i) => 2 * stripes(i) + 1),
      base,
      7,
    );
    expect(l.structure).toBeCloseTo(1, 12);
    expect(l.peakRatio).toBeCloseTo(1 / 3, 12);
  });

  it('an effect absent without bloom: structure 0 and peak ratio 0 (bloom is its only shape)', () => {
    const l = bloomLegibility(base, frame(stripes), base, 7);
    expect(l.structure).toBe(0);
    expect(l.peakRatio).toBe(0);
  });

  it('a bloom that inverts the structure correlates -1', () => {
    expect(
      bloomLegibility(
        frame(stripes),
        frame((i) => 1 - stripes(i)),
        base,
        7,
      ).structure,
    ).toBeCloseTo(-1, 12);
  });

  it('nothing added with bloom: both undefined (NaN), not a pass', () => {
    const l = bloomLegibility(frame(stripes), base, base, 7);
    expect(l.structure).toBeNaN();
    expect(l.peakRatio).toBeNaN();
  });

  it('zero and negative luminance are floored at 1e-6, not NaN', () => {
    const l = bloomLegibility(new Float64Array(49), frame(stripes), new Float64Array(49).fill(-1), 7);
    expect(l.structure).toBe(0);
    expect(l.peakRatio).toBe(0);
  });

  it('rejects frames of different sizes or a width that does not divide them', () => {
    expect(() => bloomLegibility(base, new Float64Array(48), base, 7)).toThrow(RangeError);
    expect(() => bloomLegibility(base, base, base, 5)).toThrow(RangeError);
  });
});
