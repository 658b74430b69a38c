/**
 * Lens-flare geometry from the camera and source the page reports it built (filmic-lens-flare
 * reference): source projection, ghost centres on the optical axis, the field cosine and the
 * pupil axis ratio it implies. UV is top-origin; pixel coordinates put pixel centres on integers.
 */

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
