import { abs, clamp, dot, exp, float, fwidth, max, mix, smoothstep, sqrt, vec2, vec3 } from 'three/tsl';
import type * as THREE from 'three/webgpu';

/**
 * The filmic lens-flare contract (procedural-vfx seed, filmic-lens-flare reference): the emitter
 * gate, finite pupil families on the optical axis, image ghosts, spectral ring and source star.
 * Radii are in screen-height units and distances are measured in aspect-correct sensor space.
 */

type F = THREE.Node<'float'>;
type V2 = THREE.Node<'vec2'>;
type V3 = THREE.Node<'vec3'>;

/** One radial profile of a pupil: a filled disc, a thin ring or a soft halo, at a principal radius. */
export interface PupilLayer {
  kind: 'disc' | 'ring' | 'halo';
  radius: number;
  /** Authored relative weight inside the pupil (negative discs hollow it). */
  weight: number;
}

export interface PupilFamily {
  family: 'terminal' | 'cool' | 'warm' | 'micro' | 'haze';
  t: number;
  layers: PupilLayer[];
  /** Authored tint and energy relative to the extracted emitter. */
  colour: [number, number, number];
  gain: number;
}

const outerInnerHalo = (outer: number, inner: number, halo: number): PupilLayer[] => [
  { kind: 'disc', radius: outer, weight: 1 },
  { kind: 'disc', radius: inner, weight: -0.55 },
  { kind: 'halo', radius: halo, weight: 0.22 },
];

/** The seed's finite families: t values and principal radii exact; tints and gains authored. */
export const PUPILS: PupilFamily[] = [
  { family: 'terminal', t: 2.12, layers: outerInnerHalo(0.086, 0.052, 0.132), colour: [1.0, 0.62, 0.32], gain: 0.018 },
  { family: 'terminal', t: 2.28, layers: outerInnerHalo(0.102, 0.064, 0.154), colour: [1.0, 0.58, 0.3], gain: 0.014 },
  {
    family: 'cool',
    t: 1.84,
    layers: [
      { kind: 'disc', radius: 0.047, weight: 1 },
      { kind: 'ring', radius: 0.059, weight: 0.6 },
      { kind: 'halo', radius: 0.067, weight: 0.3 },
      { kind: 'halo', radius: 0.104, weight: 0.12 },
    ],
    colour: [0.45, 0.7, 1.0],
    gain: 0.02,
  },
  { family: 'warm', t: 1.62, layers: outerInnerHalo(0.058, 0.037, 0.094), colour: [1.0, 0.78, 0.45], gain: 0.022 },
  {
    family: 'warm',
    t: 1.48,
    layers: [
      { kind: 'disc', radius: 0.027, weight: 1 },
      { kind: 'halo', radius: 0.052, weight: 0.3 },
    ],
    colour: [1.0, 0.72, 0.4],
    gain: 0.03,
  },
  ...[0.0078, 0.0062, 0.0049, 0.0036, 0.0026].map(
    (r, i): PupilFamily => ({
      family: 'micro',
      t: [1.34, 1.23, 1.15, 1.08, 1.03][i]!,
      layers: [{ kind: 'disc', radius: r, weight: 1 }],
      colour: [0.92, 0.86, 0.8],
      gain: 0.06,
    }),
  ),
  // Residual haze: the seed gives positions only; the broad radii are authored.
  { family: 'haze', t: 2.34, layers: [{ kind: 'halo', radius: 0.16, weight: 1 }], colour: [0.8, 0.68, 0.55], gain: 0.006 },
  { family: 'haze', t: 2.18, layers: [{ kind: 'halo', radius: 0.13, weight: 1 }], colour: [0.78, 0.7, 0.6], gain: 0.006 },
];

/** The known 'sprite chain' mistake: more bead centres strung past the terminal family. */
export const EXTRA_BEADS: PupilFamily[] = [2.5, 2.7, 2.9, 3.1, 3.3, 3.5].map((t) => ({
  family: 'micro',
  t,
  layers: [{ kind: 'disc', radius: 0.006, weight: 1 }],
  colour: [0.92, 0.86, 0.8],
  gain: 0.06,
}));

