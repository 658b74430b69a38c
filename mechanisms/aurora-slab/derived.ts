/**
 * Aurora ray geometry, recomputed in Node from the camera and slab the page reports it built:
 * the raster camera ray, the observer-anchored origin, the analytic slab interval and the probe's
 * equirect directions (volumetric-aurora-curtains reference).
 */

export type Vec3 = [number, number, number];

export interface RasterCamera {
  /** Row-major 3x3 world basis (columns: right, up, back). */
  basis: number[][];
  fovRad: number;
  width: number;
  height: number;
}

const norm = (v: Vec3): Vec3 => {
  const l = Math.hypot(v[0], v[1], v[2]);
  if (!(l > 0)) throw new RangeError('zero-length direction');
  return [v[0] / l, v[1] / l, v[2] / l];
};

/**
 * The screen material's ray through pixel (px, py), row 0 at the top, sampled at the pixel
 * centre: screen = fragCoord - 0.5*resolution (y up), focal = 0.5*height / tan(fov/2),
 * ray = normalize(basis * (screen.x, screen.y, -focal)).
 */
export function rasterRay(cam: RasterCamera, px: number, py: number): Vec3 {
  if (!(cam.width >= 1 && cam.height >= 1)) throw new RangeError('camera needs a positive size');
  if (!(cam.fovRad > 0 && cam.fovRad < Math.PI)) throw new RangeError(`fov must be in (0, pi), got ${cam.fovRad}`);
  const sx = px + 0.5 - cam.width / 2;
  const sy = cam.height / 2 - (py + 0.5);
  const focal = cam.height / 2 / Math.tan(cam.fovRad / 2);
  const b = cam.basis;
  const local: Vec3 = [sx, sy, -focal];
  return norm([0, 1, 2].map((r) => b[r]![0]! * local[0] + b[r]![1]! * local[1] + b[r]![2]! * local[2]) as Vec3);
}

/** origin = observer + advance * dir (the seed's fixed anchor advanced along the ray). */
export function rayOrigin(observer: Vec3, dir: Vec3, advance: number): Vec3 {
  return [observer[0] + dir[0] * advance, observer[1] + dir[1] * advance, observer[2] + dir[2] * advance];
}

export interface SlabInterval {
  entry: number;
  exit: number;
  hit: boolean;
}

/**
 * Slab-method box intersection. A ray that begins inside enters at 0.0001; intervals whose entry
 * is non-positive or not less than the exit are rejected. Axis-parallel rays use the limit
 * (an infinite parameter unless the origin lies between the planes).
 */
export function slabInterval(origin: Vec3, dir: Vec3, lower: Vec3, upper: Vec3): SlabInterval {
  let near = -Infinity;
  let far = Infinity;
  for (let a = 0; a < 3; a++) {
    if (dir[a] === 0) {
      if (origin[a]! < lower[a]! || origin[a]! > upper[a]!) return { entry: Infinity, exit: -Infinity, hit: false };
      continue;
    }
    const t0 = (lower[a]! - origin[a]!) / dir[a]!;
    const t1 = (upper[a]! - origin[a]!) / dir[a]!;
    near = Math.max(near, Math.min(t0, t1));
    far = Math.min(far, Math.max(t0, t1));
  }
  const entry = near <= 0 ? 0.0001 : near;
  return { entry, exit: far, hit: entry > 0 && entry < far };
}

/**
 * The probe's direction for texel (x, y), row 0 at the top, at a sub-texel offset:
 * u = (x + 0.5 + ox)/W, v = 1 - (y + 0.5 + oy)/H, azimuth = 2*pi*u, elevation = max(v, 0)*span,
 * direction = (cos el cos az, sin el, cos el sin az).
 */
export function probeDirection(x: number, y: number, width: number, height: number, span: number, offset: [number, number] = [0, 0]): Vec3 {
  const u = (x + 0.5 + offset[0]) / width;
  const v = 1 - (y + 0.5 + offset[1]) / height;
  const az = u * 2 * Math.PI;
  const el = Math.max(v, 0) * span;
  return [Math.cos(el) * Math.cos(az), Math.sin(el), Math.cos(el) * Math.sin(az)];
}

/** Elevation of a direction above the horizontal plane, in degrees. */
export function elevationDeg(dir: Vec3): number {
  return (Math.asin(Math.max(-1, Math.min(1, dir[1] / Math.hypot(dir[0], dir[1], dir[2])))) * 180) / Math.PI;
}
