import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { decodeHalfArray, decodeHalfChannel, floatToHalf, HALF_MAX, halfToFloat } from '../../server/image/half-float.js';

const isNaNPattern = (h: number) => (h & 0x7c00) === 0x7c00 && (h & 0x3ff) !== 0;

describe('halfToFloat', () => {
  it('decodes hand-computed patterns', () => {
    expect(halfToFloat(0x3c00)).toBe(1); // exp 15 -> 2^0
    expect(halfToFloat(0xc000)).toBe(-2); // sign, exp 16
    expect(halfToFloat(0x3555)).toBe(0.333251953125); // (1 + 341/1024) * 2^-2
    expect(halfToFloat(0x7bff)).toBe(HALF_MAX); // (1 + 1023/1024) * 2^15 = 65504
    expect(halfToFloat(0x0400)).toBe(2 ** -14); // smallest normal
    expect(halfToFloat(0x03ff)).toBe(1023 * 2 ** -24); // largest subnormal
    expect(halfToFloat(0x0001)).toBe(2 ** -24); // smallest subnormal = 5.96e-8
  });

  it('decodes signed zeros, infinities and NaN', () => {
    expect(Object.is(halfToFloat(0x0000), 0)).toBe(true);
    expect(Object.is(halfToFloat(0x8000), -0)).toBe(true);
    expect(halfToFloat(0x7c00)).toBe(Infinity);
    expect(halfToFloat(0xfc00)).toBe(-Infinity);
    expect(halfToFloat(0x7e00)).toBeNaN();
    expect(halfToFloat(0x7c01)).toBeNaN();
    expect(halfToFloat(0xffff)).toBeNaN();
  });

  it('rejects values that are not 16-bit patterns', () => {
    expect(() => halfToFloat(-1)).toThrow(RangeError);
    expect(() => halfToFloat(0x10000)).toThrow(RangeError);
    expect(() => halfToFloat(1.5)).toThrow(RangeError);
  });
});

describe('floatToHalf', () => {
  it('encodes exact values and specials', () => {
    expect(floatToHalf(1)).toBe(0x3c00);
    expect(floatToHalf(-2)).toBe(0xc000);
    expect(floatToHalf(65504)).toBe(0x7bff);
    expect(floatToHalf(2 ** -14)).toBe(0x0400);
    expect(floatToHalf(2 ** -24)).toBe(0x0001);
    expect(floatToHalf(0)).toBe(0x0000);
    expect(floatToHalf(-0)).toBe(0x8000);
    expect(floatToHalf(Infinity)).toBe(0x7c00);
    expect(floatToHalf(-Infinity)).toBe(0xfc00);
    expect(floatToHalf(NaN)).toBe(0x7e00);
  });

  it('rounds to nearest, ties to even', () => {
    // Half ulp at 1 is 2^-10. 1 + 2^-11 ties between 0x3c00 and 0x3c01 -> even 0x3c00
    expect(floatToHalf(1 + 2 ** -11)).toBe(0x3c00);
    // 1 + 3*2^-11 ties between 0x3c01 and 0x3c02 -> even 0x3c02
    expect(floatToHalf(1 + 3 * 2 ** -11)).toBe(0x3c02);
    // Just above the tie rounds up
    expect(floatToHalf(1 + 2 ** -11 + 2 ** -30)).toBe(0x3c01);
    // 1/3 = 0.3333...: candidates 0.333251953125 (0x3555) and 0.33349609375 (0x3556); nearer is 0x3555
    expect(floatToHalf(1 / 3)).toBe(0x3555);
    // Subnormals: 2^-25 ties 0 and 2^-24 -> 0; 3*2^-25 ties 1 and 2 units -> 2
    expect(floatToHalf(2 ** -25)).toBe(0x0000);
    expect(floatToHalf(3 * 2 ** -25)).toBe(0x0002);
    expect(floatToHalf(-(2 ** -26))).toBe(0x8000);
    // 1023.5 units of 2^-24 ties 0x03ff and 0x0400 -> even 0x0400 (carry into the smallest normal)
    expect(floatToHalf(1023.5 * 2 ** -24)).toBe(0x0400);
  });

  it('overflows to infinity past the rounding boundary 65520', () => {
    // 65520 is halfway between 65504 (odd mantissa 0x3ff) and 2^16: ties to even -> Inf
    expect(floatToHalf(65519.99)).toBe(0x7bff);
    expect(floatToHalf(65520)).toBe(0x7c00);
    expect(floatToHalf(1e300)).toBe(0x7c00);
    expect(floatToHalf(-1e300)).toBe(0xfc00);
  });

  it('round-trips every non-NaN half bit pattern', () => {
    // Collect failures instead of 65536 expect calls, which would dominate the run time.
    const bad: number[] = [];
    for (let h = 0; h <= 0xffff; h++) {
      if (isNaNPattern(h)) continue;
      const x = halfToFloat(h);
      if (floatToHalf(x) !== h || !Object.is(halfToFloat(floatToHalf(x)), x)) bad.push(h);
    }
    expect(bad).toEqual([]);
  });

  it('maps every NaN payload to NaN (the payload is not preserved)', () => {
    const bad: number[] = [];
    for (let h = 0; h <= 0xffff; h++) {
      if (isNaNPattern(h) && floatToHalf(halfToFloat(h)) !== 0x7e00) bad.push(h);
    }
    expect(bad).toEqual([]);
  });

  it('is within half an ulp and monotone (property)', () => {
    const inRange = fc.double({ min: -HALF_MAX, max: HALF_MAX, noNaN: true });
    fc.assert(
      fc.property(inRange, (x) => {
        const a = Math.abs(x);
        // ulp of a half at exponent e is 2^(e-10), with e clamped to -14 for subnormals
        const e = Math.max(a === 0 ? -14 : Math.floor(Math.log2(a)), -14);
        return Math.abs(halfToFloat(floatToHalf(x)) - x) <= 2 ** (e - 11);
      }),
    );
    fc.assert(
      fc.property(fc.double({ noNaN: true }), fc.double({ noNaN: true }), (x, y) => {
        const [lo, hi] = x <= y ? [x, y] : [y, x];
        return halfToFloat(floatToHalf(lo)) <= halfToFloat(floatToHalf(hi));
      }),
    );
  });
});

