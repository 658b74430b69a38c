/**
 * Pure measures over AO readbacks: per-pixel channels, region masks, morphology, and the
 * statistics the AO gates are stated in. Images are row-major, row 0 at the top.
 */

import { dilateBits, erodeBits } from './morphology.js';

export interface Plane {
  width: number;
  height: number;
  /** One value per pixel. */
  values: Float32Array;
}

export interface Mask {
  width: number;
  height: number;
  /** 1 = in the mask. */
  bits: Uint8Array;
}

interface Interleaved {
  width: number;
  height: number;
  channels: number;
  data: Float32Array;
  /** One channel read from the source without `data` (a decoded readback offers it). */
  channel?(c: number): Float32Array;
}

function assertSameSize(a: { width: number; height: number }, b: { width: number; height: number }, what: string): void {
  if (a.width !== b.width || a.height !== b.height) throw new RangeError(`${what}: ${a.width}x${a.height} vs ${b.width}x${b.height}`);
}

/** One channel of an interleaved image as a plane. */
export function channelPlane(img: Interleaved, channel: number): Plane {
  if (!Number.isInteger(channel) || channel < 0 || channel >= img.channels)
    throw new RangeError(`channel ${channel} outside 0..${img.channels - 1}`);
  const values = img.channel ? img.channel(channel) : interleavedChannel(img.data, img.channels, channel);
  return { width: img.width, height: img.height, values };
}

/** One channel of interleaved values, one value per texel. */
export function interleavedChannel(data: Float32Array, channels: number, channel: number): Float32Array {
  const values = new Float32Array(data.length / channels);
  for (let i = 0, o = channel; i < values.length; i++, o += channels) values[i] = data[o]!;
  return values;
}

/** Rec. 709 luminance of an RGB(A) image. */
export function luminancePlane(img: Interleaved): Plane {
  if (img.channels < 3) throw new RangeError(`luminance needs 3 or more channels, got ${img.channels}`);
  const { data, channels } = img;
  const n = img.width * img.height;
  const values = new Float32Array(n);
  for (let i = 0, o = 0; i < n; i++, o += channels) values[i] = 0.2126 * data[o]! + 0.7152 * data[o + 1]! + 0.0722 * data[o + 2]!;
  return { width: img.width, height: img.height, values };
}

/** Pixels whose value satisfies the predicate (non-finite values never do). */
export function maskWhere(p: Plane, test: (v: number, i: number) => boolean): Mask {
  const { values } = p;
  const bits = new Uint8Array(values.length);
  for (let i = 0; i < values.length; i++) {
    const v = values[i]!;
    if (Number.isFinite(v) && test(v, i)) bits[i] = 1;
  }
  return { width: p.width, height: p.height, bits };
}

/** Pixels of a region code (a float channel holding small integers). A loop of its own: metrics ask for full-size masks often. */
export function regionMask(codes: Plane, region: number): Mask {
  const { values } = codes;
  const bits = new Uint8Array(values.length);
  for (let i = 0; i < values.length; i++) if (Math.round(values[i]!) === region) bits[i] = 1;
  return { width: codes.width, height: codes.height, bits };
}

/** Pixels whose value lies in [low, high]: `maskWhere` with the test inlined (non-finite values never do; `high` may be Infinity). */
export function maskInRange(p: Plane, low: number, high: number): Mask {
  const { values } = p;
  const bits = new Uint8Array(values.length);
  for (let i = 0; i < values.length; i++) {
    const v = values[i]!;
    if (v >= low && v <= high && Number.isFinite(v)) bits[i] = 1;
  }
  return { width: p.width, height: p.height, bits };
}

export function and(a: Mask, b: Mask): Mask {
  assertSameSize(a, b, 'mask and');
  const [x, y] = [a.bits, b.bits];
  const bits = new Uint8Array(x.length);
  for (let i = 0; i < x.length; i++) bits[i] = x[i]! & y[i]!;
  return { width: a.width, height: a.height, bits };
}

export function not(a: Mask): Mask {
  const x = a.bits;
  const bits = new Uint8Array(x.length);
  for (let i = 0; i < x.length; i++) bits[i] = 1 - x[i]!;
  return { width: a.width, height: a.height, bits };
}

export function count(m: Mask): number {
  const { bits } = m;
  let n = 0;
  for (let i = 0; i < bits.length; i++) n += bits[i]!;
  return n;
}

/**
 * Keep a pixel only if every in-image pixel within Chebyshev radius r is in the mask: removes a
 * band of r pixels along inner boundaries (the image border itself is not a boundary).
 */
export function erode(m: Mask, r: number): Mask {
  return { width: m.width, height: m.height, bits: erodeBits(m.bits, m.width, m.height, r, true) };
}

/** Add every pixel within Chebyshev radius r of the mask. */
export function dilate(m: Mask, r: number): Mask {
  return { width: m.width, height: m.height, bits: dilateBits(m.bits, m.width, m.height, r) };
}

