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
  it('refuses a negative or fractional radius', () => {
    expect(() => erodeBits(block, W, H, -1, true)).toThrow(RangeError);
    expect(() => dilateBits(block, W, H, 0.5)).toThrow(RangeError);
  });
});