/** Four plate-derived RGB ghosts: radial warp scales, per-channel dispersion and RGB weights (exact). */
export const IMAGE_GHOSTS = [
  { k: -1.05, dispersion: 0.01, weights: [0.09, 0.078, 0.082] },
  { k: -0.73, dispersion: 0.007, weights: [0.075, 0.068, 0.074] },
  { k: -0.5, dispersion: 0.0045, weights: [0.055, 0.052, 0.06] },
  { k: -0.31, dispersion: 0.003, weights: [0.038, 0.036, 0.043] },
] as const;

export const RING = {
  t: 1.62,
  radius: 0.056,
  spread: 0.0075,
  minBlue: 0.043,
  widths: [0.18, 0.168, 0.185],
  fade: [0.02, 0.18],
  gain: 0.05,
} as const;

/** Star: horizontal, vertical, diagonal +-45 and shallow +-20 degree pairs, falloffs exact, gain 0.34. */
export const STAR = [
  { anglesDeg: [0], cross: 56000, along: 11.5 },
  { anglesDeg: [90], cross: 78000, along: 18 },
  { anglesDeg: [45, -45], cross: 42000, along: 14 },
  { anglesDeg: [20, -20], cross: 36000, along: 22 },
] as const;
export const STAR_GAIN = 0.34;

/** Rec. 709 luminance. */
export const luma = (c: V3) => dot(c, vec3(0.2126, 0.7152, 0.0722));

/** Emitter extraction: gate = smoothstep(4, 18, L), hot = gate * (clamp(L/14, 0, 4) + 0.18). */
export const hot = (l: F) => smoothstep(4, 18, l).mul(clamp(l.div(14), 0, 4).add(0.18));

/** Sensor coordinates: top-origin UV to aspect-correct screen-height units about the centre. */
export const sensor = (uv: V2, aspect: F) => vec2(uv.x.sub(0.5).mul(aspect), uv.y.sub(0.5));

/** ghostCenter(t) = mix(sourceUV, (0.5, 0.5), t). */
export const ghostCentre = (source: V2, t: number) => mix(source, vec2(0.5, 0.5), t);

/** Elliptical distance in the radial/tangential field basis: 1 on the principal ellipse. */
export const ellipseDistance = (d: V2, axis: V2, radialRadius: F, tangentRadius: F) => {
  const radial = dot(d, axis);
  const tangent = dot(d, vec2(axis.y.negate(), axis.x));
  return sqrt(radial.div(radialRadius).pow(2).add(tangent.div(tangentRadius).pow(2)));
};

/** A layer's profile at elliptical distance e (1 on its radius); discs antialiased by footprint. */
export const layerProfile = (e: F, kind: PupilLayer['kind']): F => {
  if (kind === 'ring') return exp(e.sub(1).div(0.12).pow(2).negate());
  if (kind === 'halo') return exp(e.mul(e).mul(-2.5));
  const aa = max(fwidth(e), 1e-4);
  return float(1).sub(smoothstep(float(1).sub(aa), float(1).add(aa), e));
};

/** Star response at sensor offset d from the source. */
export const star = (d: V2) => {
  let sum: F = float(0);
  for (const pair of STAR) {
    for (const deg of pair.anglesDeg) {
      const a = (deg * Math.PI) / 180;
      const along = dot(d, vec2(Math.cos(a), Math.sin(a)));
      const across = dot(d, vec2(-Math.sin(a), Math.cos(a)));
      sum = sum.add(exp(across.mul(across).mul(-pair.cross)).mul(exp(abs(along).mul(-pair.along))));
    }
  }
  return sum.mul(STAR_GAIN);
};

/** Distance of a UV point beyond the [0, 1] frame (0 inside). */
export const beyondFrame = (uv: V2) => max(max(uv.x.negate(), uv.x.sub(1)), max(max(uv.y.negate(), uv.y.sub(1)), 0));

/** Radii and field split from the field cosine: radial = base * max(fieldCos, 0.34), tangent = base. */
export const radialScale = (fieldCos: F) => max(fieldCos, 0.34);
export const fieldSinOf = (fieldCos: F) => sqrt(max(float(0), float(1).sub(fieldCos.mul(fieldCos))));
