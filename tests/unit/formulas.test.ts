import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import {
  bytesPerTexel,
  extraHalfFloatMrtBytes,
  fresnelF0,
  gtaoDirections,
  gtaoSteps,
  gtaoTapsPerPixel,
  gtaoTargetBytes,
  textureBytes,
} from '../../mechanisms/shared/formulas.js';

describe('GTAO sample counts', () => {
  it('matches hand-computed taps', () => {
    // 16: D = 3, S = floor(18/3) = 6, taps = 2*3*6 = 36
    expect([gtaoDirections(16), gtaoSteps(16), gtaoTapsPerPixel(16)]).toEqual([3, 6, 36]);
    // 8: D = 3, S = floor(10/3) = 3, taps = 18
    expect([gtaoDirections(8), gtaoSteps(8), gtaoTapsPerPixel(8)]).toEqual([3, 3, 18]);
    // 30: D = 5, S = floor(34/5) = 6, taps = 60
    expect([gtaoDirections(30), gtaoSteps(30), gtaoTapsPerPixel(30)]).toEqual([5, 6, 60]);
    // 1: D = 3, S = floor(3/3) = 1, taps = 6
    expect([gtaoDirections(1), gtaoSteps(1), gtaoTapsPerPixel(1)]).toEqual([3, 1, 6]);
    // 29 is the last 3-direction count: S = floor(31/3) = 10, taps = 60
    expect(gtaoTapsPerPixel(29)).toBe(60);
  });

  it('rejects non-integer or non-positive samples', () => {
    for (const s of [0, -1, 1.5, NaN, Infinity]) {
      expect(() => gtaoDirections(s)).toThrow(RangeError);
      expect(() => gtaoSteps(s)).toThrow(RangeError);
      expect(() => gtaoTapsPerPixel(s)).toThrow(RangeError);
    }
  });

  it('covers at least the requested samples per side (property)', () => {
    fc.assert(
      fc.property(fc.integer({ min: 1, max: 1000 }), (s) => {
        const d = gtaoDirections(s);
        // ceil(s/D)*D lies in [s, s + D - 1]
        const perSide = d * gtaoSteps(s);
        return perSide >= s && perSide <= s + d - 1 && gtaoTapsPerPixel(s) === 2 * perSide;
      }),
    );
  });
});

describe('fresnelF0', () => {
  it('matches hand-computed reflectance', () => {
    expect(fresnelF0(1.5)).toBeCloseTo(0.04, 15); // (0.5/2.5)^2 = 0.2^2
    expect(fresnelF0(1.333)).toBeCloseTo(0.0203732, 7); // (0.333/2.333)^2 = 0.1427347^2
    expect(fresnelF0(1)).toBe(0);
    expect(fresnelF0(1, 1.5)).toBeCloseTo(0.04, 15); // symmetric in n1, n2
    expect(fresnelF0(1.5, 1.333)).toBeCloseTo((0.167 / 2.833) ** 2, 15);
  });

  it('rejects non-positive or non-finite indices', () => {
    expect(() => fresnelF0(0)).toThrow(RangeError);
    expect(() => fresnelF0(1.5, -1)).toThrow(RangeError);
    expect(() => fresnelF0(NaN)).toThrow(RangeError);
    expect(() => fresnelF0(Infinity)).toThrow(RangeError);
  });
});

describe('texture memory', () => {
  it('knows bytes per texel for the formats we use', () => {
    expect(bytesPerTexel('RGBAFormat', 'HalfFloatType')).toBe(8);
    expect(bytesPerTexel('RGBAFormat', 'FloatType')).toBe(16);
    expect(bytesPerTexel('RGBAFormat', 'UnsignedByteType')).toBe(4);
    expect(bytesPerTexel('RGFormat', 'HalfFloatType')).toBe(4);
    expect(bytesPerTexel('RedFormat', 'UnsignedByteType')).toBe(1);
    expect(bytesPerTexel('RedFormat', 'UnsignedIntType')).toBe(4);
    expect(bytesPerTexel('DepthFormat', 'FloatType')).toBe(4);
    expect(bytesPerTexel('DepthFormat', 'UnsignedIntType')).toBe(4);
  });

  it('names unknown combinations', () => {
    expect(() => bytesPerTexel('DepthFormat', 'HalfFloatType')).toThrow(/DepthFormat \+ HalfFloatType/);
    expect(() => bytesPerTexel('RGBFormat', 'FloatType')).toThrow(/RGBFormat \+ FloatType/);
    expect(() => bytesPerTexel('RGBAFormat', 'ShortType')).toThrow(RangeError);
  });

  it('computes texture bytes', () => {
    expect(textureBytes(1920, 1080, 'RGBAFormat', 'HalfFloatType')).toBe(16_588_800); // 1920*1080*8
    expect(textureBytes(64, 64, 'RedFormat', 'FloatType', 16)).toBe(262_144); // 64*64*16*4
    expect(() => textureBytes(0, 1, 'RedFormat', 'FloatType')).toThrow(RangeError);
    expect(() => textureBytes(1, 1, 'RedFormat', 'FloatType', 0)).toThrow(RangeError);
  });

  it('rounds each side of the GTAO target', () => {
    expect(gtaoTargetBytes(1, 1920, 1080)).toBe(2_073_600); // 1920*1080*1
    expect(gtaoTargetBytes(0.5, 1920, 1080)).toBe(518_400); // 960*540
    // round(500.5) = 501, round(166.5) = 167 -> 83,667 (not round(0.25*1001*333) = 83,333)
    expect(gtaoTargetBytes(0.5, 1001, 333)).toBe(83_667);
    expect(() => gtaoTargetBytes(0, 10, 10)).toThrow(RangeError);
  });

  it('computes the extra RGBA16F MRT attachment', () => {
    expect(extraHalfFloatMrtBytes(1920, 1080)).toBe(16_588_800); // 8*1920*1080
    expect(extraHalfFloatMrtBytes(1, 1)).toBe(8);
    expect(() => extraHalfFloatMrtBytes(1, -1)).toThrow(RangeError);
  });
});
