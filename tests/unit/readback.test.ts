import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { floatToHalf } from '../../server/image/half-float.js';
import { bytesPerChannel, regionMean, scanTexels, scanValues, toFloat32, unpadRows } from '../../server/image/readback.js';

/** Lay tight rows out bytesPerRow apart, as a GPU copy would; the padding is filled with `fill`. */
function padRows(
  tight: Uint8Array,
  width: number,
  height: number,
  bpt: number,
  bytesPerRow: number,
  lastPadded: boolean,
  fill = 0,
): Uint8Array {
  const rowBytes = width * bpt;
  const out = new Uint8Array(lastPadded ? height * bytesPerRow : (height - 1) * bytesPerRow + rowBytes).fill(fill);
  for (let y = 0; y < height; y++) out.set(tight.subarray(y * rowBytes, (y + 1) * rowBytes), y * bytesPerRow);
  return out;
}

describe('bytesPerChannel', () => {
  it('knows each texel type', () => {
    expect(bytesPerChannel('uint8')).toBe(1);
    expect(bytesPerChannel('float16')).toBe(2);
    expect(bytesPerChannel('float32')).toBe(4);
  });
});

describe('unpadRows', () => {
  // 2x3 RGBA8: row bytes 2*4 = 8, padded to 256; pixel byte = 10*row + column byte
  const tight = Uint8Array.from({ length: 24 }, (_, i) => 10 * Math.floor(i / 8) + (i % 8));

  it('strips padding whether or not the last row is padded', () => {
    const unpaddedLast = padRows(tight, 2, 3, 4, 256, false, 0xff);
    const paddedLast = padRows(tight, 2, 3, 4, 256, true, 0xff);
    expect(unpaddedLast).toHaveLength(2 * 256 + 8); // 520
    expect(paddedLast).toHaveLength(3 * 256); // 768
    expect(unpadRows(unpaddedLast, 2, 3, 4, 256)).toEqual(tight);
    expect(unpadRows(paddedLast, 2, 3, 4, 256)).toEqual(tight);
  });

  it('returns the same bytes when already tight', () => {
    expect(unpadRows(tight, 2, 3, 4, 8)).toBe(tight);
    // 64 RGBA8 texels fill exactly 256 bytes per row; a trailing extra byte is dropped without copying
    const rows = new Uint8Array(2 * 256 + 1);
    const out = unpadRows(rows, 64, 2, 4, 256);
    expect(out).toHaveLength(512);
    expect(out.buffer).toBe(rows.buffer);
  });

  it('rejects a short buffer or a row stride below the pixel bytes', () => {
    expect(() => unpadRows(new Uint8Array(519), 2, 3, 4, 256)).toThrow(/too short.*needs 520/);
    expect(() => unpadRows(new Uint8Array(1024), 100, 2, 4, 256)).toThrow(/bytesPerRow 256 is less than width\*bytesPerTexel = 400/);
    expect(() => unpadRows(new Uint8Array(1024), 0, 2, 4, 256)).toThrow(RangeError);
    expect(() => unpadRows(new Uint8Array(1024), 2, 2.5, 4, 256)).toThrow(RangeError);
  });

  it('unpad then re-pad restores the readback, and unpadding recovers the pixels (property)', () => {
    const layout = fc
      .record({
        width: fc.integer({ min: 1, max: 70 }),
        height: fc.integer({ min: 1, max: 6 }),
        bpt: fc.constantFrom(1, 2, 4, 8, 16),
        extraRows: fc.integer({ min: 0, max: 1 }),
        lastPadded: fc.boolean(),
      })
      .chain((l) => {
        const bytesPerRow = (Math.ceil((l.width * l.bpt) / 256) + l.extraRows) * 256;
        return fc.record({
          l: fc.constant({ ...l, bytesPerRow }),
          data: fc.uint8Array({ minLength: l.width * l.height * l.bpt, maxLength: l.width * l.height * l.bpt }),
        });
      });
    fc.assert(
      fc.property(layout, ({ l, data }) => {
        const padded = padRows(data, l.width, l.height, l.bpt, l.bytesPerRow, l.lastPadded);
        const unpadded = unpadRows(padded, l.width, l.height, l.bpt, l.bytesPerRow);
        expect(unpadded).toEqual(data);
        expect(padRows(unpadded, l.width, l.height, l.bpt, l.bytesPerRow, l.lastPadded)).toEqual(padded);
      }),
    );
  });
});

