import { describe, expect, it } from 'vitest';
import { acesFilmic } from '../../mechanisms/lens-flare/derived.js';

describe("ACES filmic output transform (Hill's RRT + ODT fit)", () => {
  it('grey 1 at exposure 0.6 maps to the fit at 1: (1.0245786 - 0.000090537) / (0.983729 + 0.432951 + 0.238081)', () => {
    // Both matrices' rows sum to 1 (the last output row to 0.99999), so grey stays grey.
    const [r, g, b] = acesFilmic([1, 1, 1], 0.6);
    expect(r).toBeCloseTo(0.6191154, 6);
    expect(g).toBeCloseTo(0.6191154, 6);
    expect(b).toBeCloseTo(0.6191154 * 0.99999, 6);
  });

  it('clamps to [0, 1]: black to 0 (the fit is slightly negative there), very bright to 1', () => {
    expect(acesFilmic([0, 0, 0], 0.92)).toEqual([0, 0, 0]);
    expect(acesFilmic([1e6, 1e6, 1e6], 0.92)).toEqual([1, 1, 1]);
  });

  it('exposure scales the input before the curve', () => {
    const doubled = acesFilmic([0.15, 0.25, 0.1], 1.84);
    acesFilmic([0.3, 0.5, 0.2], 0.92).forEach((v, c) => expect(v).toBeCloseTo(doubled[c]!, 12));
    expect(acesFilmic([0.3, 0.5, 0.2], 1)[1]).toBeGreaterThan(acesFilmic([0.3, 0.5, 0.2], 0.92)[1]);
  });

  it('a NaN channel stays NaN', () => {
    expect(acesFilmic([Number.NaN, 0, 0], 0.92)[0]).toBeNaN();
  });
});
