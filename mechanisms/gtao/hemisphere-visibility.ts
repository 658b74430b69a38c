import type { SceneBox } from './probe-views.js';

/** An axis-aligned box as its min and max corners. */
export interface Aabb {
  min: [number, number, number];
  max: [number, number, number];
}

/** A scene box (centre, size) scaled by `k` about the origin: the presented box at sRender = k. */
export function presentedBox(b: SceneBox, k: number): Aabb {
  const lo = (i: number) => (b.center[i]! - b.size[i]! / 2) * k;
  const hi = (i: number) => (b.center[i]! + b.size[i]! / 2) * k;
  return { min: [lo(0), lo(1), lo(2)], max: [hi(0), hi(1), hi(2)] };
}

/**
 * Kay-Kajiya slab test of the ray t * d (t in (0, tMax]) against the box whose corners, relative to
 * the ray's origin, are `rel[at..at+2]` and `rel[at+3..at+5]`; the direction comes as its
 * componentwise inverse, so a caller casting many rays divides once per direction.
 */
function slabsHit(rel: Float64Array, at: number, ix: number, iy: number, iz: number, tMax: number): boolean {
  const range = { near: 0, far: tMax };
  return (
    narrow(range, rel[at]! * ix, rel[at + 3]! * ix) &&
    narrow(range, rel[at + 1]! * iy, rel[at + 4]! * iy) &&
    narrow(range, rel[at + 2]! * iz, rel[at + 5]! * iz)
  );
}

/**
 * Narrow [near, far] to one axis's slab between t0 and t1 (either order); false once it is empty.
 * NaN (a zero direction component on a slab face) keeps the interval unchanged.
 */
function narrow(range: { near: number; far: number }, t0: number, t1: number): boolean {
  // biome-ignore lint/complexity/useMathMinMax: NaN must pass through as the bound it replaces
  const lo = t0 > t1 ? t1 : t0;
  // biome-ignore lint/complexity/useMathMinMax: as above
  const hi = t0 > t1 ? t0 : t1;
  if (lo > range.near) range.near = lo;
  if (hi < range.far) range.far = hi;
  return range.near <= range.far;
}

/** The boxes' corners relative to `o`, six numbers per box (min then max). */
function relativeCorners(o: readonly number[], boxes: Aabb[]): Float64Array {
  const rel = new Float64Array(boxes.length * 6);
  boxes.forEach((b, j) => {
    for (let a = 0; a < 3; a++) {
      rel[6 * j + a] = b.min[a]! - o[a]!;
      rel[6 * j + 3 + a] = b.max[a]! - o[a]!;
    }
  });
  return rel;
}

/** Does the ray o + t d hit the box for some 0 < t <= tMax? */
export function rayHitsBox(o: readonly number[], d: readonly number[], box: Aabb, tMax: number): boolean {
  return slabsHit(relativeCorners(o, [box]), 0, 1 / d[0]!, 1 / d[1]!, 1 / d[2]!, tMax);
}

/**
 * The directions of an n x n stratified cosine-weighted hemisphere around +y: the cell centres of
 * the unit square mapped by Malley's method (a uniform disk point lifted to the hemisphere; PBRT
 * 4th ed. 13.6.3), so the mean of V over them estimates (1/pi) * integral of V (n . w) dw.
 */
export function cosineDirections(n: number): Float64Array {
  const out = new Float64Array(n * n * 3);
  for (let i = 0; i < n; i++)
    for (let j = 0; j < n; j++) {
      const u1 = (i + 0.5) / n;
      const phi = (2 * Math.PI * (j + 0.5)) / n;
      const r = Math.sqrt(u1);
      const o = (i * n + j) * 3;
      out[o] = r * Math.cos(phi);
      out[o + 1] = Math.sqrt(1 - u1);
      out[o + 2] = r * Math.sin(phi);
    }
  return out;
}

/**
 * The seed's ground-truth ambient visibility A(p) = (1/pi) * integral over the hemisphere of
 * V(p, w) (n . w) dw at a point of the floor (normal +y), V = 0 where a ray meets a box within
 * `radius` (the AO radius bounds what counts as an occluder, as GTAO's horizon search does), over
 * directions given as their componentwise inverses (`cosineDirections(n).map((v) => 1 / v)`).
 */
export function floorVisibility(
  p: readonly [number, number, number],
  boxes: Aabb[],
  radius: number,
  inverseDirections: Float64Array,
): number {
  const rel = relativeCorners(p, boxes);
  const n = inverseDirections.length / 3;
  let open = 0;
  for (let k = 0; k < n; k++) {
    const ix = inverseDirections[3 * k]!;
    const iy = inverseDirections[3 * k + 1]!;
    const iz = inverseDirections[3 * k + 2]!;
    let hit = false;
    for (let at = 0; at < rel.length && !hit; at += 6) hit = slabsHit(rel, at, ix, iy, iz, radius);
    if (!hit) open++;
  }
  return open / n;
}