describe('toFloat32', () => {
  it('normalizes uint8', () => {
    // 51/255 = 0.2, stored as float32
    expect(Array.from(toFloat32(new Uint8Array([0, 51, 255]), 'uint8'))).toEqual([0, Math.fround(0.2), 1]);
  });

  it('reads little-endian float32 at any byte offset', () => {
    const buf = new Uint8Array(13);
    const view = new DataView(buf.buffer);
    [1.5, -2, Infinity].forEach((v, i) => view.setFloat32(1 + 4 * i, v, true));
    expect(Array.from(toFloat32(buf.subarray(1), 'float32'))).toEqual([1.5, -2, Infinity]);
    expect(() => toFloat32(new Uint8Array(6), 'float32')).toThrow(RangeError);
  });

  it('decodes float16', () => {
    // 0x3c00 = 1, 0x3800 = 0.5
    expect(Array.from(toFloat32(new Uint8Array([0x00, 0x3c, 0x00, 0x38]), 'float16'))).toEqual([1, 0.5]);
    expect(() => toFloat32(new Uint8Array(3), 'float16')).toThrow(RangeError);
  });
});

describe('scanValues', () => {
  // Two channels, four pixels: ch0 = [1, Inf, -Inf, 3], ch1 = [NaN, 2, 70000, -1]
  const values = new Float32Array([1, NaN, Infinity, 2, -Infinity, 70000, 3, -1]);

  it('counts specials, half overflow and out-of-range values', () => {
    const r = scanValues(values, 2, { type: 'float32', range: [0, 10] });
    expect(r).toMatchObject({ pixels: 4, nan: 1, posInf: 1, negInf: 1, halfOverflow: 1, outOfRange: 2 }); // 70000 and -1
    // ch0 finite: 1, 3 -> mean 2; ch1 finite: 2, 70000, -1 -> mean 70001/3
    expect(r.perChannel[0]).toEqual({ min: 1, max: 3, mean: 2 });
    expect(r.perChannel[1]?.min).toBe(-1);
    expect(r.perChannel[1]?.max).toBe(70000);
    expect(r.perChannel[1]?.mean).toBeCloseTo(70001 / 3, 9);
  });

  it('does not report half overflow for float16 data or range misses without a range', () => {
    expect(scanValues(values, 2, { type: 'float16' })).toMatchObject({ halfOverflow: 0, outOfRange: 0 });
  });

  it('gives NaN stats for a channel with no finite values', () => {
    const r = scanValues(new Float32Array([NaN, 1, Infinity, 2]), 2, { type: 'float32' });
    expect(r.perChannel[0]).toEqual({ min: NaN, max: NaN, mean: NaN });
    expect(r.perChannel[1]).toEqual({ min: 1, max: 2, mean: 1.5 });
  });

  it('rejects a length that does not divide into channels and an inverted range', () => {
    expect(() => scanValues(new Float32Array(5), 2, { type: 'uint8' })).toThrow(RangeError);
    expect(() => scanValues(new Float32Array(4), 2, { type: 'uint8', range: [1, 0] })).toThrow(RangeError);
  });
});

describe('scanTexels', () => {
  /** `texels` 3-channel half texels whose values run through specials and both signs. */
  function halfTexels(texels: number, offset = 0): Uint8Array {
    const specials = [NaN, Infinity, -Infinity, 65504, -0, 2 ** -24];
    const buf = new Uint8Array(offset + texels * 6);
    const bytes = buf.subarray(offset);
    for (let i = 0; i < texels * 3; i++) {
      const h = floatToHalf(i % 997 === 0 ? specials[(i / 997) % specials.length]! : Math.sin(i) * 100);
      bytes[2 * i] = h & 0xff;
      bytes[2 * i + 1] = h >>> 8;
    }
    return bytes;
  }

  it('gives what scanValues gives on the decoded floats, across chunk boundaries', () => {
    // 10,000 texels: two full chunks of 4096 and a partial one.
    const bytes = halfTexels(10_000);
    const expected = scanValues(toFloat32(bytes, 'float16'), 3, { type: 'float16' });
    expect(expected.nan + expected.posInf + expected.negInf).toBeGreaterThan(0);
    expect(scanTexels(bytes, 'float16', 3)).toEqual(expected);
    expect(scanTexels(bytes, 'float16', 3, [-50, 50])).toEqual(
      scanValues(toFloat32(bytes, 'float16'), 3, { type: 'float16', range: [-50, 50] }),
    );
  });

  it('reads halves at an odd byte offset', () => {
    const bytes = halfTexels(100, 1);
    expect(bytes.byteOffset).toBe(1);
    expect(scanTexels(bytes, 'float16', 3)).toEqual(scanValues(toFloat32(bytes, 'float16'), 3, { type: 'float16' }));
  });

  it('scans float32 and uint8 texels as their floats', () => {
    const f32 = new Uint8Array(new Float32Array([1, NaN, 70000, -2]).buffer);
    expect(scanTexels(f32, 'float32', 2)).toEqual(scanValues(new Float32Array([1, NaN, 70000, -2]), 2, { type: 'float32' }));
    expect(scanTexels(new Uint8Array([0, 255]), 'uint8', 1).perChannel[0]).toEqual({ min: 0, max: 1, mean: 0.5 });
  });

  it('rejects bytes that are not whole texels', () => {
    expect(() => scanTexels(new Uint8Array(5), 'float16', 1)).toThrow(RangeError);
    expect(() => scanTexels(new Uint8Array(4), 'float16', 3)).toThrow(RangeError);
  });

  it('scans no texels as zero pixels with NaN statistics', () => {
    expect(scanTexels(new Uint8Array(0), 'float16', 2)).toMatchObject({ pixels: 0, nan: 0, perChannel: [{ min: NaN }, { min: NaN }] });
  });
});

