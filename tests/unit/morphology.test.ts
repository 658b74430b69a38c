import { describe, expect, it } from 'vitest';
import { dilateBits, erodeBits } from '../../server/image/morphology.js';

// 5x4, a 3x2 block at x 1..3, y 1..2.
const W = 5;
const H = 4;
const block = Uint8Array.from([0, 0, 0, 0, 0, 0, 1, 1, 1, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 0]);
const full = new Uint8Array(W * H).fill(1);

describe('binary morphology', () => {
  it('radius 0 is the identity', () => {
    expect(erodeBits(block, W, H, 0, false)).toEqual(block);
    expect(dilateBits(block, W, H, 0)).toEqual(block);
  });
  it('erodes a 3x2 block to nothing and dilates it to the whole image at radius 1', () => {
    expect([...erodeBits(block, W, H, 1, false)].every((b) => b === 0)).toBe(true);
    expect(dilateBits(block, W, H, 1)).toEqual(full);
  });
  it('the image border counts as inside only when asked', () => {
    expect(erodeBits(full, W, H, 1, true)).toEqual(full);
    const trimmed = erodeBits(full, W, H, 1, false);
    expect([...trimmed].reduce((a, b) => a + b, 0)).toBe((W - 2) * (H - 2));
  });
  it('equals the definition (every / any pixel of the square within radius r) on a random mask', () => {
    const [w, h] = [23, 17];
    let seed = 7;
    const next = () => {
      seed = (seed * 1103515245 + 12345) % 2 ** 31;
      return seed;
    };
    const bits = Uint8Array.from({ length: w * h }, () => (next() > 2 ** 29 ? 1 : 0));
    const window = (x: number, y: number, r: number) =>
      Array.from({ length: (2 * r + 1) ** 2 }, (_, k) => [x + (k % (2 * r + 1)) - r, y + Math.floor(k / (2 * r + 1)) - r] as const);
    const at = (x: number, y: number, outside: number) => (x < 0 || y < 0 || x >= w || y >= h ? outside : bits[y * w + x]!);
    for (const r of [1, 2, 5]) {
      for (const border of [true, false]) {
        const expected = Uint8Array.from({ length: w * h }, (_, i) =>
          window(i % w, Math.floor(i / w), r).every(([x, y]) => at(x, y, border ? 1 : 0) === 1) ? 1 : 0,
        );
        expect(erodeBits(bits, w, h, r, border), `erode r ${r} border ${border}`).toEqual(expected);
      }
      const grown = Uint8Array.from({ length: w * h }, (_, i) =>
        window(i % w, Math.floor(i / w), r).some(([x, y]) => at(x, y, 0) === 1) ? 1 : 0,
      );
      expect(dilateBits(bits, w, h, r), `dilate r ${r}`).toEqual(grown);
    }
  });
  it('refuses a negative or fractional radius', () => {
    expect(() => erodeBits(block, W, H, -1, true)).toThrow(RangeError);
    expect(() => dilateBits(block, W, H, 0.5)).toThrow(RangeError);
  });
});
