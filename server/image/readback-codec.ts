import { promisify } from 'node:util';
import { deflate, inflateSync } from 'node:zlib';
import { fromPlanes, toPlanes } from '../../mechanisms/shared/readback-planes.js';
import { ReadbackEncoding } from '../../schemas/bundle-files.js';

/**
 * Lossless storage of a tightly packed readback: byte planes with a row delta
 * (mechanisms/shared/readback-planes.ts), deflated (RFC 1951 in a zlib stream, RFC 1950). The
 * renderer page encodes its readbacks so itself (CompressionStream 'deflate'); the server encodes
 * what it did not get encoded (cached references). The decoder inverts each step exactly.
 */
export const READBACK_ENCODING = ReadbackEncoding.value;

/** zlib level 6 (zlib's and the browser's default): most of level 9's ratio on these planes at a fraction of its time. */
const DEFLATE_LEVEL = 6;

const deflateAsync = promisify(deflate);

/** Encoded off the event loop: the deflate runs on libuv's thread pool, so several readbacks (and the caller's own work) proceed at once. */
export async function encodeReadback(packed: Uint8Array, width: number, height: number, bytesPerTexel: number): Promise<Buffer> {
  return deflateAsync(toPlanes(packed, width, height, bytesPerTexel), { level: DEFLATE_LEVEL });
}

export function decodeReadback(stored: Uint8Array, width: number, height: number, bytesPerTexel: number): Uint8Array {
  return fromPlanes(inflateSync(stored), width, height, bytesPerTexel);
}