export interface MaskedStats {
  n: number;
  mean: number;
  min: number;
  max: number;
}

/** Mean, min and max of the finite values inside the mask; NaN statistics when it is empty. */
export function maskedStats(p: Plane, m: Mask): MaskedStats {
  assertSameSize(p, m, 'maskedStats');
  let n = 0;
  let sum = 0;
  let min = Infinity;
  let max = -Infinity;
  const { values } = p;
  const { bits } = m;
  for (let i = 0; i < values.length; i++) {
    const v = values[i]!;
    if (bits[i] !== 1 || !Number.isFinite(v)) continue;
    n++;
    sum += v;
    if (v < min) min = v;
    if (v > max) max = v;
  }
  return n === 0 ? { n, mean: NaN, min: NaN, max: NaN } : { n, mean: sum / n, min, max };
}

/** Relative change of `test` against `reference` inside the mask: sum |t - r| / sum |r|. */
export function relativeChange(test: Plane, reference: Plane, m: Mask): number {
  assertSameSize(test, reference, 'relativeChange');
  assertSameSize(test, m, 'relativeChange mask');
  let diff = 0;
  let base = 0;
  for (let i = 0; i < m.bits.length; i++) {
    if (m.bits[i] !== 1) continue;
    const t = test.values[i]!;
    const r = reference.values[i]!;
    if (!Number.isFinite(t) || !Number.isFinite(r)) continue;
    diff += Math.abs(t - r);
    base += Math.abs(r);
  }
  return base > 0 ? diff / base : NaN;
}

/** Mean |a - b| inside the mask (NaN when empty). */
export function meanAbsDifference(a: Plane, b: Plane, m: Mask): number {
  assertSameSize(a, b, 'meanAbsDifference');
  let n = 0;
  let sum = 0;
  for (let i = 0; i < m.bits.length; i++) {
    if (m.bits[i] !== 1) continue;
    const d = a.values[i]! - b.values[i]!;
    if (!Number.isFinite(d)) continue;
    n++;
    sum += Math.abs(d);
  }
  return n === 0 ? NaN : sum / n;
}

/**
 * High-frequency variance: the mean over mask pixels whose whole (2r+1)^2 window lies in the mask
 * of (v - window mean)^2. A smooth AO gradient contributes little; per-pixel grain contributes
 * fully. NaN when no pixel has a complete window.
 */
export function localVariance(p: Plane, m: Mask, r: number): { variance: number; pixels: number } {
  assertSameSize(p, m, 'localVariance');
  if (!Number.isInteger(r) || r < 1) throw new RangeError(`window radius must be an integer >= 1, got ${r}`);
  const { width: w, height: h } = p;
  let pixels = 0;
  let total = 0;
  for (let y = r; y < h - r; y++) {
    for (let x = r; x < w - r; x++) {
      let ok = true;
      let sum = 0;
      for (let dy = -r; dy <= r && ok; dy++) {
        for (let dx = -r; dx <= r; dx++) {
          const i = (y + dy) * w + (x + dx);
          const v = p.values[i]!;
          if (m.bits[i] !== 1 || !Number.isFinite(v)) {
            ok = false;
            break;
          }
          sum += v;
        }
      }
      if (!ok) continue;
      const mean = sum / (2 * r + 1) ** 2;
      const d = p.values[y * w + x]! - mean;
      total += d * d;
      pixels++;
    }
  }
  return { variance: pixels === 0 ? NaN : total / pixels, pixels };
}

/**
 * AO footprint: the occlusion-weighted mean distance from the nearest occluder,
 * sum((1 - v) d) / sum(1 - v), over mask pixels with 0 <= d <= maxDistance. World units, so it
 * should not depend on the viewport's aspect. NaN when nothing in the mask is occluded.
 */
export function occlusionFootprint(
  visibility: Plane,
  distance: Plane,
  m: Mask,
  maxDistance: number,
): { footprint: number; pixels: number; occlusion: number } {
  assertSameSize(visibility, distance, 'occlusionFootprint');
  let weight = 0;
  let moment = 0;
  let pixels = 0;
  for (let i = 0; i < m.bits.length; i++) {
    const d = distance.values[i]!;
    const v = visibility.values[i]!;
    if (m.bits[i] !== 1 || !(d >= 0 && d <= maxDistance) || !Number.isFinite(v)) continue;
    const o = Math.max(0, 1 - v);
    weight += o;
    moment += o * d;
    pixels++;
  }
  return { footprint: weight > 0 ? moment / weight : NaN, pixels, occlusion: weight };
}

/** The bounding range [min, max] of a plane's finite values inside the mask. */
export function maskedRange(p: Plane, m: Mask): [number, number] {
  const s = maskedStats(p, m);
  return [s.min, s.max];
}
