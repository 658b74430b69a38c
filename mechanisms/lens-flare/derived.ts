/**
 * Lens-flare geometry from the camera and source the page reports it built (filmic-lens-flare
 * reference): source projection, ghost centres on the optical axis, the field cosine and the
 * pupil axis ratio it implies. UV is top-origin; pixel coordinates put pixel centres on integers.
 */

import { smoothstep } from '../shared/shader-math.js';

export type V2 = [number, number];
export type V3 = [number, number, number];

const dot = (a: V3, b: V3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/**
 * Top-origin source UV by perspective division with the camera basis:
 * u = 0.5 + 0.5 * (s.right) / (z * aspect * tan(fov/2)), v = 0.5 - 0.5 * (s.up) / (z * tan(fov/2)),
 * z = s.forward (a zero z is nudged to +-1e-9; behind the camera the point mirrors).
 */
export function projectSource(sun: V3, right: V3, up: V3, forward: V3, aspect: number, fovRad: number): V2 {
  if (!(aspect > 0) || !(fovRad > 0 && fovRad < Math.PI))
    throw new RangeError(`aspect must be > 0 and fov in (0, pi), got ${aspect}, ${fovRad}`);
  const t = Math.tan(fovRad / 2);
  const z = dot(sun, forward);
  const zs = Math.abs(z) < 1e-9 ? (z < 0 ? -1e-9 : 1e-9) : z;
  return [0.5 + (0.5 * dot(sun, right)) / (zs * aspect * t), 0.5 - (0.5 * dot(sun, up)) / (zs * t)];
}

/** Source coordinates bounded to [-2, 3] on each axis (after visibility is evaluated). */
export const boundSource = (s: V2): V2 => [Math.min(3, Math.max(-2, s[0])), Math.min(3, Math.max(-2, s[1]))];

/** ghostCenter(t) = mix(sourceUV, (0.5, 0.5), t). */
export function ghostCentre(source: V2, t: number): V2 {
  return [source[0] + (0.5 - source[0]) * t, source[1] + (0.5 - source[1]) * t];
}

/**
 * An image ghost warps the plate radially by k about the centre (sampled at
 * centre + (uv - centre) / k), so the highlight lands at centre + (source - centre) * k,
 * i.e. at ghostCenter(1 - k).
 */
export function imageGhostT(k: number): number {
  if (k === 0 || !Number.isFinite(k)) throw new RangeError(`warp scale must be finite and non-zero, got ${k}`);
  return 1 - k;
}

/** UV (top-origin) to pixel coordinates with pixel centres on integers. */
export const uvToPixel = (uv: V2, width: number, height: number): V2 => [uv[0] * width - 0.5, uv[1] * height - 0.5];

/** Perpendicular distance from p to the infinite line through a and b (|p - a| when a = b). */
export function distanceToLine(p: V2, a: V2, b: V2): number {
  const dx = b[0] - a[0];
  const dy = b[1] - a[1];
  const len = Math.hypot(dx, dy);
  if (len === 0) return Math.hypot(p[0] - a[0], p[1] - a[1]);
  return Math.abs((p[0] - a[0]) * dy - (p[1] - a[1]) * dx) / len;
}

/** fieldCos = clamp(dot(sunDirection, viewForward), 0, 1). */
export const fieldCos = (sun: V3, forward: V3) => Math.min(1, Math.max(0, dot(sun, forward) / Math.hypot(...sun) / Math.hypot(...forward)));

/** Pupil minor/major axis ratio: radialRadius / tangentRadius = max(fieldCos, 0.34). */
export const pupilAxisRatio = (cosine: number) => Math.max(cosine, 0.34);

/** hot = smoothstep(low, high, L) * (clamp(L / scale, 0, cap) + offset) (seedValues.hot-response order). */
export const hotOf = (L: number, [low, high, scale, cap, offset]: readonly number[]) =>
  smoothstep(low!, high!, L) * (Math.min(Math.max(L / scale!, 0), cap!) + offset!);

/** Distance of a UV point beyond the [0, 1] frame (0 inside). */
export const beyondFrame = (uv: V2) => Math.max(-uv[0], uv[0] - 1, -uv[1], uv[1] - 1, 0);

/** Aspect-correct sensor coordinates of a top-origin UV: ((u - 0.5) aspect, v - 0.5). */
export const sensorOf = (uv: V2, aspect: number): V2 => [(uv[0] - 0.5) * aspect, uv[1] - 0.5];

/** Source visibility: smoothstep(facingLow, facingHigh, cos) * clamp(1 - beyond / fade, 0, 1). */
export const visibilityOf = (cosine: number, source: V2, facingLow: number, facingHigh: number, fade: number) =>
  smoothstep(facingLow, facingHigh, cosine) * Math.min(Math.max(1 - beyondFrame(source) / fade, 0), 1);

/** Elliptical distance in the radial/tangential basis of `axis`: 1 on the ellipse of those radii. */
export function ellipseDistanceOf(d: V2, axis: V2, radialRadius: number, tangentRadius: number): number {
  const radial = d[0] * axis[0] + d[1] * axis[1];
  const tangent = -d[0] * axis[1] + d[1] * axis[0];
  return Math.hypot(radial / radialRadius, tangent / tangentRadius);
}

/** One ray pair of the source star: its angle (degrees, both signs when `mirrored`) and Gaussian falloffs. */
export interface StarPair {
  angleDeg: number;
  mirrored: boolean;
  cross: number;
  along: number;
}

/** Star response at sensor offset d: gain * sum over rays of exp(-cross across^2) exp(-along |along|). */
export function starOf(d: V2, pairs: readonly StarPair[], gain: number): number {
  let sum = 0;
  for (const p of pairs)
    for (const deg of p.mirrored ? [p.angleDeg, -p.angleDeg] : [p.angleDeg]) {
      const a = (deg * Math.PI) / 180;
      const along = d[0] * Math.cos(a) + d[1] * Math.sin(a);
      const across = -d[0] * Math.sin(a) + d[1] * Math.cos(a);
      sum += Math.exp(-p.cross * across * across) * Math.exp(-p.along * Math.abs(along));
    }
  return sum * gain;
}

/**
 * detectHdrSun (filmic-lens-flare reference): the pixel of maximum luminance, then the
 * luminance-weighted centroid of the pixels within max(minRadius px, floor(fraction * min(w, h)))
 * of it whose luminance exceeds `threshold` of the maximum. Pixel centres on integers, row 0 at the top.
 */
export function detectHdrSun(
  luma: ArrayLike<number>,
  width: number,
  height: number,
  minRadius: number,
  fraction: number,
  threshold: number,
): { x: number; y: number; radius: number; peak: number } | null {
  if (luma.length !== width * height) throw new RangeError(`plane ${width}x${height} needs ${width * height} values, got ${luma.length}`);
  let peak = -Infinity;
  let at = -1;
  for (let i = 0; i < luma.length; i++)
    if (Number.isFinite(luma[i]!) && luma[i]! > peak) {
      peak = luma[i]!;
      at = i;
    }
  if (at < 0 || !(peak > 0)) return null;
  const radius = Math.max(minRadius, Math.floor(fraction * Math.min(width, height)));
  const cx = at % width;
  const cy = Math.floor(at / width);
  let w = 0;
  let sx = 0;
  let sy = 0;
  for (let y = Math.max(0, cy - radius); y <= Math.min(height - 1, cy + radius); y++)
    for (let x = Math.max(0, cx - radius); x <= Math.min(width - 1, cx + radius); x++) {
      const l = luma[y * width + x]!;
      if ((x - cx) ** 2 + (y - cy) ** 2 > radius * radius || !(l > threshold * peak)) continue;
      w += l;
      sx += l * x;
      sy += l * y;
    }
  return { x: sx / w, y: sy / w, radius, peak };
}

/** Bilinear sample (clamp to edge) of channel c of a W x H plane at top-origin UV, as a texture unit filters it. */
export function bilinear(data: ArrayLike<number>, width: number, height: number, channels: number, c: number, uv: V2): number {
  const x = Math.min(Math.max(uv[0] * width - 0.5, 0), width - 1);
  const y = Math.min(Math.max(uv[1] * height - 0.5, 0), height - 1);
  const x0 = Math.floor(x);
  const y0 = Math.floor(y);
  const x1 = Math.min(x0 + 1, width - 1);
  const y1 = Math.min(y0 + 1, height - 1);
  const fx = x - x0;
  const fy = y - y0;
  const at = (px: number, py: number) => data[(py * width + px) * channels + c]!;
  return (at(x0, y0) * (1 - fx) + at(x1, y0) * fx) * (1 - fy) + (at(x0, y1) * (1 - fx) + at(x1, y1) * fx) * fy;
}

/** Stephen Hill's RRT + ODT fit of the ACES reference rendering transform, per channel. */
const rrtAndOdtFit = (v: number) => (v * (v + 0.0245786) - 0.000090537) / (v * (0.983729 * v + 0.432951) + 0.238081);
const ACES_INPUT: readonly V3[] = [
  [0.59719, 0.35458, 0.04823],
  [0.076, 0.90834, 0.01566],
  [0.0284, 0.13383, 0.83777],
];
const ACES_OUTPUT: readonly V3[] = [
  [1.60475, -0.53108, -0.07367],
  [-0.10208, 1.10813, -0.00605],
  [-0.00327, -0.07276, 1.07602],
];

/**
 * ACES filmic tone mapping as three.js builds it (Hill's fit, ltc_blit.fs): c * exposure / 0.6,
 * sRGB to the RRT_SAT space, the fit, back to sRGB, clamped to [0, 1]. Row-major matrices.
 */
export function acesFilmic(rgb: V3, exposure: number): V3 {
  const c = rgb.map((v) => (v * exposure) / 0.6) as V3;
  const fitted = ACES_INPUT.map((row) => rrtAndOdtFit(dot(row, c))) as V3;
  return ACES_OUTPUT.map((row) => Math.min(1, Math.max(0, dot(row, fitted)))) as V3;
}
