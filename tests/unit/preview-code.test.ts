import { describe, expect, it } from 'vitest';
import { CODE_STEPS, codeOf, linearToSrgb, srgbCode } from '../../server/bundle/preview-png.js';

describe('the preview code table', () => {
  it('is the clamped sRGB OETF rounded to 8 bits, at hand-computed points', () => {
    expect(srgbCode(0)).toBe(0);
    expect(srgbCode(1)).toBe(255);
    expect(srgbCode(-3)).toBe(0);
    expect(srgbCode(7)).toBe(255);
    // 0.5 linear: 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354, * 255 = 187.5 -> 188
    expect(linearToSrgb(0.5)).toBeCloseTo(0.7354, 4);
    expect(srgbCode(0.5)).toBe(188);
    // The linear toe: 12.92 * 0.001 * 255 = 3.29 -> 3
    expect(srgbCode(0.001)).toBe(3);
  });

  it('gives the code of the definition for every value, at each step and just below it', () => {
    // The largest double below a positive x: one unit in the last place down.
    const below = (x: number) => {
      const view = new DataView(new ArrayBuffer(8));
      view.setFloat64(0, x);
      view.setBigUint64(0, view.getBigUint64(0) - 1n);
      return view.getFloat64(0);
    };
    CODE_STEPS.forEach((step, k) => {
      expect(srgbCode(step), `step ${k}`).toBe(k + 1);
      expect(srgbCode(below(step)), `below step ${k}`).toBe(k);
    });
    const values = [-1, 0, 1, 2, Number.MIN_VALUE, 0.0031308, 0.00313080001, 0.0031307999, ...CODE_STEPS.map(Math.fround)];
    for (let i = 0; i <= 100_000; i++) values.push(i / 100_000);
    for (const step of CODE_STEPS) values.push(step, below(step));
    expect(values.filter((v) => codeOf(v) !== srgbCode(v))).toEqual([]);
  });
});
