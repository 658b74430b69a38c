import { abs, cos, dot, Fn, float, floor, fract, If, int, Loop, length, max, min, mix, pow, sin, step, vec2, vec3 } from 'three/tsl';
import type * as THREE from 'three/webgpu';
import type { GraphOf } from '../../shared/page/types.js';

/**
 * The one emitting field both aurora materials (perspective screen and 32x16 equirect probe)
 * read: the seed's slab, observer, curtain density and step-length-weighted accumulation.
 */

type F = THREE.Node<'float'>;
type V2 = THREE.Node<'vec2'>;
type V3 = THREE.Node<'vec3'>;

/** The seed's calibrated constants (volumetric-aurora-curtains reference). */
export const AURORA = {
  lower: [-250, 50, -500],
  upper: [250, 125, 500],
  floor: 50,
  depth: 75,
  /** The observer anchor, advanced this far along each ray before intersection. */
  observer: [0, 10, 0],
  originAdvance: 10,
  seed: 19.6,
  radianceMultiplier: 0.05,
  animationSpeed: 0.65,
  jitterFraction: 0.25,
  lowerColour: [0x59 / 255, 1, 0x03 / 255],
  upperColour: [0, 0xaa / 255, 1],
} as const;

/** The known 'widened footprint' mistake: the box grown until it is effectively unbounded. */
export const WIDENED_SCALE = 40;

export type Footprint = GraphOf<'aurora-slab'>['footprint'];
export type Accumulation = GraphOf<'aurora-slab'>['accumulation'];
export type StartJitter = GraphOf<'aurora-slab'>['startJitter'];

/** The slab bounds a footprint choice builds (XZ widened for the mistake, height unchanged). */
export function slabBounds(footprint: Footprint): { lower: [number, number, number]; upper: [number, number, number] } {
  if (footprint === 'misoriented')
    return {
      lower: [AURORA.lower[2], AURORA.lower[1], AURORA.lower[0]],
      upper: [AURORA.upper[2], AURORA.upper[1], AURORA.upper[0]],
    };
  const k = footprint === 'widened' ? WIDENED_SCALE : 1;
  return {
    lower: [AURORA.lower[0] * k, AURORA.lower[1], AURORA.lower[2] * k],
    upper: [AURORA.upper[0] * k, AURORA.upper[1], AURORA.upper[2] * k],
  };
}

const hash3 = (p: V3) => fract(sin(dot(p, vec3(127.1, 311.7, 74.7))).mul(43758.5453));
const hash1 = (x: F) => fract(sin(x.mul(91.3458)).mul(47453.5453));
/**
 * The density diagnostic's world point for pixel (x, y) of a W x H view: x spans the slab's X,
 * y its Z, and the height cycles through 8 levels of the slab's depth (derived.ts has the same map).
 */
export const densityProbePoint = (pixel: V2, size: V2): V3 => {
  const level = pixel.x.add(pixel.y).mod(8).add(0.5).div(8);
  return vec3(
    pixel.x
      .add(0.5)
      .div(size.x)
      .mul(AURORA.upper[0] - AURORA.lower[0])
      .add(AURORA.lower[0]),
    level.mul(AURORA.depth).add(AURORA.floor),
    pixel.y
      .add(0.5)
      .div(size.y)
      .mul(AURORA.upper[2] - AURORA.lower[2])
      .add(AURORA.lower[2]),
  );
};

export const hash2 = (p: V2) => fract(sin(dot(p, vec2(12.9898, 78.233))).mul(43758.5453));

/** Trilinearly interpolated value noise. */
const valueNoise = Fn(([p]: [V3]) => {
  const i = floor(p);
  const f = fract(p);
  const u = f.mul(f).mul(f.mul(-2).add(3));
  const corner = (x: number, y: number, z: number) => hash3(i.add(vec3(x, y, z)));
  const x00 = mix(corner(0, 0, 0), corner(1, 0, 0), u.x);
  const x10 = mix(corner(0, 1, 0), corner(1, 1, 0), u.x);
  const x01 = mix(corner(0, 0, 1), corner(1, 0, 1), u.x);
  const x11 = mix(corner(0, 1, 1), corner(1, 1, 1), u.x);
  return mix(mix(x00, x10, u.y), mix(x01, x11, u.y), u.z);
});

const lineNoise = Fn(([x]: [F]) => {
  const i = floor(x);
  const f = fract(x);
  return mix(hash1(i), hash1(i.add(1)), f.mul(f).mul(f.mul(-2).add(3)));
});

/** The curtain field's terms at one point, every intermediate the density is built from (diagnostics read them). */
export interface CurtainTerms {
  /** The warped coordinate q after every offset. */
  q: V3;
  /** lineNoise(0.1 * p.z + 2 * timeFlow), the q.x warp's noise. */
  warpNoise: F;
  /** valueNoise(q * f) for f = 1, 2, 4. */
  octaves: [F, F, F];
  base: F;
  /** The two lineNoise terms of shape.y, summed. */
  shapeNoise: F;
  density: F;
}

