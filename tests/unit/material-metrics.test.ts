import { describe, expect, it } from 'vitest';
import { classifyMetalness } from '../../mechanisms/material-plate/metrics.js';
import { bundleColourError, insideIdentity, transitionWeight } from '../../mechanisms/material-terrain/metrics.js';
import {
  bandFadeWeight,
  detailBands,
  lavaEmission,
  meanNormalVariance,
  planckRelative,
  removedSlopeVariance,
  transferredVariance,
  unitNormalFromXY,
} from '../../mechanisms/shared/material-formulas.js';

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
    expect(
      classify([
        [0.9995, 0.0005],
        [1, 0],
      ]),
    ).toEqual({ interior: 0, boundary: 0, covered: 4 });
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
    expect(
      classify([
        [NaN, NaN],
        [NaN, NaN],
      ]),
    ).toEqual({ interior: 0, boundary: 0, covered: 0 });
  });
});

describe('band-limited slope variance (seed: v_j = (2 pi A_j f_j)^2 / 2 (1 - w_j^2))', () => {
  it('a random-phase sinusoid of 1 cm at 8 cycles/m: (2 pi 0.08)^2 / 2 removed when faded out, 3/4 of it at w = 1/2, none when kept', () => {
    expect(removedSlopeVariance(0.01, 8, 0)).toBeCloseTo(0.12633, 5);
    expect(removedSlopeVariance(0.01, 8, 0.5)).toBeCloseTo(0.094748, 5);
    expect(removedSlopeVariance(0.01, 8, 1)).toBe(0);
    expect(() => removedSlopeVariance(0.01, 8, Number.NaN)).toThrow(RangeError);
  });

  it('a band fades from 1 at 0.25 cycles per pixel to 0 at Nyquist, half way at 0.375', () => {
    expect([bandFadeWeight(0.1), bandFadeWeight(0.25), bandFadeWeight(0.375), bandFadeWeight(0.5), bandFadeWeight(2)]).toEqual([
      1, 1, 0.5, 0, 0,
    ]);
  });

  it('bands double in frequency and halve in amplitude; their removed variances add, scaled by the height weight squared, then clamped', () => {
    const bands = detailBands(2, 0.01, 0.5);
    expect(bands).toEqual([
      { amplitudeMeters: 0.01, cyclesPerPeriod: 2, cyclesPerMeter: 4 },
      { amplitudeMeters: 0.005, cyclesPerPeriod: 4, cyclesPerMeter: 8 },
    ]);
    // finest band at 1 cycle/px -> band 0 at 0.5: both gone, each (2 pi 0.04)^2 / 2 = 0.031583
    expect(transferredVariance(bands, 1, 1, 1)).toBeCloseTo(0.063165, 5);
    expect(transferredVariance(bands, 1, 0.6, 1)).toBeCloseTo(0.022739, 5);
    // finest band at 0.5 -> band 0 at 0.25 kept: only band 1 removed
    expect(transferredVariance(bands, 0.5, 1, 1)).toBeCloseTo(0.031583, 5);
    expect(transferredVariance(bands, 0.1, 1, 1)).toBe(0);
    expect(transferredVariance(bands, 1, 1, 8)).toBe(0.18);
  });
});

describe('lava blackbody ramp', () => {
  it('is Planck radiance relative to 550 nm at the hot end: 1 there, (550/610)^5 e^(c2/(550 T) - c2/(610 T)) in red', () => {
    expect(planckRelative(550, 2200, 2200)).toBeCloseTo(1, 12);
    expect(planckRelative(610, 2200, 2200)).toBeCloseTo(1.9192, 3);
    expect(() => planckRelative(550, 0, 2200)).toThrow(RangeError);
  });

  it('emits scale x m x Planck(T(m)): the scale in green when fully molten, nothing when solid, far less than half at half melt', () => {
    expect(lavaEmission(1, 8)[1]).toBeCloseTo(8, 10);
    expect(lavaEmission(0, 8)).toEqual([0, 0, 0]);
    expect(lavaEmission(0.5, 8)[1]).toBeLessThan(0.1);
  });
});

