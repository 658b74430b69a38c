import { promisify } from 'node:util';
import { deflate, inflateSync } from 'node:zlib';
import { ReadbackEncoding } from '../../schemas/bundle-files.js';

/**
 * Lossless storage of a tightly packed readback: the bytes of each texel are split into planes
 * (byte k of every texel together, the shuffle filter of HDF5/Blosc), each plane row is
 * delta-coded against its left neighbour (PNG's Sub filter, RFC 2083 §6.3), then deflated
 * (RFC 1951). Sign, exponent and high mantissa bytes of smooth float images become long runs of
 * zeros; the decoder inverts each step exactly.
 */
export const READBACK_ENCODING = ReadbackEncoding.value;

/** zlib level 6: most of level 9's ratio on these planes at a fraction of its time. */
const DEFLATE_LEVEL = 6;

function check(length: number, width: number, height: number, bytesPerTexel: number): void {
  for (const [name, v] of [
    ['width', width],
    ['height', height],
    ['bytesPerTexel', bytesPerTexel],
  ] as const) {
    if (!Number.isInteger(v) || v < 1) throw new RangeError(`${name} must be a positive integer, got ${v}`);
  }
  if (length !== width * height * bytesPerTexel)
    throw new RangeError(`${length} bytes are not ${width}x${height} texels of ${bytesPerTexel} bytes`);
}

const deflateAsync = promisify(deflate);

/** Encoded off the event loop: the deflate runs on libuv's thread pool, so several readbacks (and the caller's own work) proceed at once. */
export async function encodeReadback(packed: Uint8Array, width: number, height: number, bytesPerTexel: number): Promise<Buffer> {
  check(packed.byteLength, width, height, bytesPerTexel);
  const texels = width * height;
  const planes = new Uint8Array(packed.byteLength);
  for (let k = 0; k < bytesPerTexel; k++) {
    const base = k * texels;
    for (let y = 0; y < height; y++) {
      let prev = 0;
      for (let x = 0; x < width; x++) {
        const t = y * width + x;
        const v = packed[t * bytesPerTexel + k]!;
        planes[base + t] = (v - prev) & 0xff;
        prev = v;
      }
    }
  }
  return deflateAsync(planes, { level: DEFLATE_LEVEL });
}

export function decodeReadback(stored: Uint8Array, width: number, height: number, bytesPerTexel: number): Uint8Array {
  const planes = inflateSync(stored);
  check(planes.byteLength, width, height, bytesPerTexel);
  const texels = width * height;
  const packed = new Uint8Array(planes.byteLength);
  for (let k = 0; k < bytesPerTexel; k++) {
    const base = k * texels;
    for (let y = 0; y < height; y++) {
      let prev = 0;
      for (let x = 0; x < width; x++) {
        const t = y * width + x;
        prev = (prev + planes[base + t]!) & 0xff;
        packed[t * bytesPerTexel + k] = prev;
      }
    }
  }
  return packed;
}
