/**
 * Pure measures over decoded material readbacks (RGBA floats, row 0 at the top): coverage from
 * alpha, unit length of normal views, mask IoU, paired before/after statistics, boundary maps and
 * their agreement across channels, and probe-ratio reflectance.
 */

import { dilateBits, erodeBits } from './morphology.js';

export interface Rgba {
  width: number;
  height: number;
  channels: number;
  data: Float32Array;
}

/** 1 where alpha > threshold and RGB is finite: the pixels a mesh covered (targets cleared to alpha 0). */
export function coverage(t: Rgba, threshold = 0.5): Uint8Array {
  const out = new Uint8Array(t.width * t.height);
  for (let i = 0; i < out.length; i++) {
    const o = i * t.channels;
    const a = t.channels > 3 ? t.data[o + 3]! : 1;
    const finite = Number.isFinite(t.data[o]!) && Number.isFinite(t.data[o + 1]!) && Number.isFinite(t.data[o + 2]!);
    out[i] = a > threshold && finite ? 1 : 0;
  }
  return out;
}

/** Shrink a mask by r pixels (a pixel stays if its whole (2r+1)^2 neighbourhood, inside the image, is set). */
export const erode = (mask: Uint8Array, width: number, height: number, r: number) => erodeBits(mask, width, height, r, false);

/** Grow a mask by r pixels (Chebyshev distance). */
export const dilate = dilateBits;

export const count = (mask: Uint8Array) => mask.reduce((n, v) => n + v, 0);

/** | |rgb| - 1 | over masked pixels: mean and max, and how many pixels were measured. */
export function unitLengthError(t: Rgba, mask: Uint8Array): { mean: number; max: number; pixels: number } {
  let sum = 0;
  let max = 0;
  let pixels = 0;
  for (let i = 0; i < mask.length; i++) {
    if (!mask[i]) continue;
    const o = i * t.channels;
    const e = Math.abs(Math.hypot(t.data[o]!, t.data[o + 1]!, t.data[o + 2]!) - 1);
    sum += e;
    max = Math.max(max, e);
    pixels++;
  }
  return { mean: pixels ? sum / pixels : NaN, max: pixels ? max : NaN, pixels };
}

/** Intersection over union of two masks; NaN when both are empty. */
export function maskIoU(a: Uint8Array, b: Uint8Array): { iou: number; intersection: number; union: number } {
  if (a.length !== b.length) throw new RangeError(`mask sizes differ: ${a.length} vs ${b.length}`);
  let intersection = 0;
  let union = 0;
  for (let i = 0; i < a.length; i++) {
    if (a[i] && b[i]) intersection++;
    if (a[i] || b[i]) union++;
  }
  return { iou: union ? intersection / union : NaN, intersection, union };
}

/** Per-pixel channel-0 differences after - before over masked pixels: min, max, max |d|, mean, and max of `after`. */
export function pairedChange(
  before: Rgba,
  after: Rgba,
  mask: Uint8Array,
): { minIncrease: number; maxIncrease: number; maxAbsChange: number; meanIncrease: number; maxAfter: number; pixels: number } {
  if (before.width !== after.width || before.height !== after.height) throw new RangeError('before and after views differ in size');
  let min = Infinity;
  let max = -Infinity;
  let maxAbs = 0;
  let sum = 0;
  let maxAfter = -Infinity;
  let pixels = 0;
  for (let i = 0; i < mask.length; i++) {
    if (!mask[i]) continue;
    const b = before.data[i * before.channels]!;
    const a = after.data[i * after.channels]!;
    const d = a - b;
    min = Math.min(min, d);
    max = Math.max(max, d);
    maxAbs = Math.max(maxAbs, Math.abs(d));
    maxAfter = Math.max(maxAfter, a);
    sum += d;
    pixels++;
  }
  if (!pixels) return { minIncrease: NaN, maxIncrease: NaN, maxAbsChange: NaN, meanIncrease: NaN, maxAfter: NaN, pixels };
  return { minIncrease: min, maxIncrease: max, maxAbsChange: maxAbs, meanIncrease: sum / pixels, maxAfter, pixels };
}

/**
 * Boundary pixels of a channel: where the 3x3 neighbourhood (within the mask) spans at least
 * `threshold` in any of the listed channels.
 */
export function boundaryMap(t: Rgba, channels: number[], threshold: number, mask?: Uint8Array): Uint8Array {
  const { width, height } = t;
  const out = new Uint8Array(width * height);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      if (mask && !mask[y * width + x]) continue;
      let edge = false;
      for (const c of channels) {
        let lo = Infinity;
        let hi = -Infinity;
        for (let dy = -1; dy <= 1; dy++) {
          for (let dx = -1; dx <= 1; dx++) {
            const nx = x + dx;
            const ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= width || ny >= height || (mask && !mask[ny * width + nx])) continue;
            const v = t.data[(ny * width + nx) * t.channels + c]!;
            if (!Number.isFinite(v)) continue;
            lo = Math.min(lo, v);
            hi = Math.max(hi, v);
          }
        }
        if (hi - lo >= threshold) {
          edge = true;
          break;
        }
      }
      out[y * width + x] = edge ? 1 : 0;
    }
  }
  return out;
}