describe('regionMean', () => {
  // 3x2 image, 2 channels; channel 0 = 10*row + col, channel 1 = -1
  const width = 3;
  const values = new Float32Array(3 * 2 * 2);
  for (let row = 0; row < 2; row++) {
    for (let col = 0; col < 3; col++) {
      values[(row * width + col) * 2] = 10 * row + col;
      values[(row * width + col) * 2 + 1] = -1;
    }
  }

  it('treats row 0 as the top row', () => {
    // Row 1, columns 1..2: (11 + 12) / 2 = 11.5 (a bottom-up reading would give 1.5)
    expect(regionMean(values, width, 2, { x: 1, y: 1, w: 2, h: 1 }, 0)).toEqual({ mean: 11.5, count: 2, nonFinite: 0 });
    // Whole image: (0 + 1 + 2 + 10 + 11 + 12) / 6 = 6
    expect(regionMean(values, width, 2, { x: 0, y: 0, w: 3, h: 2 }, 0)).toEqual({ mean: 6, count: 6, nonFinite: 0 });
    expect(regionMean(values, width, 2, { x: 0, y: 0, w: 3, h: 2 }, 1).mean).toBe(-1);
  });

  it('skips and counts non-finite values', () => {
    const v = values.slice();
    v[0] = NaN; // (row 0, col 0)
    v[2] = Infinity; // (row 0, col 1)
    // Row 0 left: only col 2 = 2 remains
    expect(regionMean(v, width, 2, { x: 0, y: 0, w: 3, h: 1 }, 0)).toEqual({ mean: 2, count: 1, nonFinite: 2 });
    expect(regionMean(v, width, 2, { x: 0, y: 0, w: 2, h: 1 }, 0)).toEqual({ mean: NaN, count: 0, nonFinite: 2 });
  });

  it('rejects empty or out-of-bounds rectangles and bad channels', () => {
    const bad = [
      { x: 0, y: 0, w: 0, h: 1 },
      { x: 0, y: 0, w: 1, h: 0 },
      { x: 2, y: 0, w: 2, h: 1 },
      { x: 0, y: 1, w: 1, h: 2 },
      { x: -1, y: 0, w: 1, h: 1 },
      { x: 0.5, y: 0, w: 1, h: 1 },
    ];
    for (const rect of bad) expect(() => regionMean(values, width, 2, rect, 0)).toThrow(RangeError);
    expect(() => regionMean(values, width, 2, { x: 0, y: 0, w: 1, h: 1 }, 2)).toThrow(RangeError);
  });
});

describe('readback health over no readback', () => {
  it('is unavailable (INSUFFICIENT), not a count of zero', async () => {
    const { readbackMetrics } = await import('../../server/metrics/compute-metrics.js');
    const { MetricSet } = await import('../../mechanisms/shared/metric-set.js');
    const out = new MetricSet();
    readbackMetrics('readback', [], new Map(), 'no adapter', out);
    expect(out.metrics).toEqual({});
    expect(out.unavailable.map((u) => u.metric)).toEqual(['readback.non-finite-values', 'readback.half-overflow']);
  });
});
