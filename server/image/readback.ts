/**
 * Helpers for WebGPU texture readbacks: strip row padding, convert texels to floats, and scan them.
 */
import { decodeHalfArray, HALF_MAX } from './half-float.js';

export type TexelType = 'float16' | 'float32' | 'uint8';

/** Bytes per channel for a texel type. */
export function bytesPerChannel(type: TexelType): number {
  return { float16: 2, float32: 4, uint8: 1 }[type];
}

function assertPositiveInteger(name: string, v: number): void {
  if (!Number.isInteger(v) || v < 1) throw new RangeError(`${name} must be a positive integer, got ${v}`);
}

/**
 * Copy padded rows (bytesPerRow apart, WebGPU aligns them to 256) into a tightly packed buffer.
 * The last row may be padded or not; already-tight input is returned without copying.
 */
export function unpadRows(bytes: Uint8Array, width: number, height: number, bytesPerTexel: number, bytesPerRow: number): Uint8Array {
  assertPositiveInteger('width', width);
  assertPositiveInteger('height', height);
  assertPositiveInteger('bytesPerTexel', bytesPerTexel);
  assertPositiveInteger('bytesPerRow', bytesPerRow);
  const rowBytes = width * bytesPerTexel;
  if (bytesPerRow < rowBytes) {
    throw new RangeError(`bytesPerRow ${bytesPerRow} is less than width*bytesPerTexel = ${rowBytes}`);
  }
  const needed = (height - 1) * bytesPerRow + rowBytes;
  if (bytes.length < needed) {
    throw new RangeError(
      `readback of ${bytes.length} bytes is too short for ${width}x${height} at ${bytesPerTexel} B/texel ` +
        `and ${bytesPerRow} B/row (needs ${needed})`,
    );
  }
  const tight = rowBytes * height;
  if (bytesPerRow === rowBytes) return bytes.length === tight ? bytes : bytes.subarray(0, tight);
  const out = new Uint8Array(tight);
  for (let y = 0; y < height; y++) {
    out.set(bytes.subarray(y * bytesPerRow, y * bytesPerRow + rowBytes), y * rowBytes);
  }
  return out;
}

/** Convert tightly packed texel bytes to floats: uint8 -> v/255, float32 and float16 little-endian. */
export function toFloat32(bytes: Uint8Array, type: TexelType): Float32Array {
  if (type === 'uint8') return Float32Array.from(bytes, (v) => v / 255);
  if (type === 'float16') return decodeHalfArray(bytes);
  if (bytes.length % 4 !== 0) throw new RangeError(`float32 data needs a byte length divisible by 4, got ${bytes.length}`);
  // DataView reads little-endian regardless of host order and tolerates unaligned byteOffset.
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const out = new Float32Array(bytes.length / 4);
  for (let i = 0; i < out.length; i++) out[i] = view.getFloat32(4 * i, true);
  return out;
}

export interface ChannelStats {
  min: number;
  max: number;
  mean: number;
}

export interface ScanResult {
  pixels: number;
  nan: number;
  posInf: number;
  negInf: number;
  /** Finite |v| > HALF_MAX in float32 data: values that would overflow to Inf if stored as half. */
  halfOverflow: number;
  /** Finite values outside opts.range (0 when no range is given). */
  outOfRange: number;
  /** Per channel over finite values only; NaN when a channel has none. */
  perChannel: ChannelStats[];
}

/** NaN and Inf values of a scan. */
export const nonFiniteOf = (s: ScanResult): number => s.nan + s.posInf + s.negInf;

/** Inf in a half-float target is an overflow (|x| > 65504) or a true Inf: both gate at zero. */
export const halfOverflowOf = (s: ScanResult): number => s.posInf + s.negInf + s.halfOverflow;

/** Count non-finite, half-overflowing and out-of-range values, and per-channel min/max/mean of finite ones. */
export function scanValues(values: Float32Array, channels: number, opts: { type: TexelType; range?: [number, number] }): ScanResult {
  assertPositiveInteger('channels', channels);
  if (values.length % channels !== 0) {
    throw new RangeError(`${values.length} values do not divide into ${channels} channels`);
  }
  const range = opts.range;
  if (range && !(range[0] <= range[1])) throw new RangeError(`invalid range [${range[0]}, ${range[1]}]`);
  // A float16 readback cannot hold finite values above HALF_MAX (they already became Inf, which is
  // indistinguishable from a genuine Inf), so the check only means something for float32 data.
  const checkHalf = opts.type === 'float32';
  let nan = 0;
  let posInf = 0;
  let negInf = 0;
  let halfOverflow = 0;
  let outOfRange = 0;
  const perChannel: ChannelStats[] = [];
  const [low, high] = range ?? [-Infinity, Infinity];
  const halfLimit = checkHalf ? HALF_MAX : Infinity;
  // One strided pass per channel with plain locals: readbacks hold millions of values.
  for (let c = 0; c < channels; c++) {
    let min = Infinity;
    let max = -Infinity;
    let sum = 0;
    let count = 0;
    for (let i = c; i < values.length; i += channels) {
      const v = values[i] as number;
      // Only NaN and ±Inf give a non-zero (NaN) difference.
      if (v - v !== 0) {
        if (v === Infinity) posInf++;
        else if (v === -Infinity) negInf++;
        else nan++;
        continue;
      }
      if (v > halfLimit || v < -halfLimit) halfOverflow++;
      if (v < low || v > high) outOfRange++;
      min = Math.min(min, v);
      max = Math.max(max, v);
      sum += v;
      count++;
    }
    perChannel.push(count === 0 ? { min: NaN, max: NaN, mean: NaN } : { min, max, mean: sum / count });
  }
  return { pixels: values.length / channels, nan, posInf, negInf, halfOverflow, outOfRange, perChannel };
}

/**
 * Mean of one channel over a pixel rectangle, skipping (and counting) non-finite values.
 * Row 0 is the top row, matching WebGPU readback order (unlike WebGL's bottom-up readPixels).
 */
export function regionMean(
  values: Float32Array,
  width: number,
  channels: number,
  rect: { x: number; y: number; w: number; h: number },
  channel: number,
): { mean: number; count: number; nonFinite: number } {
  assertPositiveInteger('width', width);
  assertPositiveInteger('channels', channels);
  if (!Number.isInteger(channel) || channel < 0 || channel >= channels) {
    throw new RangeError(`channel ${channel} is outside 0..${channels - 1}`);
  }
  const height = Math.floor(values.length / (width * channels));
  const { x, y, w, h } = rect;
  const ints = [x, y, w, h].every(Number.isInteger);
  if (!ints || w < 1 || h < 1 || x < 0 || y < 0 || x + w > width || y + h > height) {
    throw new RangeError(`rect {x:${x}, y:${y}, w:${w}, h:${h}} is empty or outside the ${width}x${height} image`);
  }
  let sum = 0;
  let count = 0;
  let nonFinite = 0;
  for (let row = y; row < y + h; row++) {
    for (let col = x; col < x + w; col++) {
      const v = values[(row * width + col) * channels + channel] as number;
      if (Number.isFinite(v)) {
        sum += v;
        count++;
      } else nonFinite++;
    }
  }
  return { mean: count === 0 ? NaN : sum / count, count, nonFinite };
}
