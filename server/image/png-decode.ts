import { inflateSync } from 'node:zlib';
import type { FloatImage } from './image.js';

/**
 * A synchronous decoder for the PNGs golden images are (8-bit greyscale, RGB or RGBA, not
 * interlaced: what sharp writes for a bundle's preview), to linear RGBA floats through the sRGB EOTF
 * (IEC 61966-2-1). PNG: W3C Portable Network Graphics Specification, 2nd ed., filters in section 9.
 */

const SIGNATURE = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
const CHANNELS: Record<number, number> = { 0: 1, 2: 3, 4: 2, 6: 4 };

export function srgbToLinear(v: number): number {
  return v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4;
}

function paeth(a: number, b: number, c: number): number {
  const p = a + b - c;
  const pa = Math.abs(p - a);
  const pb = Math.abs(p - b);
  const pc = Math.abs(p - c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

/** Decode `png` to a 4-channel linear image (grey spread to RGB, alpha 1 when absent). Throws on anything else. */
export function decodePngLinear(png: Uint8Array): FloatImage {
  const buf = Buffer.from(png.buffer, png.byteOffset, png.byteLength);
  if (buf.length < 8 || !buf.subarray(0, 8).equals(SIGNATURE)) throw new RangeError('not a PNG file');
  let width = 0;
  let height = 0;
  let colorType = -1;
  const idat: Buffer[] = [];
  for (let at = 8; at + 8 <= buf.length; ) {
    const length = buf.readUInt32BE(at);
    const type = buf.toString('latin1', at + 4, at + 8);
    const body = buf.subarray(at + 8, at + 8 + length);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      const depth = body[8]!;
      colorType = body[9]!;
      if (depth !== 8 || !(colorType in CHANNELS) || body[12] !== 0)
        throw new RangeError(
          `PNG with bit depth ${depth}, colour type ${colorType}, interlace ${body[12]}: only 8-bit, non-interlaced grey, RGB or RGBA is read`,
        );
    } else if (type === 'IDAT') idat.push(body);
    else if (type === 'IEND') break;
    at += 12 + length;
  }
  if (width === 0 || height === 0 || idat.length === 0) throw new RangeError('PNG without a header or image data');
  const n = CHANNELS[colorType]!;
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * n;
  if (raw.length < height * (stride + 1)) throw new RangeError('PNG image data is truncated');
  const px = new Uint8Array(height * stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)]!;
    const src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const row = y * stride;
    for (let x = 0; x < stride; x++) {
      const a = x >= n ? px[row + x - n]! : 0;
      const b = y > 0 ? px[row - stride + x]! : 0;
      const c = x >= n && y > 0 ? px[row - stride + x - n]! : 0;
      const predicted =
        filter === 0 ? 0 : filter === 1 ? a : filter === 2 ? b : filter === 3 ? (a + b) >> 1 : filter === 4 ? paeth(a, b, c) : -1;
      if (predicted < 0) throw new RangeError(`PNG row ${y} has unknown filter ${filter}`);
      px[row + x] = (src[x]! + predicted) & 0xff;
    }
  }
  const data = new Float32Array(width * height * 4);
  for (let i = 0; i < width * height; i++) {
    const s = px.subarray(i * n, i * n + n);
    const [r, g, b] = n < 3 ? [s[0]!, s[0]!, s[0]!] : [s[0]!, s[1]!, s[2]!];
    data[i * 4] = srgbToLinear(r / 255);
    data[i * 4 + 1] = srgbToLinear(g / 255);
    data[i * 4 + 2] = srgbToLinear(b / 255);
    data[i * 4 + 3] = n === 2 || n === 4 ? s[n - 1]! / 255 : 1;
  }
  return { width, height, channels: 4, data };
}
