import { inflateSync } from 'node:zlib';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { decodeReadback, encodeReadback } from '../../server/image/readback-codec.js';

describe('readback codec (byte planes, row delta, deflate)', () => {
  it('splits texel bytes into planes and delta-codes each plane row', async () => {
    // 2x2 texels of 2 bytes: [a0 a1] per texel, rows [ (1,10) (3,10) ] and [ (5,20) (4,20) ].
    const packed = Uint8Array.from([1, 10, 3, 10, 5, 20, 4, 20]);
    const planes = inflateSync(await encodeReadback(packed, 2, 2, 2));
    // Plane 0: rows [1, 3-1] and [5, 4-5 mod 256]; plane 1: rows [10, 0] and [20, 0].
    expect([...planes]).toEqual([1, 2, 5, 255, 10, 0, 20, 0]);
  });

  it('decodes exactly what was encoded', async () => {
    await fc.assert(
      fc.asyncProperty(
        fc.integer({ min: 1, max: 9 }),
        fc.integer({ min: 1, max: 7 }),
        fc.constantFrom(1, 4, 8, 16),
        fc.integer(),
        async (w, h, bpt, seed) => {
          const packed = new Uint8Array(w * h * bpt);
          let x = seed >>> 0;
          for (let i = 0; i < packed.length; i++) {
            x = (x * 1103515245 + 12345) >>> 0;
            packed[i] = x >>> 24;
          }
          expect(decodeReadback(await encodeReadback(packed, w, h, bpt), w, h, bpt)).toEqual(packed);
        },
      ),
    );
  });

  it('stores a flat image in a small fraction of its bytes', async () => {
    const packed = new Uint8Array(64 * 64 * 8).fill(0x3c);
    expect((await encodeReadback(packed, 64, 64, 8)).byteLength).toBeLessThan(packed.byteLength / 100);
  });

  it('refuses a length that is not width x height texels', async () => {
    await expect(encodeReadback(new Uint8Array(7), 2, 2, 2)).rejects.toThrow(/not 2x2 texels/);
    const encoded = await encodeReadback(new Uint8Array(8), 2, 2, 2);
    expect(() => decodeReadback(encoded, 2, 1, 2)).toThrow(/not 2x1 texels/);
    await expect(encodeReadback(new Uint8Array(0), 0, 1, 1)).rejects.toThrow(/width must be a positive integer/);
  });
});
