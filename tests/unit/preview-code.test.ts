import sharp from 'sharp';
import { describe, expect, it } from 'vitest';
import { CODE_STEPS, codeOf, linearToSrgb, previewPng, srgbCode } from '../../server/bundle/preview-png.js';
import { floatToHalf, halfBits } from '../../server/image/half-float.js';
import type { ReadbackBytes } from '../../server/measurement.js';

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

describe('previews of readbacks', () => {
  // Linear 0, 0.5, 1, 2 (clamped), then a NaN and an Inf pixel: codes 0, 188, 255, 255, magenta, magenta.
  const values = [0, 0.5, 1, 2, NaN, Infinity];
  const readback = (texelType: 'float16' | 'float32', bytes: Uint8Array, bytesPerRow: number): ReadbackBytes => ({
    name: 'a.view',
    slot: 'r0',
    arm: 'a',
    role: 'final-hdr',
    width: 3,
    height: 2,
    channels: 4,
    texelType,
    bytesPerRow,
    byteLength: bytes.byteLength,
    storedByteLength: 1,
    ms: 0,
    bytes,
  });
  const pixels = async (png: Buffer) => [...(await sharp(png).raw().toBuffer())];
  const expected = [0, 0, 0, 188, 188, 188, 255, 255, 255, 255, 255, 255, 255, 0, 255, 255, 0, 255];

  it('reads half texels through the code table, the same pixels as their float32 readback, padded rows skipped', async () => {
    // RGB all the value, alpha 1; each row padded by one texel, as a GPU copy pads.
    const halves = new Uint16Array(2 * 4 * 4);
    const floats = new Float32Array(2 * 3 * 4);
    values.forEach((v, i) => {
      const [row, col] = [Math.floor(i / 3), i % 3];
      for (let c = 0; c < 4; c++) {
        halves[(row * 4 + col) * 4 + c] = floatToHalf(c === 3 ? 1 : v);
        floats[i * 4 + c] = c === 3 ? 1 : v;
      }
    });
    const half = await pixels(await previewPng(readback('float16', new Uint8Array(halves.buffer), 4 * 8)));
    const float = await pixels(await previewPng(readback('float32', new Uint8Array(floats.buffer), 3 * 16)));
    expect(half).toEqual(expected);
    expect(float).toEqual(expected);
  });

  it('takes the bit patterns of unaligned half bytes by copy, aligned ones by view', () => {
    const bytes = new Uint8Array([0, 0x00, 0x3c, 0x00, 0x7c]);
    expect([...halfBits(bytes.subarray(1))]).toEqual([0x3c00, 0x7c00]);
    const aligned = new Uint8Array([0x00, 0x3c]);
    expect(halfBits(aligned).buffer).toBe(aligned.buffer);
    expect(() => halfBits(new Uint8Array(3))).toThrow(RangeError);
  });
});
