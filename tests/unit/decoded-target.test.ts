import { describe, expect, it } from 'vitest';
import { type DecodedTarget, decodeTarget, scanReadback, unpackChannel } from '../../mechanisms/shared/decoded-target.js';
import type { ReadbackBytes } from '../../server/measurement.js';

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

describe('decodeTarget', () => {
  // Two half texels in rows padded to 16 bytes: (1, -2, Inf, 0.5) and (NaN, 0, 0, 1).
  const halves = [0x3c00, 0xc000, 0x7c00, 0x3800, 0x7e00, 0, 0, 0x3c00];
  const bytes = new Uint8Array(32);
  halves.forEach((h, i) => {
    const at = (i >> 2) * 16 + (i & 3) * 2;
    bytes[at] = h & 0xff;
    bytes[at + 1] = h >>> 8;
  });
  const readback = {
    name: 'a.v',
    role: 'r',
    arm: 'a',
    width: 1,
    height: 2,
    channels: 4,
    texelType: 'float16',
    bytesPerRow: 16,
    bytes,
  } as ReadbackBytes;

  it('decodes the rows tight, once, on the first read of its floats', () => {
    const t = decodeTarget(readback);
    expect(Array.from(t.data)).toEqual([1, -2, Infinity, 0.5, NaN, 0, 0, 1]);
    expect(t.data).toBe(t.data);
  });

  it('reads one channel from the half texels before the floats are decoded, and from the floats after', () => {
    const t = decodeTarget(readback);
    expect(Array.from(t.channel!(1))).toEqual([-2, 0]);
    expect(Object.getOwnPropertyDescriptor(t, 'data')?.get).toBeDefined();
    expect(Array.from(t.channel!(2))).toEqual([Infinity, 0]);
    void t.data;
    expect(Array.from(t.channel!(0))).toEqual([1, NaN]);
    expect(() => t.channel!(4)).toThrow(RangeError);
  });

  it('scans the same texels from the bytes', () => {
    const s = scanReadback(readback);
    expect(s).toMatchObject({ pixels: 2, nan: 1, posInf: 1, negInf: 0 });
    expect(s.perChannel.map((c) => c.mean)).toEqual([1, -1, 0, 0.75]);
  });
});
