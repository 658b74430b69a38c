import { describe, it, expect } from 'vitest';
import { classifyMetalness } from '../../mechanisms/material-plate/metrics.js';

/** A 4-channel image whose channel 0 is `metal[y][x]`; channels 1..3 hold junk that must be ignored. */
function image(metal: number[][]): { data: Float32Array; width: number; height: number } {
  const height = metal.length;
  const width = metal[0]!.length;
  const data = new Float32Array(width * height * 4).fill(0.5);
  metal.forEach((row, y) => row.forEach((v, x) => (data[(y * width + x) * 4] = v)));
  return { data, width, height };
}
const classify = (metal: number[][]) => {
  const { data, width, height } = image(metal);
  return classifyMetalness(data, width, height, 4);
};

describe('classifyMetalness', () => {
  it('counts a filtered pixel on a hard 0|1 edge as boundary', () => {
    // left half dielectric, right half metal; (1,1) is filtered to 0.5: its 3x3 spans 0..1, range 1 >= 0.25
    const r = classify([
      [0, 0, 1, 1],
      [0, 0.5, 1, 1],
      [0, 0, 1, 1],
      [0, 0, 1, 1],
    ]);
    expect(r).toEqual({ interior: 0, boundary: 1, covered: 16 });
  });

  it('counts a flat 0.78 mixture as interior everywhere', () => {
    // every 3x3 range is 0 < 0.25; |0.78 - 1| = 0.22 > 1e-3
    const flat = Array.from({ length: 4 }, () => [0.78, 0.78, 0.78, 0.78]);
    expect(classify(flat)).toEqual({ interior: 16, boundary: 0, covered: 16 });
  });

  it('treats values within 1e-3 of an endpoint as endpoints', () => {
    // 0.9995 and 0.0005 are 5e-4 from 1 and 0: covered, neither interior nor boundary
    expect(classify([[0.9995, 0.0005], [1, 0]])).toEqual({ interior: 0, boundary: 0, covered: 4 });
  });

  it('splits interior and boundary at a 3x3 range of 0.25', () => {
    // 0.5 next to 0.75: range 0.25 -> boundary (both pixels); 0.5 next to 0.625: range 0.125 -> interior
    expect(classify([[0.5, 0.75]])).toEqual({ interior: 0, boundary: 2, covered: 2 });
    expect(classify([[0.5, 0.625]])).toEqual({ interior: 2, boundary: 0, covered: 2 });
  });

  it('does not cover NaN or infinite pixels, nor let them widen a neighbourhood', () => {
    // 4x4 flat 0.78 with two NaNs and one Infinity: covered 16 - 3 = 13, all interior
    const m = Array.from({ length: 4 }, () => [0.78, 0.78, 0.78, 0.78]);
    m[0]![0] = NaN;
    m[2]![1] = NaN;
    m[3]![3] = Infinity;
    expect(classify(m)).toEqual({ interior: 13, boundary: 0, covered: 13 });
    expect(classify([[NaN, NaN], [NaN, NaN]])).toEqual({ interior: 0, boundary: 0, covered: 0 });
  });
});
