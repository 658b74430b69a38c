import { describe, expect, it } from 'vitest';
import { type DecodedTarget, unpackChannel } from '../../mechanisms/shared/decoded-target.js';

const packed: DecodedTarget = {
  name: 'slots',
  role: 'r',
  arm: 'main',
  width: 2,
  height: 1,
  channels: 4,
  data: Float32Array.from([0.1, 0.2, 0.3, 1, 0.4, 0.5, 0.6, 0]),
};

describe('unpackChannel', () => {
  it('moves one channel of a packed view into channel 0 and keeps alpha for coverage', () => {
    const g = unpackChannel(packed, 1, 'roughness');
    expect(g.name).toBe('roughness');
    expect(Array.from(g.data)).toEqual([Math.fround(0.2), 0, 0, 1, Math.fround(0.5), 0, 0, 0]);
  });
  it('gives alpha 1 to a view without one, and refuses a channel it does not have', () => {
    const rgb: DecodedTarget = { ...packed, channels: 3, data: Float32Array.from([1, 2, 3, 4, 5, 6]) };
    expect(Array.from(unpackChannel(rgb, 2, 'b').data)).toEqual([3, 0, 0, 1, 6, 0, 0, 1]);
    expect(() => unpackChannel(packed, 4, 'x')).toThrow(RangeError);
  });
});
