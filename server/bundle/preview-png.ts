import sharp from 'sharp';
import type { DecodedTarget } from '../../mechanisms/shared/decoded-target.js';

/** sRGB OETF of a linear value in [0, 1]. */
export function linearToSrgb(x: number): number {
  return x <= 0.0031308 ? 12.92 * x : 1.055 * x ** (1 / 2.4) - 0.055;
}

export const PREVIEW_METHOD = 'clamp linear RGB to [0, 1], sRGB OETF, 8-bit; non-finite pixels drawn magenta';

/** An 8-bit sRGB preview of a linear readback; the linear data stays in the readback file. */
export async function previewPng(t: DecodedTarget): Promise<Buffer> {
  const rgb = Buffer.alloc(t.width * t.height * 3);
  const { data, channels } = t;
  // A one- or two-channel target shows its first channel as grey, as a missing channel repeats it.
  const g = channels > 1 ? 1 : 0;
  const b = channels > 2 ? 2 : 0;
  const code = (v: number) => Math.round(255 * linearToSrgb(Math.min(1, Math.max(0, v))));
  for (let i = 0, o = 0; i < rgb.length; i += 3, o += channels) {
    const r = data[o]!;
    const gv = data[o + g]!;
    const bv = data[o + b]!;
    if (Number.isFinite(r) && Number.isFinite(gv) && Number.isFinite(bv)) {
      rgb[i] = code(r);
      rgb[i + 1] = code(gv);
      rgb[i + 2] = code(bv);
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
