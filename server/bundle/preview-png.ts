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
  for (let i = 0; i < t.width * t.height; i++) {
    const o = i * t.channels;
    const px = [t.data[o]!, t.data[o + 1] ?? t.data[o]!, t.data[o + 2] ?? t.data[o]!];
    const bad = px.some((v) => !Number.isFinite(v));
    for (let c = 0; c < 3; c++) {
      rgb[i * 3 + c] = bad ? (c === 1 ? 0 : 255) : Math.round(255 * linearToSrgb(Math.min(1, Math.max(0, px[c]!))));
    }
  }
  return sharp(rgb, { raw: { width: t.width, height: t.height, channels: 3 } })
    .png({ compressionLevel: 9 })
    .toBuffer();
}
