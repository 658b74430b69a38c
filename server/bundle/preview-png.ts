import sharp from 'sharp';
import type { DecodedTarget } from '../../mechanisms/shared/decoded-target.js';

/** sRGB OETF of a linear value in [0, 1] (IEC 61966-2-1). */
export function linearToSrgb(x: number): number {
  return x <= 0.0031308 ? 12.92 * x : 1.055 * x ** (1 / 2.4) - 0.055;
}

/** The 8-bit sRGB code of a linear value, clamped to [0, 1]: the definition the table below reproduces. */
export const srgbCode = (v: number): number => Math.round(255 * linearToSrgb(Math.min(1, Math.max(0, v))));

/**
 * CODE_STEPS[k] is the least double whose code is above k, found by bisection on the definition:
 * the code never decreases with the value (the OETF is increasing and its two pieces meet with a
 * step up at 0.0031308), so `codeOf` below equals `srgbCode` for every finite value while a
 * preview pays a table look-up and a comparison or two per channel instead of a power.
 */
export const CODE_STEPS = Float64Array.from({ length: 255 }, (_, k) => {
  let lo = 0;
  let hi = 1;
  for (;;) {
    const mid = (lo + hi) / 2;
    if (mid === lo || mid === hi) return hi;
    if (srgbCode(mid) > k) hi = mid;
    else lo = mid;
  }
});

/** Buckets of [0, 1]: each starts at the code of its lower end, so finding a code passes at most a step or two. */
const BUCKETS = 4096;
const BUCKET_CODE = Uint8Array.from({ length: BUCKETS }, (_, i) => srgbCode(i / BUCKETS));

/** `srgbCode` from the steps: the bucket's first code, then the steps the value has passed within it. */
export function codeOf(v: number): number {
  if (!(v > 0)) return 0;
  if (v >= 1) return 255;
  let code = BUCKET_CODE[Math.floor(v * BUCKETS)]!;
  while (code < 255 && v >= CODE_STEPS[code]!) code++;
  return code;
}

export const PREVIEW_METHOD = 'clamp linear RGB to [0, 1], sRGB OETF, 8-bit; non-finite pixels drawn magenta';

/** An 8-bit sRGB preview of a linear readback; the linear data stays in the readback file. */
export async function previewPng(t: DecodedTarget): Promise<Buffer> {
  const rgb = Buffer.alloc(t.width * t.height * 3);
  const { data, channels } = t;
  // A one- or two-channel target shows its first channel as grey, as a missing channel repeats it.
  const g = channels > 1 ? 1 : 0;
  const b = channels > 2 ? 2 : 0;
  for (let i = 0, o = 0; i < rgb.length; i += 3, o += channels) {
    const r = data[o]!;
    const gv = data[o + g]!;
    const bv = data[o + b]!;
    if (Number.isFinite(r) && Number.isFinite(gv) && Number.isFinite(bv)) {
      rgb[i] = codeOf(r);
      rgb[i + 1] = codeOf(gv);
      rgb[i + 2] = codeOf(bv);
    } else {
      rgb[i] = 255;
      rgb[i + 1] = 0;
      rgb[i + 2] = 255;
    }
  }
  return sharp(rgb, { raw: { width: t.width, height: t.height, channels: 3 } })
    .png({ compressionLevel: 9 })
    .toBuffer();
}
