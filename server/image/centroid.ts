/**
 * Weighted centroids and second moments of a non-negative plane (row 0 at the top, pixel
 * centres on integer coordinates), restricted to values above a fraction of the plane's peak.
 */

export interface Blob {
  /** Centroid in pixel coordinates. */
  x: number;
  y: number;
  /** Sum of weights and pixel count above the threshold. */
  weight: number;
  pixels: number;
  peak: number;
  /** Central second moments (pixels^2). */
  xx: number;
  yy: number;
  xy: number;
  /** Eigenvalues of the moment matrix, major >= minor. */
  major: number;
  minor: number;
  /** sqrt(minor / major): 1 for a circle, b/a for an ellipse. */
  axisRatio: number;
  /** Angle of the major axis from +x, radians in (-pi/2, pi/2]. */
  angle: number;
}

/**
 * The blob of all pixels whose value is at least `relativeThreshold` of the peak (0 takes every
 * positive pixel). Null when the plane holds no positive finite value.
 */
export function blobOf(values: ArrayLike<number>, width: number, height: number, relativeThreshold = 0): Blob | null {
  if (!Number.isInteger(width) || !Number.isInteger(height) || width < 1 || height < 1)
    throw new RangeError(`size must be positive integers, got ${width}x${height}`);
  if (values.length !== width * height)
    throw new RangeError(`plane ${width}x${height} needs ${width * height} values, got ${values.length}`);
  if (!(relativeThreshold >= 0 && relativeThreshold < 1))
    throw new RangeError(`relativeThreshold must be in [0, 1), got ${relativeThreshold}`);
  let peak = 0;
  for (let i = 0; i < values.length; i++) if (Number.isFinite(values[i]!) && values[i]! > peak) peak = values[i]!;
  if (!(peak > 0)) return null;
  const floor = peak * relativeThreshold;
  let w = 0;
  let sx = 0;
  let sy = 0;
  let n = 0;
  const take = (v: number) => Number.isFinite(v) && v > 0 && v >= floor;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const v = values[y * width + x]!;
      if (!take(v)) continue;
      w += v;
      sx += v * x;
      sy += v * y;
      n++;
    }
  }
  const cx = sx / w;
  const cy = sy / w;
  let xx = 0;
  let yy = 0;
  let xy = 0;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const v = values[y * width + x]!;
      if (!take(v)) continue;
      xx += v * (x - cx) ** 2;
      yy += v * (y - cy) ** 2;
      xy += v * (x - cx) * (y - cy);
    }
  }
  xx /= w;
  yy /= w;
  xy /= w;
  const mid = (xx + yy) / 2;
  const half = Math.sqrt(((xx - yy) / 2) ** 2 + xy * xy);
  const major = mid + half;
  const minor = Math.max(0, mid - half);
  return {
    x: cx,
    y: cy,
    weight: w,
    pixels: n,
    peak,
    xx,
    yy,
    xy,
    major,
    minor,
    axisRatio: major > 0 ? Math.sqrt(minor / major) : 1,
    angle: 0.5 * Math.atan2(2 * xy, xx - yy),
  };
}
