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

/**
 * The density diagnostic's world point for pixel (x, y) of a W x H view (the page's
 * densityProbePoint): x spans the slab's X, y its Z, the height cycles through 8 levels of its depth.
 */
export function densityProbePoint(x: number, y: number, width: number, height: number, lower: Vec3, upper: Vec3): Vec3 {
  const level = (((x + y) % 8) + 0.5) / 8;
  return [
    ((x + 0.5) / width) * (upper[0] - lower[0]) + lower[0],
    level * (upper[1] - lower[1]) + lower[1],
    ((y + 0.5) / height) * (upper[2] - lower[2]) + lower[2],
  ];
}

/** The seed's warp constants, in the order a manifest states them (seedValues.curtain-warp). */
export interface WarpConstants {
  scale: number;
  timeY: number;
  zScale: number;
  timeZ: number;
  seed: number;
  seedX: number;
  seedZ: number;
  heightX: number;
  cosAmplitude: number;
  cosFrequency: number;
  noiseX: number;
}

/**
 * q = scale * (p.x, timeY*tf, zScale*p.z + timeZ*tf); q.xz += seed*(seedX, seedZ);
 * q.x += heightX*h + cosAmplitude*cos(cosFrequency*p.z) + noiseX*warpNoise, h = (p.y - floor)/depth.
 */
export function warpedCoordinate(p: Vec3, timeFlow: number, warpNoise: number, floor: number, depth: number, c: WarpConstants): Vec3 {
  const h = (p[1] - floor) / depth;
  return [
    c.scale * p[0] + c.seed * c.seedX + c.heightX * h + c.cosAmplitude * Math.cos(c.cosFrequency * p[2]) + c.noiseX * warpNoise,
    c.scale * c.timeY * timeFlow,
    c.scale * (c.zScale * p[2] + c.timeZ * timeFlow) + c.seed * c.seedZ,
  ];
}

/** base = sum w_i (1 - n_i) / sum w_i: each octave inverted before the weighted average. */
export function octaveBase(octaves: readonly number[], weights: readonly number[]): number {
  if (octaves.length !== weights.length || !octaves.length) throw new RangeError('one weight per octave');
  const total = weights.reduce((a, b) => a + b, 0);
  if (!(total > 0)) throw new RangeError('weights must sum to a positive value');
  return octaves.reduce((s, n, i) => s + weights[i]! * (1 - n), 0) / total;
}

/** The seed's filament constants (seedValues.curtain-filament). */
export interface FilamentConstants {
  heightScale: number;
  offset: number;
  noiseY: number;
  numerator: number;
  power: number;
  cosFrequency: number;
}

/**
 * shape = (base, (p.y - floor)*heightScale + offset + noiseY*shapeNoise, base);
 * envelope = (numerator / max(|shape|, 1e-7))^power; density = max(0, envelope*cos(cosFrequency*q.x)).
 */
export function filamentDensity(
  base: number,
  heightAboveFloor: number,
  shapeNoise: number,
  qx: number,
  c: FilamentConstants,
): { envelope: number; density: number } {
  const sy = heightAboveFloor * c.heightScale + c.offset + c.noiseY * shapeNoise;
  const envelope = (c.numerator / Math.max(Math.hypot(base, sy, base), 1e-7)) ** c.power;
  return { envelope, density: Math.max(0, envelope * Math.cos(c.cosFrequency * qx)) };
}

/** Least-squares fit of rgb by a*c0 + b*c1; the residual's length over |rgb| and the coefficients. */
export function twoColourFit(rgb: Vec3, c0: Vec3, c1: Vec3): { a: number; b: number; residual: number } {
  const d = (u: Vec3, v: Vec3) => u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  const g00 = d(c0, c0);
  const g01 = d(c0, c1);
  const g11 = d(c1, c1);
  const det = g00 * g11 - g01 * g01;
  if (!(Math.abs(det) > 1e-12)) throw new RangeError('the two colours are parallel');
  const r0 = d(rgb, c0);
  const r1 = d(rgb, c1);
  const a = (r0 * g11 - r1 * g01) / det;
  const b = (r1 * g00 - r0 * g01) / det;
  const res: Vec3 = [rgb[0] - a * c0[0] - b * c1[0], rgb[1] - a * c0[1] - b * c1[1], rgb[2] - a * c0[2] - b * c1[2]];
  const n = Math.hypot(...rgb);
  return { a, b, residual: n > 0 ? Math.hypot(...res) / n : 0 };
}

/** Angle in radians between two directions. */
export function angleBetween(a: Vec3, b: Vec3): number {
  const c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (Math.hypot(...a) * Math.hypot(...b));
  return Math.acos(Math.max(-1, Math.min(1, c)));
}
