import { describe, expect, it } from 'vitest';
import { bloomNodeReference, gaussianCoefficients, type Rgb } from '../../mechanisms/material-plate/bloom-reference.js';

const settings = { strength: 0.6, radius: 0.2, threshold: 0, smoothWidth: 0.01, resolutionScale: 0.5 };

function image(width: number, height: number, value: (x: number, y: number) => number): Rgb {
  const data = new Float32Array(width * height * 3);
  for (let y = 0; y < height; y++) for (let x = 0; x < width; x++) data.fill(value(x, y), (y * width + x) * 3, (y * width + x + 1) * 3);
  return { width, height, data };
}

describe('BloomNode reference', () => {
  it('uses the unnormalized Gaussian of BloomNode: radius 6 sums to 0.99453 (hand-computed)', () => {
    const c = gaussianCoefficients(6);
    expect(c[0]).toBeCloseTo(0.39894 / 2, 6);
    expect(c[0]! + 2 * c.slice(1).reduce((a, b) => a + b, 0)).toBeCloseTo(0.99453, 4);
  });

  it('turns a uniform frame into strength * sum of mip factors * the blur gains', () => {
    const out = bloomNodeReference(
      image(64, 64, () => 1),
      settings,
    );
    const gain = (r: number) => {
      const c = gaussianCoefficients(r);
      return (c[0]! + 2 * c.slice(1).reduce((a, b) => a + b, 0)) ** 2;
    };
    // Factors 1, 0.8, 0.6, 0.4, 0.2 lerped toward 1.2 - f by radius 0.2: 0.84, 0.72, 0.6, 0.48, 0.36.
    let carried = 1;
    let expected = 0;
    [6, 10, 14, 18, 22].forEach((r, i) => {
      carried *= gain(r);
      expected += 0.6 * [0.84, 0.72, 0.6, 0.48, 0.36][i]! * carried;
    });
    for (const v of out.data) expect(v).toBeCloseTo(expected, 5);
  });

  it('adds nothing for a frame below the threshold, and nothing for a black frame', () => {
    const dim = bloomNodeReference(
      image(32, 32, () => 0.5),
      { ...settings, threshold: 1 },
    );
    expect(Math.max(...dim.data)).toBe(0);
    expect(
      Math.max(
        ...bloomNodeReference(
          image(32, 32, () => 0),
          settings,
        ).data,
      ),
    ).toBe(0);
  });

  it('spreads a centred bright square symmetrically and beyond itself', () => {
    const out = bloomNodeReference(
      image(64, 64, (x, y) => (x >= 28 && x < 36 && y >= 28 && y < 36 ? 10 : 0)),
      settings,
    );
    const at = (x: number, y: number) => out.data[(y * 64 + x) * 3]!;
    expect(at(10, 32)).toBeGreaterThan(0);
    expect(at(10, 32)).toBeCloseTo(at(53, 32), 6);
    expect(at(32, 10)).toBeCloseTo(at(32, 53), 6);
    expect(at(32, 32)).toBeGreaterThan(at(10, 32));
  });
});
