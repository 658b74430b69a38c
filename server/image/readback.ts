/**
 * Helpers for WebGPU texture readbacks: strip row padding, convert texels to floats, and scan them.
 */
import { decodeHalfArray, HALF_MAX, halfBits, halfTable } from './half-float.js';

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

/**
 * Per-channel statistics gathered over one or more runs of interleaved values: a readback can be
 * scanned chunk by chunk as it is decoded, each chunk still in cache for its channels' passes.
 */
class ScanAccumulator {
  private readonly min: Float64Array;
  private readonly max: Float64Array;
  private readonly sum: Float64Array;
  private readonly count: Float64Array;
  private values = 0;
  private nan = 0;
  private posInf = 0;
  private negInf = 0;
  private halfOverflow = 0;
  private outOfRange = 0;

  constructor(
    private readonly channels: number,
    private readonly low: number,
    private readonly high: number,
    private readonly halfLimit: number,
  ) {
    this.min = new Float64Array(channels).fill(Infinity);
    this.max = new Float64Array(channels).fill(-Infinity);
    this.sum = new Float64Array(channels);
    this.count = new Float64Array(channels);
  }

  /** Whole texels (a multiple of `channels` values): one strided pass per channel, counters in locals. */
  add(values: Float32Array): void {
    const { channels, low, high, halfLimit } = this;
    for (let c = 0; c < channels; c++) {
      let min = this.min[c] as number;
      let max = this.max[c] as number;
      let sum = 0;
      let count = 0;
      for (let i = c; i < values.length; i += channels) {
        const v = values[i] as number;
        // Only NaN and ±Inf give a non-zero (NaN) difference.
        if (v - v !== 0) {
          if (v === Infinity) this.posInf++;
          else if (v === -Infinity) this.negInf++;
          else this.nan++;
          continue;
        }
        if (v > halfLimit || v < -halfLimit) this.halfOverflow++;
        if (v < low || v > high) this.outOfRange++;
        if (v < min) min = v;
        if (v > max) max = v;
        sum += v;
        count++;
      }
      this.commit(c, min, max, sum, count);
    }
    this.values += values.length;
  }

  /**
   * `add` of binary16 values, each read through the decoding table where it is used rather than
   * decoded into an array first; NaN and Inf are told by their bits. The same sums in the same order.
   */
  addHalves(halves: Uint16Array, table: Float32Array): void {
    const { channels, low, high } = this;
    for (let c = 0; c < channels; c++) {
      let min = this.min[c] as number;
      let max = this.max[c] as number;
      let sum = 0;
      let count = 0;
      for (let i = c; i < halves.length; i += channels) {
        const h = halves[i] as number;
        if ((h & 0x7c00) === 0x7c00) {
          if (h & 0x3ff) this.nan++;
          else if (h & 0x8000) this.negInf++;
          else this.posInf++;
          continue;
        }
        const v = table[h] as number;
        if (v < low || v > high) this.outOfRange++;
        if (v < min) min = v;
        if (v > max) max = v;
        sum += v;
        count++;
      }
      this.commit(c, min, max, sum, count);
    }
    this.values += halves.length;
  }

  private commit(c: number, min: number, max: number, sum: number, count: number): void {
    this.min[c] = min;
    this.max[c] = max;
    this.sum[c] = (this.sum[c] as number) + sum;
    this.count[c] = (this.count[c] as number) + count;
  }

  result(): ScanResult {
    const perChannel = Array.from(this.count, (n, c) =>
      n === 0 ? { min: NaN, max: NaN, mean: NaN } : { min: this.min[c]!, max: this.max[c]!, mean: this.sum[c]! / n },
    );
    const { nan, posInf, negInf, halfOverflow, outOfRange } = this;
    return { pixels: this.values / this.channels, nan, posInf, negInf, halfOverflow, outOfRange, perChannel };
  }
}

type ScanOptions = { type: TexelType; range?: [number, number] };

/** Texels scanned per chunk: at most 64 KiB of floats, so each channel's pass finds the chunk in cache. */
const SCAN_CHUNK_TEXELS = 4096;

function accumulatorFor(channels: number, opts: ScanOptions): ScanAccumulator {
  assertPositiveInteger('channels', channels);
  const range = opts.range;
  if (range && !(range[0] <= range[1])) throw new RangeError(`invalid range [${range[0]}, ${range[1]}]`);
  // A float16 readback cannot hold finite values above HALF_MAX (they already became Inf, which is
  // indistinguishable from a genuine Inf), so the check only means something for float32 data.
  const [low, high] = range ?? [-Infinity, Infinity];
  return new ScanAccumulator(channels, low, high, opts.type === 'float32' ? HALF_MAX : Infinity);
}

/** Count non-finite, half-overflowing and out-of-range values, and per-channel min/max/mean of finite ones. */
export function scanValues(values: Float32Array, channels: number, opts: ScanOptions): ScanResult {
  if (values.length % channels !== 0) {
    throw new RangeError(`${values.length} values do not divide into ${channels} channels`);
  }
  const scan = accumulatorFor(channels, opts);
  const step = SCAN_CHUNK_TEXELS * channels;
  for (let at = 0; at < values.length; at += step) scan.add(values.subarray(at, at + step));
  return scan.result();
}

/**
 * `scanValues` of tightly packed texel bytes, the same result as scanning `toFloat32(bytes)`.
 * float16 data is scanned from its bit patterns, each value decoded by table where it is tested,
 * so a target no metric reads as floats is scanned without materialising its floats.
 */
export function scanTexels(bytes: Uint8Array, type: TexelType, channels: number, range?: [number, number]): ScanResult {
  const opts: ScanOptions = { type, ...(range ? { range } : {}) };
  if (type !== 'float16') return scanValues(toFloat32(bytes, type), channels, opts);
  const texelBytes = 2 * channels;
  if (bytes.length % texelBytes !== 0) throw new RangeError(`${bytes.length} bytes do not divide into ${channels}-channel half texels`);
  const scan = accumulatorFor(channels, opts);
  const halves = halfBits(bytes);
  const table = halfTable();
  const step = SCAN_CHUNK_TEXELS * channels;
  for (let at = 0; at < halves.length; at += step) scan.addHalves(halves.subarray(at, at + step), table);
  return scan.result();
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