describe('decodeHalfArray', () => {
  it('decodes little-endian halves', () => {
    // 0x3c00 -> [0x00, 0x3c]; 0xc000 -> [0x00, 0xc0]; 0x7c00 -> [0x00, 0x7c]
    const out = decodeHalfArray(new Uint8Array([0x00, 0x3c, 0x00, 0xc0, 0x00, 0x7c]));
    expect(Array.from(out)).toEqual([1, -2, Infinity]);
  });

  it('respects the view offset of a subarray', () => {
    const buf = new Uint8Array([0xaa, 0x00, 0x3c, 0x55]);
    expect(Array.from(decodeHalfArray(buf.subarray(1, 3)))).toEqual([1]);
  });

  it('matches halfToFloat for all patterns', () => {
    const bytes = new Uint8Array(0x20000);
    for (let h = 0; h <= 0xffff; h++) {
      bytes[2 * h] = h & 0xff;
      bytes[2 * h + 1] = h >>> 8;
    }
    const out = decodeHalfArray(bytes);
    const bad: number[] = [];
    for (let h = 0; h <= 0xffff; h++) if (!Object.is(out[h], Math.fround(halfToFloat(h)))) bad.push(h);
    expect(bad).toEqual([]);
  });

  it('writes into a given array, at an aligned or odd offset alike', () => {
    const buf = new Uint8Array([0xaa, 0x00, 0x3c, 0x00, 0xc0, 0x55]);
    const into = new Float32Array(4).fill(7);
    expect(Array.from(decodeHalfArray(buf.subarray(1, 5), into))).toEqual([1, -2]);
    expect(Array.from(into)).toEqual([1, -2, 7, 7]);
    expect(Array.from(decodeHalfArray(buf.subarray(0, 4), into))).toEqual([Math.fround(halfToFloat(0xaa)), 0.0000035762786865234375]);
  });

  it('rejects odd byte lengths', () => {
    expect(() => decodeHalfArray(new Uint8Array(3))).toThrow(RangeError);
    expect(decodeHalfArray(new Uint8Array(0))).toHaveLength(0);
  });
});

describe('decodeHalfChannel', () => {
  it('decodes one channel of interleaved halves, one value per texel', () => {
    // Texels (1, -2) and (0.5, Inf), little-endian.
    const bytes = new Uint8Array([0x00, 0x3c, 0x00, 0xc0, 0x00, 0x38, 0x00, 0x7c]);
    expect(Array.from(decodeHalfChannel(bytes, 2, 0))).toEqual([1, 0.5]);
    expect(Array.from(decodeHalfChannel(bytes, 2, 1))).toEqual([-2, Infinity]);
    expect(() => decodeHalfChannel(bytes.subarray(0, 6), 2, 0)).toThrow(RangeError);
  });
});
