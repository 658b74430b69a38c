/**
 * IEEE 754 binary16 ("half") conversion for float16 GPU readbacks.
 */

/** Largest finite half value. */
export const HALF_MAX = 65504;

/** Decode one binary16 bit pattern (0..0xffff), including subnormals, ±0, ±Inf and NaN. */
export function halfToFloat(h: number): number {
  if (!Number.isInteger(h) || h < 0 || h > 0xffff) throw new RangeError(`not a 16-bit pattern: ${h}`);
  const sign = h & 0x8000 ? -1 : 1;
  const exp = (h >>> 10) & 0x1f;
  const frac = h & 0x3ff;
  if (exp === 0) return sign * frac * 2 ** -24; // subnormal; frac 0 gives ±0 via the sign
  if (exp === 0x1f) return frac === 0 ? sign * Infinity : NaN;
  return sign * (1 + frac / 1024) * 2 ** (exp - 15);
}

// Readbacks hold millions of halves: a 64 Ki-entry table, built on first use, beats per-texel arithmetic.
let table: Float32Array | undefined;
export const halfTable = (): Float32Array => {
  if (!table) {
    table = new Float32Array(0x10000);
    for (let h = 0; h < 0x10000; h++) table[h] = halfToFloat(h);
  }
  return table;
};

/** Whether this host stores a Uint16Array little-endian, as the readback bytes are. */
const LITTLE_ENDIAN = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

/** The binary16 bit patterns of little-endian bytes: a view where the host allows one, else a copy. */
export function halfBits(bytes: Uint8Array): Uint16Array {
  if (bytes.length % 2 !== 0) throw new RangeError(`half-float data needs an even byte length, got ${bytes.length}`);
  const n = bytes.length / 2;
  if (LITTLE_ENDIAN && bytes.byteOffset % 2 === 0) return new Uint16Array(bytes.buffer, bytes.byteOffset, n);
  const out = new Uint16Array(n);
  for (let i = 0; i < n; i++) out[i] = (bytes[2 * i] as number) | ((bytes[2 * i + 1] as number) << 8);
  return out;
}

/**
 * Decode little-endian binary16 values; the byte length must be even. `into` (at least as long as
 * the halves) receives them instead of a new array, for callers that decode in chunks.
 */
export function decodeHalfArray(bytes: Uint8Array, into?: Float32Array): Float32Array {
  const t = halfTable();
  const halves = halfBits(bytes);
  const out = into ? into.subarray(0, halves.length) : new Float32Array(halves.length);
  for (let i = 0; i < halves.length; i++) out[i] = t[halves[i] as number] as number;
  return out;
}

/** Channel `c` of interleaved little-endian binary16 texels of `channels` channels, one value per texel. */
export function decodeHalfChannel(bytes: Uint8Array, channels: number, c: number): Float32Array {
  const t = halfTable();
  const halves = halfBits(bytes);
  if (halves.length % channels !== 0) throw new RangeError(`${halves.length} halves do not divide into ${channels} channels`);
  const out = new Float32Array(halves.length / channels);
  for (let i = 0, o = c; i < out.length; i++, o += channels) out[i] = t[halves[o] as number] as number;
  return out;
}

/** Round x to the nearest integer, ties to even. */
function roundHalfEven(x: number): number {
  const floor = Math.floor(x);
  const frac = x - floor;
  if (frac !== 0.5) return Math.round(x);
  return floor % 2 === 0 ? floor : floor + 1;
}

/** Encode a number as binary16 bits with round-to-nearest-even; overflow -> ±Inf, NaN -> 0x7e00. */
export function floatToHalf(f: number): number {
  if (Number.isNaN(f)) return 0x7e00;
  const sign = f < 0 || Object.is(f, -0) ? 0x8000 : 0;
  const a = Math.abs(f);
  // Below 2^-14 the value is a multiple of 2^-24 (subnormal); a carry to 1024 lands on the smallest normal.
  if (a < 2 ** -14) return sign | roundHalfEven(a * 2 ** 24);
  let e = Math.floor(Math.log2(a));
  // log2 can be off by one near powers of two; fix the exponent exactly.
  if (2 ** e > a) e--;
  else if (2 ** (e + 1) <= a) e++;
  if (e > 15) return sign | 0x7c00;
  // Scaling by 2^e and subtracting 1 are exact, so this rounds once. A mantissa carry to 1024
  // bumps the exponent, and from e = 15 that correctly yields Inf (values >= 65520).
  const m = roundHalfEven((a / 2 ** e - 1) * 1024);
  return sign | (((e + 15) << 10) + m);
}