describe('terrain identity bundles', () => {
  it('a colour is its bundle times the best scale inside the allowed range', () => {
    const grass = [0.09, 0.16, 0.04];
    expect(
      bundleColourError(
        grass.map((c) => c * 1.05),
        grass,
        [0.9, 1.1],
      ),
    ).toBeCloseTo(0, 12);
    expect(
      bundleColourError(
        grass.map((c) => c * 1.05),
        grass,
      ),
    ).toBeCloseTo(0.008, 12);
    expect(
      bundleColourError(
        grass.map((c) => c * 1.3),
        grass,
        [0.9, 1.1],
      ),
    ).toBeCloseTo(0.032, 12);
    expect(bundleColourError([0.9, 0.9, 0.9], [0.3, 0.24, 0.16])).toBeCloseTo(0.74, 12);
  });

  it('a transition weight is the colour projected on the segment between the two bundles, with its distance off it', () => {
    const a = [0.3, 0.24, 0.16];
    const b = [0.55, 0.45, 0.3];
    const mid = a.map((c, i) => 0.25 * c + 0.75 * b[i]!);
    expect(transitionWeight(mid, a, b).w).toBeCloseTo(0.25, 12);
    expect(transitionWeight(mid, a, b).residual).toBeCloseTo(0, 12);
    expect(transitionWeight([0.9, 0.9, 0.9], a, b).residual).toBeGreaterThan(0.3);
    expect(() => transitionWeight(mid, a, a)).toThrow(RangeError);
  });

  it('inside an identity: every neighbour within r is covered and carries the same id', () => {
    const width = 7;
    const height = 7;
    const data = new Float32Array(width * height * 4);
    for (let y = 0; y < height; y++) for (let x = 0; x < width; x++) data[(y * width + x) * 4] = x < 3 ? 0 : 1;
    const id = { name: 'semantic-id', role: 'r', arm: 'a', width, height, channels: 4, data };
    const covered = new Uint8Array(width * height).fill(1);
    const inside = insideIdentity(id, covered, 1);
    const columns = [...new Set([...inside.keys()].filter((i) => inside[i]).map((i) => i % width))];
    expect(columns).toEqual([1, 4, 5]);
    expect(inside.reduce((a, b) => a + b, 0)).toBe(15);
    covered[2 * width + 5] = 0;
    expect(insideIdentity(id, covered, 1).reduce((a, b) => a + b, 0)).toBe(15 - 6);
  });
});

describe('footprint normal statistic (seed: var = max(1 - dot(m, m), 0) of the unnormalized mean m)', () => {
  it('identical normals have no variance; two orthogonal ones have mean length^2 1/2; opposite ones cancel to 1', () => {
    expect(meanNormalVariance([[0, 0, 1]])).toBe(0);
    expect(
      meanNormalVariance([
        [0, 0, 1],
        [0, 0, 1],
        [0, 0, 1],
        [0, 0, 1],
      ]),
    ).toBe(0);
    expect(
      meanNormalVariance([
        [1, 0, 0],
        [0, 0, 1],
      ]),
    ).toBeCloseTo(0.5, 12);
    expect(
      meanNormalVariance([
        [1, 0, 0],
        [-1, 0, 0],
      ]),
    ).toBe(1);
    expect(() => meanNormalVariance([])).toThrow(RangeError);
  });

  it('never negative when rounding leaves |m| a hair above 1', () => {
    expect(meanNormalVariance([[0, 0, 1.0001]])).toBe(0);
  });

  it('a tangent normal is rebuilt from x, y with z >= 0 (0 past the unit circle), NaN refused', () => {
    expect(unitNormalFromXY(0.6, 0)).toEqual([0.6, 0, 0.8]);
    expect(unitNormalFromXY(0, 0)).toEqual([0, 0, 1]);
    expect(unitNormalFromXY(1, 0.1)[2]).toBe(0);
    expect(() => unitNormalFromXY(Number.NaN, 0)).toThrow(RangeError);
  });
});