/** Warped curtain density at world point p (seed equations, exact constants), with its terms. */
export function curtainTerms(p: V3, timeFlow: F): CurtainTerms {
  const h = p.y.sub(AURORA.floor).div(AURORA.depth);
  const q = vec3(p.x, timeFlow.mul(2), p.z.mul(0.225).add(timeFlow.mul(0.5)))
    .mul(0.04)
    .toVar();
  q.x.addAssign(AURORA.seed * 17.3);
  q.z.addAssign(AURORA.seed * 29.1);
  q.x.addAssign(h.mul(0.3).add(cos(p.z.mul(0.005)).mul(5.5)));
  const warpNoise = lineNoise(p.z.mul(0.1).add(timeFlow.mul(2)));
  q.x.addAssign(warpNoise.mul(0.02));
  const octaves: [F, F, F] = [valueNoise(q), valueNoise(q.mul(2)), valueNoise(q.mul(4))];
  const base = octaves[0].oneMinus().mul(1).add(octaves[1].oneMinus().mul(0.5)).add(octaves[2].oneMinus().mul(0.25)).div(1.75);
  const shape = vec3(base, p.y.sub(AURORA.floor), base)
    .mul(vec3(1, 0.006, 1))
    .toVar();
  shape.y.addAssign(0.48);
  const shapeNoise = lineNoise(timeFlow.add(q.z)).add(lineNoise(timeFlow.mul(-2).add(q.z)));
  shape.y.addAssign(lineNoise(timeFlow.add(q.z)).mul(0.015));
  shape.y.addAssign(lineNoise(timeFlow.mul(-2).add(q.z)).mul(0.015));
  const density = max(0, pow(float(0.55).div(max(length(shape), 1e-7)), 12).mul(cos(q.x.mul(0.13))));
  return { q, warpNoise, octaves, base, shapeNoise, density };
}

const curtainDensity = Fn(([p, timeFlow]: [V3, F]) => curtainTerms(p, timeFlow).density);

/** Ray origin: the observer anchor advanced along the ray (seed limit: parameterise both together). */
export const rayOrigin = (observerHeight: F, dir: V3) =>
  vec3(AURORA.observer[0], observerHeight, AURORA.observer[2]).add(dir.mul(AURORA.originAdvance));

/**
 * Slab interval along a ray: x = entry (0.0001 when the ray starts inside), y = exit, z = 1 when
 * the interval is accepted (entry > 0 and entry < exit). Slab-method box intersection.
 */
export const slabInterval = (origin: V3, dir: V3, footprint: Footprint) => {
  const { lower, upper } = slabBounds(footprint);
  const signs = step(0, dir).mul(2).sub(1);
  const inv = vec3(1).div(signs.mul(max(abs(dir), 1e-8)));
  const t0 = vec3(...lower)
    .sub(origin)
    .mul(inv);
  const t1 = vec3(...upper)
    .sub(origin)
    .mul(inv);
  const tNear = min(t0, t1);
  const tFar = max(t0, t1);
  const entryRaw = max(max(tNear.x, tNear.y), tNear.z);
  const exit = min(min(tFar.x, tFar.y), tFar.z);
  const entry = entryRaw.lessThanEqual(0).select(float(0.0001), entryRaw);
  const hit = entry.lessThan(exit).and(entry.greaterThan(0)).select(float(1), float(0));
  return vec3(entry, exit, hit);
};

export interface MarchOptions {
  steps: THREE.Node<'int'>;
  /** In [0, 1): the first sample advances jitter * jitterFraction of one uniform step. */
  jitter: F;
  fieldTime: F;
  intensity: F;
  observerHeight: F;
  footprint: Footprint;
  accumulation: Accumulation;
  /** `quarter-step` (the seed) or `none`, the known mistake that removes the start jitter. */
  startJitter?: StartJitter;
  /** Diagnostic: density 1 throughout the slab, so the sum shows the accumulation's own weights (no extinction, no elevation gate). */
  unitDensity?: boolean;
}

/** One ray's march: the emission and every quantity of its schedule (the diagnostics read them). */
export interface March {
  emission: V3;
  /** Accumulated radiance before the 0.05 * intensity multiplier. */
  radiance: V3;
  entry: F;
  exit: F;
  /** 1 when the slab interval is accepted. */
  accepted: F;
  stepLength: F;
  /** Ray distance of the first and of the last sample taken, and how many were taken. */
  first: F;
  last: F;
  count: F;
}

/**
 * Linear HDR aurora emission along one ray: uniform steps over the slab interval, the first one
 * jittered by at most a quarter step, density * colour * stepLength summed without extinction,
 * times 0.05 * intensity. 'unweighted' is the known mistake that drops stepLength.
 */
export function march(dir: V3, o: MarchOptions): March {
  const origin = rayOrigin(o.observerHeight, dir);
  const interval = slabInterval(origin, dir, o.footprint);
  const sum = vec3(0).toVar();
  const first = float(0).toVar();
  const last = float(0).toVar();
  const count = float(0).toVar();
  const stepLength = interval.y.sub(interval.x).div(float(o.steps));
  If(interval.z.greaterThan(0.5), () => {
    const advance = o.startJitter === 'none' ? float(0) : stepLength.mul(o.jitter).mul(AURORA.jitterFraction);
    const t = interval.x.add(advance).toVar();
    first.assign(t);
    const timeFlow = o.fieldTime.mul(AURORA.animationSpeed);
    const weight = o.accumulation === 'unweighted' ? float(1) : stepLength;
    Loop({ start: int(0), end: o.steps }, () => {
      const p = origin.add(dir.mul(t));
      const tint = mix(vec3(...AURORA.lowerColour), vec3(...AURORA.upperColour), p.y.sub(AURORA.floor).div(AURORA.depth).clamp(0, 1));
      const density = o.unitDensity ? float(1) : curtainDensity(p, timeFlow);
      sum.addAssign(tint.mul(density).mul(weight));
      last.assign(t);
      count.addAssign(1);
      t.addAssign(stepLength);
    });
  });
  return {
    emission: sum.mul(o.intensity).mul(AURORA.radianceMultiplier),
    radiance: sum,
    entry: interval.x,
    exit: interval.y,
    accepted: interval.z,
    stepLength,
    first,
    last,
    count,
  };
}
