/**
 * Block-compressed encodings of a static two-channel data map (values in [0, 1]), as the device
 * transcode formats WebGPU's `texture-compression-bc` feature names. Pure, so the page uploads what
 * the tests check. Layouts: Microsoft, "Texture Block Compression in Direct3D 11" (BC1, BC4, BC5).
 *
 * - `bc5-rg`: each channel its own BC4 block: two 8-bit endpoints and eight levels, 16 bytes per 4x4.
 * - `bc1-rgb`: both channels in one BC1 colour block: 5- and 6-bit endpoints (R5G6B5) and four
 *   levels shared by the channels, 8 bytes per 4x4: the cheaper format a map may be given without
 *   an error gate.
 */

import type { z } from 'zod';
import type { StaticMapFormat as Format } from './params.js';

export type StaticMapFormat = z.infer<typeof Format>;

export const BLOCK_BYTES: Record<StaticMapFormat, number> = { 'bc5-rg': 16, 'bc1-rgb': 8 };

/** Derived bytes of one level of `width` x `height` texels: whole 4x4 blocks. */
export function blockBytes(format: StaticMapFormat, width: number, height: number): number {
  return Math.ceil(width / 4) * Math.ceil(height / 4) * BLOCK_BYTES[format];
}

const unorm8 = (v: number) => Math.round(Math.min(1, Math.max(0, v)) * 255);

/** BC4's eight-level palette for endpoints r0 > r1 (bytes), as values in [0, 1]. */
export function bc4Palette(r0: number, r1: number): number[] {
  if (r0 <= r1) throw new RangeError(`the eight-level BC4 palette needs r0 > r1, got ${r0}, ${r1}`);
  return [r0, r1, ...[1, 2, 3, 4, 5, 6].map((i) => ((7 - i) * r0 + i * r1) / 7)].map((v) => v / 255);
}

/** One BC4 block of 16 values (row-major): endpoints at the block's max and min, each texel the nearest level. */
export function encodeBc4Block(values: ArrayLike<number>): Uint8Array {
  if (values.length !== 16) throw new RangeError(`a block has 16 values, got ${values.length}`);
  const out = new Uint8Array(8);
  let hi = 0;
  let lo = 255;
  for (let i = 0; i < 16; i++) {
    hi = Math.max(hi, unorm8(values[i]!));
    lo = Math.min(lo, unorm8(values[i]!));
  }
  out[0] = hi;
  out[1] = lo;
  // Equal endpoints: every index 0 decodes to r0 in either palette mode.
  if (hi === lo) return out;
  const palette = bc4Palette(hi, lo);
  let bits = 0n;
  for (let i = 0; i < 16; i++) bits |= BigInt(nearest(palette, (p) => Math.abs(p - values[i]!))) << BigInt(3 * i);
  for (let b = 0; b < 6; b++) out[2 + b] = Number((bits >> BigInt(8 * b)) & 0xffn);
  return out;
}

/** The value a BC4 block decodes to at texel i, by the format's definition. */
export function decodeBc4(block: Uint8Array, i: number): number {
  const [r0, r1] = [block[0]!, block[1]!];
  let bits = 0n;
  for (let b = 0; b < 6; b++) bits |= BigInt(block[2 + b]!) << BigInt(8 * b);
  const index = Number((bits >> BigInt(3 * i)) & 7n);
  if (r0 > r1) return bc4Palette(r0, r1)[index]!;
  return index === 0
    ? r0 / 255
    : index === 1
      ? r1 / 255
      : index === 6
        ? 0
        : index === 7
          ? 1
          : ((6 - index) * r0 + (index - 1) * r1) / 5 / 255;
}

const pack565 = (r: number, g: number) =>
  (Math.round(Math.min(1, Math.max(0, r)) * 31) << 11) | (Math.round(Math.min(1, Math.max(0, g)) * 63) << 5);
const unpack565 = (c: number): [number, number] => [((c >> 11) & 31) / 31, ((c >> 5) & 63) / 63];

/** One BC1 block of 16 (r, g) pairs: endpoints at the bounding box's corners in R5G6B5, four levels. */
export function encodeBc1Block(r: ArrayLike<number>, g: ArrayLike<number>): Uint8Array {
  if (r.length !== 16 || g.length !== 16) throw new RangeError('a block has 16 texels');
  const out = new Uint8Array(8);
  const c0 = pack565(Math.max(...Array.from(r)), Math.max(...Array.from(g)));
  const c1 = pack565(Math.min(...Array.from(r)), Math.min(...Array.from(g)));
  out.set([c0 & 0xff, c0 >> 8, c1 & 0xff, c1 >> 8]);
  // c0 >= c1 channel by channel, so c0 > c1 unless equal: four-colour mode; equal: index 0 everywhere.
  if (c0 === c1) return out;
  const [a, b] = [unpack565(c0), unpack565(c1)];
  const palette = [a, b, a.map((v, k) => (2 * v + b[k]!) / 3), a.map((v, k) => (v + 2 * b[k]!) / 3)];
  let bits = 0;
  for (let i = 0; i < 16; i++) bits |= nearest(palette, (p) => (p[0]! - r[i]!) ** 2 + (p[1]! - g[i]!) ** 2) << (2 * i);
  out.set([bits & 0xff, (bits >>> 8) & 0xff, (bits >>> 16) & 0xff, (bits >>> 24) & 0xff], 4);
  return out;
}

function nearest<T>(palette: T[], distance: (p: T) => number): number {
  let best = 0;
  for (let k = 1; k < palette.length; k++) if (distance(palette[k]!) < distance(palette[best]!)) best = k;
  return best;
}

/** A width x height two-channel map (r, g interleaved, row-major; sides multiples of 4) in `format`. */
export function encodeStaticMap(format: StaticMapFormat, rg: ArrayLike<number>, width: number, height: number): Uint8Array {
  if (width % 4 || height % 4) throw new RangeError(`map sides must be multiples of 4, got ${width} x ${height}`);
  if (rg.length !== width * height * 2) throw new RangeError(`expected ${width * height * 2} values, got ${rg.length}`);
  const out = new Uint8Array(blockBytes(format, width, height));
  const channel = (bx: number, by: number, c: number) =>
    Array.from({ length: 16 }, (_, i) => rg[((by * 4 + (i >> 2)) * width + bx * 4 + (i & 3)) * 2 + c]!);
  let offset = 0;
  for (let by = 0; by < height / 4; by++) {
    for (let bx = 0; bx < width / 4; bx++) {
      if (format === 'bc5-rg') {
        out.set(encodeBc4Block(channel(bx, by, 0)), offset);
        out.set(encodeBc4Block(channel(bx, by, 1)), offset + 8);
      } else out.set(encodeBc1Block(channel(bx, by, 0), channel(bx, by, 1)), offset);
      offset += BLOCK_BYTES[format];
    }
  }
  return out;
}
