import { describe, expect, it } from 'vitest';
import { facetOf, fitFacetPlane } from '../../mechanisms/material-terrain/facets.js';

describe('facetOf', () => {
  // 8 px, 2 segments: 4 x 4 px cells; centres at u = 0.125 ... 0.875, the diagonal where u + v = 1.
  it('puts the top-left pixel of a cell in its upper triangle and the bottom-right in its lower', () => {
    expect(facetOf(0, 0, 8, 2)).toBe('0,0,upper');
    expect(facetOf(3, 3, 8, 2)).toBe('0,0,lower');
    expect(facetOf(5, 1, 8, 2)).toBe('1,0,upper');
  });
  it('leaves pixels centred on a diagonal to the fill rule', () => {
    expect(facetOf(3, 0, 8, 2)).toBeNull();
    expect(facetOf(1, 2, 8, 2)).toBeNull();
  });
});

describe('fitFacetPlane', () => {
  it('recovers the slopes of a plane exactly', () => {
    const points = [
      [0, 0],
      [1, 0],
      [0, 1],
      [2, 1],
    ].map(([x, y]) => [x!, y!, 3 + 0.5 * x! - 0.25 * y!] as [number, number, number]);
    const plane = fitFacetPlane(points)!;
    expect(plane.slope[0]).toBeCloseTo(0.5, 12);
    expect(plane.slope[1]).toBeCloseTo(-0.25, 12);
    expect(plane.bound).toBeGreaterThan(0);
  });
  it('bounds the slope error by half-float rounding of the heights', () => {
    // Three points one unit apart at 3.x m: spacing 2^-9, half of it per height, |weights| summing to 4 for (b, c).
    const plane = fitFacetPlane([
      [0, 0, 3],
      [1, 0, 3],
      [0, 1, 3],
    ])!;
    for (const s of plane.slope) expect(s).toBeCloseTo(0, 12);
    expect(plane.bound).toBeCloseTo(4 * 2 ** -10, 12);
  });
  it('refuses collinear points and fewer than three', () => {
    expect(
      fitFacetPlane([
        [0, 0, 1],
        [1, 1, 2],
        [2, 2, 3],
      ]),
    ).toBeNull();
    expect(fitFacetPlane([[0, 0, 1]])).toBeNull();
  });
});
