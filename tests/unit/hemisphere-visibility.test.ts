import { describe, expect, it } from 'vitest';
import { cosineDirections, floorVisibility, presentedBox, rayHitsBox } from '../../mechanisms/gtao/hemisphere-visibility.js';

/** A wall x >= d, as tall and wide as any radius here. */
const wallAt = (d: number) => ({ min: [d, -1, -1e3] as [number, number, number], max: [d + 1, 1e3, 1e3] as [number, number, number] });
/** Cosine-weighted fraction of the hemisphere whose ray meets a wall at distance d within R: the disk area x >= d / R over pi. */
const occludedByWall = (c: number) => (Math.acos(c) - c * Math.sqrt(1 - c * c)) / Math.PI;

describe('hemisphere visibility (cosine-weighted, stratified)', () => {
  const dirs = cosineDirections(64);
  const inverse = dirs.map((v) => 1 / v);

  it('the directions are unit vectors above the floor, their mean cosine 2/3 as a cosine-weighted hemisphere has', () => {
    let cos = 0;
    for (let k = 0; k < dirs.length / 3; k++) {
      const [x, y, z] = [dirs[3 * k]!, dirs[3 * k + 1]!, dirs[3 * k + 2]!];
      expect(Math.hypot(x, y, z)).toBeCloseTo(1, 12);
      expect(y).toBeGreaterThan(0);
      cos += y;
    }
    expect(cos / (dirs.length / 3)).toBeCloseTo(2 / 3, 3);
  });

  it('an open floor sees the whole hemisphere: A = 1', () => {
    expect(floorVisibility([0, 0, 0], [], 10, inverse)).toBe(1);
  });

  it('an unbounded wall hides exactly half the cosine-weighted hemisphere', () => {
    expect(floorVisibility([0, 0, 0], [wallAt(0.3)], 1e6, inverse)).toBe(0.5);
  });

  it.each([0.1, 0.5, 0.9])('a wall at d = %s R: A = 1 - (acos c - c sqrt(1 - c^2)) / pi with c = d / R', (c) => {
    expect(Math.abs(floorVisibility([0, 0, 0], [wallAt(c)], 1, inverse) - (1 - occludedByWall(c)))).toBeLessThan(0.01);
  });

  it('a wall beyond the radius does not occlude', () => {
    expect(floorVisibility([0, 0, 0], [wallAt(1.01)], 1, inverse)).toBe(1);
  });

  it('the slab test: hit within tMax, missed beyond it, behind the origin, or beside the box', () => {
    const box = { min: [1, -1, -1] as [number, number, number], max: [2, 1, 1] as [number, number, number] };
    expect(rayHitsBox([0, 0, 0], [1, 0, 0], box, 1.5)).toBe(true);
    expect(rayHitsBox([0, 0, 0], [1, 0, 0], box, 0.9)).toBe(false);
    expect(rayHitsBox([0, 0, 0], [-1, 0, 0], box, 10)).toBe(false);
    expect(rayHitsBox([0, 0, 0], [0, 1, 0], box, 10)).toBe(false);
  });

  it('a presented box scales centre and size by sRender', () => {
    expect(presentedBox({ center: [0, 1.5, -1], size: [8, 3, 0.5] }, 2)).toEqual({ min: [-8, 0, -2.5], max: [8, 6, -1.5] });
  });
});
