import { describe, expect, it } from 'vitest';
import { displayOf, reinhard, srgbEncode } from '../../mechanisms/gtao/display-transform.js';

describe('display transform: Reinhard then the sRGB transfer function', () => {
  it('Reinhard maps c to c / (1 + c), exposure first, clamped to [0, 1]', () => {
    expect(reinhard(1)).toBe(0.5);
    expect(reinhard(3)).toBe(0.75);
    expect(reinhard(1, 3)).toBe(0.75);
    expect(reinhard(-2)).toBe(0);
    expect(reinhard(Infinity)).toBeNaN();
  });

  it('sRGB: linear below 0.0031308, the 2.4 power above (IEC 61966-2-1 values)', () => {
    expect(srgbEncode(0)).toBe(0);
    expect(srgbEncode(0.002)).toBeCloseTo(0.02584, 5);
    expect(srgbEncode(0.5)).toBeCloseTo(0.735357, 5);
    expect(srgbEncode(1)).toBeCloseTo(1, 12);
  });

  it('displayOf composes them: linear 1 displays as sRGB(0.5)', () => {
    expect(displayOf(1)).toBeCloseTo(0.735357, 5);
    expect(displayOf(Number.NaN)).toBeNaN();
  });
});
