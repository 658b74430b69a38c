import { describe, expect, it } from 'vitest';
import {
  and,
  channelPlane,
  count,
  luminancePlane,
  maskedStats,
  maskInRange,
  maskWhere,
  not,
  regionMask,
} from '../../server/image/ao-measures.js';

const img = { width: 2, height: 2, channels: 4, data: new Float32Array([1, 2, 3, 4, 5, 6, 7, 8, NaN, 0, 0, 1, -1, 1, 0, 1]) };
const plane = (values: number[]) => ({ width: 2, height: 2, values: new Float32Array(values) });
const mask = (bits: number[]) => ({ width: 2, height: 2, bits: new Uint8Array(bits) });

describe('AO image measures', () => {
  it('takes one channel of interleaved texels, in pixel order', () => {
    expect([...channelPlane(img, 1).values]).toEqual([2, 6, 0, 1]);
    expect([...channelPlane(img, 3).values]).toEqual([4, 8, 1, 1]);
    expect(() => channelPlane(img, 4)).toThrow(RangeError);
  });

  it('weighs RGB by Rec. 709 for luminance (0.2126, 0.7152, 0.0722)', () => {
    const y = luminancePlane(img).values;
    expect(y[0]).toBeCloseTo(0.2126 + 1.4304 + 0.2166, 5);
    expect(y[2]).toBeNaN();
    expect(y[3]).toBeCloseTo(-0.2126 + 0.7152, 5);
  });

  it('masks where the test holds, never at a non-finite value; and, not and count', () => {
    const m = maskWhere(plane([0.5, NaN, 2, Infinity]), () => true);
    expect([...m.bits]).toEqual([1, 0, 1, 0]);
    expect([...maskWhere(plane([0, 1, 2, 3]), (v, i) => v > 0 && i < 3).bits]).toEqual([0, 1, 1, 0]);
    expect([...and(mask([1, 1, 0, 1]), mask([1, 0, 0, 1])).bits]).toEqual([1, 0, 0, 1]);
    expect([...not(mask([1, 0, 0, 1])).bits]).toEqual([0, 1, 1, 0]);
    expect(count(mask([1, 0, 1, 1]))).toBe(3);
    expect([...maskInRange(plane([0.25, 0.5, 0.75, NaN]), 0.5, 0.75).bits]).toEqual([0, 1, 1, 0]);
    expect([...maskInRange(plane([-Infinity, 1, Infinity, 5]), -Infinity, Infinity).bits]).toEqual([0, 1, 0, 1]);
    expect([...regionMask(plane([2.0001, 1.9, NaN, 3]), 2).bits]).toEqual([1, 1, 0, 0]);
    expect(() => and(mask([1, 1, 1, 1]), { width: 4, height: 1, bits: new Uint8Array(4) })).toThrow(RangeError);
  });

  it('gives masked mean, min and max over finite values, NaN for an empty mask', () => {
    expect(maskedStats(plane([1, NaN, 3, 10]), mask([1, 1, 1, 0]))).toEqual({ n: 2, mean: 2, min: 1, max: 3 });
    expect(maskedStats(plane([4, 4, 4, 4]), mask([0, 0, 0, 1]))).toEqual({ n: 1, mean: 4, min: 4, max: 4 });
    const empty = maskedStats(plane([1, 2, 3, 4]), mask([0, 0, 0, 0]));
    expect(empty.n).toBe(0);
    expect(empty.mean).toBeNaN();
  });
});
