import { interleavedChannel } from '../../server/image/ao-measures.js';
import { decodeHalfChannel } from '../../server/image/half-float.js';
import { bytesPerChannel, type ScanResult, scanTexels, toFloat32, unpadRows } from '../../server/image/readback.js';
import type { ReadbackBytes } from '../../server/measurement.js';

/** A readback as linear floats, tightly packed, row 0 at the top. */
export interface DecodedTarget {
  name: string;
  role: string;
  arm: string;
  width: number;
  height: number;
  channels: number;
  data: Float32Array;
  /** One channel, one value per pixel: read from the texels without decoding the others (absent: take it from `data`). */
  channel?(c: number): Float32Array;
}

/** A readback's texel bytes with its rows tight (no copy when they already are). */
const texelsOf = (r: ReadbackBytes): Uint8Array =>
  unpadRows(r.bytes, r.width, r.height, r.channels * bytesPerChannel(r.texelType), r.bytesPerRow);

/**
 * The readback as floats, decoded when `data` is first read: a run holds dozens of full-size
 * targets, and those only scanned for health (extremes) are never materialised as floats.
 */
export function decodeTarget(r: ReadbackBytes): DecodedTarget {
  const packed = texelsOf(r);
  return {
    name: r.name,
    role: r.role,
    arm: r.arm,
    width: r.width,
    height: r.height,
    channels: r.channels,
    // Replaced by a plain property on first read: metrics index `data` in per-pixel loops.
    get data(): Float32Array {
      const data = toFloat32(packed, r.texelType);
      Object.defineProperty(this, 'data', { value: data, enumerable: true });
      return data;
    },
    // Probe views are read a channel at a time: a half target's channel is decoded alone, unless its floats already are.
    channel(c: number): Float32Array {
      if (c < 0 || c >= r.channels || !Number.isInteger(c)) throw new RangeError(`${r.name} has no channel ${c}`);
      const decoded = Object.getOwnPropertyDescriptor(this, 'data')?.value as Float32Array | undefined;
      if (r.texelType === 'float16' && !decoded) return decodeHalfChannel(packed, r.channels, c);
      return interleavedChannel(decoded ?? this.data, r.channels, c);
    },
  };
}

/** The readback's non-finite, overflow and per-channel statistics, read from its bytes. */
export const scanReadback = (r: ReadbackBytes): ScanResult => scanTexels(texelsOf(r), r.texelType, r.channels);

/** Rec. 709 luminance of every pixel whose RGB is finite. */
export function luminances(t: DecodedTarget): number[] {
  const out: number[] = [];
  for (let i = 0; i < t.width * t.height; i++) {
    const o = i * t.channels;
    const y = 0.2126 * t.data[o]! + 0.7152 * t.data[o + 1]! + 0.0722 * t.data[o + 2]!;
    if (Number.isFinite(y)) out.push(y);
  }
  return out;
}

/** One channel of a packed view as its own target (in channel 0), alpha kept so coverage still reads. */
export function unpackChannel(t: DecodedTarget, channel: number, name: string): DecodedTarget {
  if (channel < 0 || channel >= t.channels) throw new RangeError(`${t.name} has no channel ${channel}`);
  const data = new Float32Array(t.width * t.height * 4);
  for (let i = 0; i < t.width * t.height; i++) {
    data[i * 4] = t.data[i * t.channels + channel]!;
    data[i * 4 + 3] = t.channels === 4 ? t.data[i * 4 + 3]! : 1;
  }
  return { name, role: t.role, arm: t.arm, width: t.width, height: t.height, channels: 4, data };
}
