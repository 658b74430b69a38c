import sharp from 'sharp';
import { halfBits, halfToFloat } from '../image/half-float.js';
import { bytesPerChannel, toFloat32, unpadRows } from '../image/readback.js';
import type { ReadbackBytes } from '../measurement.js';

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

/** Preview code of a pixel that is not finite in some channel. */
const NOT_FINITE = 256;

/**
 * The preview code of every binary16 pattern (NOT_FINITE for ±Inf and NaN), built on first use: a
 * half readback's preview is three table reads per pixel, with no float decode of its texels.
 */
let halfCodes: Uint16Array | undefined;
function halfCodeTable(): Uint16Array {
  if (!halfCodes) {
    halfCodes = new Uint16Array(0x10000);
    for (let h = 0; h < 0x10000; h++) {
      const v = halfToFloat(h);
      halfCodes[h] = Number.isFinite(v) ? codeOf(v) : NOT_FINITE;
    }
  }
  return halfCodes;
}

/** Pixels as 8-bit sRGB triples; a one- or two-channel target shows its first channel as grey, as a missing channel repeats it. */
function rgbOf(r: ReadbackBytes): Buffer {
  const { width, height, channels } = r;
  const texels = unpadRows(r.bytes, width, height, channels * bytesPerChannel(r.texelType), r.bytesPerRow);
  const rgb = Buffer.alloc(width * height * 3);
  const g = channels > 1 ? 1 : 0;
  const b = channels > 2 ? 2 : 0;
  const put = (i: number, cr: number, cg: number, cb: number) => {
    const finite = cr !== NOT_FINITE && cg !== NOT_FINITE && cb !== NOT_FINITE;
    rgb[i] = finite ? cr : 255;
    rgb[i + 1] = finite ? cg : 0;
    rgb[i + 2] = finite ? cb : 255;
  };
  if (r.texelType === 'float16') {
    const codes = halfCodeTable();
    const halves = halfBits(texels);
    for (let i = 0, o = 0; i < rgb.length; i += 3, o += channels)
      put(i, codes[halves[o]!]!, codes[halves[o + g]!]!, codes[halves[o + b]!]!);
  } else {
    const data = toFloat32(texels, r.texelType);
    const code = (v: number) => (Number.isFinite(v) ? codeOf(v) : NOT_FINITE);
    for (let i = 0, o = 0; i < rgb.length; i += 3, o += channels) put(i, code(data[o]!), code(data[o + g]!), code(data[o + b]!));
  }
  return rgb;
}

/** An 8-bit sRGB preview of a linear readback; the linear data stays in the readback file. */
export async function previewPng(r: ReadbackBytes): Promise<Buffer> {
  // zlib's default level: level 9 spent half again as long for files about 1% smaller.
  return sharp(rgbOf(r), { raw: { width: r.width, height: r.height, channels: 3 } })
    .png({ compressionLevel: 6 })
    .toBuffer();
}
