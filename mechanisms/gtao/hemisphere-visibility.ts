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

/** Does the ray o + t d hit the box for some 0 < t <= tMax? (Kay-Kajiya slab test.) */
export function rayHitsBox(o: readonly number[], d: readonly number[], box: Aabb, tMax: number): boolean {
  let near = 0;
  let far = tMax;
  for (let a = 0; a < 3; a++) {
    const inv = 1 / d[a]!;
    let t0 = (box.min[a]! - o[a]!) * inv;
    let t1 = (box.max[a]! - o[a]!) * inv;
    if (t0 > t1) [t0, t1] = [t1, t0];
    // NaN (a zero direction component on a slab face) keeps the interval unchanged.
    if (t0 > near) near = t0;
    if (t1 < far) far = t1;
    if (near > far) return false;
  }
  return true;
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
 * `radius` (the AO radius bounds what counts as an occluder, as GTAO's horizon search does).
 */
export function floorVisibility(p: readonly [number, number, number], boxes: Aabb[], radius: number, directions: Float64Array): number {
  let open = 0;
  const n = directions.length / 3;
  const d = [0, 0, 0];
  for (let k = 0; k < n; k++) {
    d[0] = directions[3 * k]!;
    d[1] = directions[3 * k + 1]!;
    d[2] = directions[3 * k + 2]!;
    if (!boxes.some((b) => rayHitsBox(p, d, b, radius))) open++;
  }
  return open / n;
}
