/**
 * Row, column and mask measures over readbacks (row 0 at the top): per-pixel luminance, row
 * means, the horizontal wrap seam, exact image differences and mask agreement.
 */
import { assertImage, assertSameShape, type FloatImage } from './image.js';

/** Rec. 709 luminance per pixel; NaN where any of R, G, B is not finite. */
export function lumaOf(img: FloatImage): Float64Array {
  assertImage(img);
  if (img.channels < 3) throw new RangeError(`luminance needs 3 channels, got ${img.channels}`);
  const out = new Float64Array(img.width * img.height);
  for (let i = 0; i < out.length; i++) {
    const o = i * img.channels;
    out[i] = 0.2126 * img.data[o]! + 0.7152 * img.data[o + 1]! + 0.0722 * img.data[o + 2]!;
  }
  return out;
}

/** One channel as a plane. */
export function channelOf(img: FloatImage, c: number): Float64Array {
  assertImage(img);
  if (!Number.isInteger(c) || c < 0 || c >= img.channels) throw new RangeError(`channel ${c} outside 0..${img.channels - 1}`);
  const out = new Float64Array(img.width * img.height);
  for (let i = 0; i < out.length; i++) out[i] = img.data[i * img.channels + c]!;
  return out;
}

function assertPlane(values: ArrayLike<number>, width: number, height: number): void {
  if (!Number.isInteger(width) || !Number.isInteger(height) || width < 1 || height < 1)
    throw new RangeError(`plane size must be positive integers, got ${width}x${height}`);
  if (values.length !== width * height)
    throw new RangeError(`plane ${width}x${height} needs ${width * height} values, got ${values.length}`);
}

/** Mean of each row (top first). */
export function rowMeans(values: ArrayLike<number>, width: number, height: number): number[] {
  assertPlane(values, width, height);
  return Array.from({ length: height }, (_, y) => {
    let s = 0;
    for (let x = 0; x < width; x++) s += values[y * width + x]!;
    return s / width;
  });
}

export interface SeamMeasure {
  /** Mean over rows of |v(0, y) - v(W-1, y)|: the step across the horizontal wrap. */
  seam: number;
  /** Mean over rows and interior neighbours of |v(x, y) - v(x+1, y)|. */
  interior: number;
  /** seam / interior: about 1 for a map that wraps like its interior, large for a seam. */
  ratio: number;
}

/** Does a map wrap horizontally as continuously as its interior columns change? */
export function wrapSeam(values: ArrayLike<number>, width: number, height: number): SeamMeasure {
  assertPlane(values, width, height);
  if (width < 3) throw new RangeError('a wrap seam needs at least 3 columns');
  let seam = 0;
  let interior = 0;
  for (let y = 0; y < height; y++) {
    const row = y * width;
    seam += Math.abs(values[row]! - values[row + width - 1]!);
    for (let x = 0; x < width - 1; x++) interior += Math.abs(values[row + x]! - values[row + x + 1]!);
  }
  seam /= height;
  interior /= height * (width - 1);
  return { seam, interior, ratio: interior > 0 ? seam / interior : seam > 0 ? Infinity : 0 };
}

/** Largest |a - b| over every value of two same-shaped images (NaN counts as a difference of Infinity). */
export function maxAbsDifference(a: FloatImage, b: FloatImage): number {
  assertSameShape(a, b);
  let worst = 0;
  for (let i = 0; i < a.data.length; i++) {
    const d = Math.abs(a.data[i]! - b.data[i]!);
    worst = Math.max(worst, Number.isNaN(d) ? Infinity : d);
  }
  return worst;
}

/** Pixels where a measured mask (> 0.5 is set) disagrees with the expected one. */
export function maskMismatches(measured: ArrayLike<number>, expected: ArrayLike<boolean>): number {
  if (measured.length !== expected.length) throw new RangeError(`mask lengths differ: ${measured.length} vs ${expected.length}`);
  let n = 0;
  for (let i = 0; i < measured.length; i++) if (measured[i]! > 0.5 !== expected[i]) n++;
  return n;
}

/** Mean of the values where the mask holds; NaN when it never does. */
export function maskedMean(values: ArrayLike<number>, mask: ArrayLike<boolean>): number {
  if (values.length !== mask.length) throw new RangeError(`lengths differ: ${values.length} vs ${mask.length}`);
  let s = 0;
  let n = 0;
  for (let i = 0; i < values.length; i++) {
    if (!mask[i]) continue;
    s += values[i]!;
    n++;
  }
  return n ? s / n : NaN;
}