/**
 * How well a channel's boundaries agree with reference (semantic) boundaries, within `radius` px:
 * precision = channel boundary pixels near a reference boundary / channel boundary pixels
 * (1 - precision = a second boundary the reference does not have); recall = the converse.
 */
export function boundaryAgreement(channel: Uint8Array, reference: Uint8Array, width: number, height: number, radius: number) {
  const nearReference = dilate(reference, width, height, radius);
  const nearChannel = dilate(channel, width, height, radius);
  let channelEdges = 0;
  let referenceEdges = 0;
  let matchedChannel = 0;
  let matchedReference = 0;
  for (let i = 0; i < channel.length; i++) {
    if (channel[i]) {
      channelEdges++;
      if (nearReference[i]) matchedChannel++;
    }
    if (reference[i]) {
      referenceEdges++;
      if (nearChannel[i]) matchedReference++;
    }
  }
  return {
    precision: channelEdges ? matchedChannel / channelEdges : NaN,
    recall: referenceEdges ? matchedReference / referenceEdges : NaN,
    channelEdges,
    referenceEdges,
  };
}

/** Mean of each of the first three channels over masked pixels (NaN when the mask is empty). */
export function maskedMeanRgb(t: Rgba, mask: Uint8Array): [number, number, number] {
  const sum = [0, 0, 0];
  let n = 0;
  for (let i = 0; i < mask.length; i++) {
    if (!mask[i]) continue;
    for (let c = 0; c < 3; c++) sum[c]! += t.data[i * t.channels + c]!;
    n++;
  }
  return n ? [sum[0]! / n, sum[1]! / n, sum[2]! / n] : [NaN, NaN, NaN];
}

/**
 * Reflectance from three probe radiances sharing A and B (L = F0*A + B): (L - L_black)/(L_white - L_black).
 * NaN when white and black do not differ (nothing reflected to measure).
 */
export function probeRatio(probe: number, black: number, white: number): number {
  const span = white - black;
  return Math.abs(span) > 1e-6 ? (probe - black) / span : NaN;
}

/** Max of the RGB channels and the Rec. 709 luminance over masked pixels, and how many masked pixels exceed `limit` in any channel. */
export function maskedMax(
  t: Rgba,
  mask: Uint8Array,
  limit = Infinity,
): { maxChannel: number; maxLuminance: number; above: number; pixels: number } {
  let maxChannel = -Infinity;
  let maxLuminance = -Infinity;
  let above = 0;
  let pixels = 0;
  for (let i = 0; i < mask.length; i++) {
    if (!mask[i]) continue;
    const o = i * t.channels;
    const r = t.data[o]!;
    const g = t.data[o + 1]!;
    const b = t.data[o + 2]!;
    const m = Math.max(r, g, b);
    maxChannel = Math.max(maxChannel, m);
    maxLuminance = Math.max(maxLuminance, 0.2126 * r + 0.7152 * g + 0.0722 * b);
    if (m > limit) above++;
    pixels++;
  }
  return pixels ? { maxChannel, maxLuminance, above, pixels } : { maxChannel: NaN, maxLuminance: NaN, above: 0, pixels };
}

/** Pixels of a rectangle given as fractions of the image, as a mask. */
export function rectMask(width: number, height: number, x0: number, x1: number, y0: number, y1: number): Uint8Array {
  const out = new Uint8Array(width * height);
  const xa = Math.ceil(x0 * width);
  const xb = Math.floor(x1 * width);
  const ya = Math.ceil(y0 * height);
  const yb = Math.floor(y1 * height);
  for (let y = ya; y < yb; y++) for (let x = xa; x < xb; x++) out[y * width + x] = 1;
  return out;
}

/** Pixels where channel 0 is below / at least `threshold`, within an optional mask. */
export function thresholdMask(t: Rgba, threshold: number, below: boolean, mask?: Uint8Array): Uint8Array {
  const out = new Uint8Array(t.width * t.height);
  for (let i = 0; i < out.length; i++) {
    if (mask && !mask[i]) continue;
    const v = t.data[i * t.channels]!;
    if (!Number.isFinite(v)) continue;
    out[i] = (below ? v < threshold : v >= threshold) ? 1 : 0;
  }
  return out;
}

export const and = (a: Uint8Array, b: Uint8Array) => a.map((v, i) => (v && b[i] ? 1 : 0));
