/**
 * Reentry shell and wake references (procedural-vfx seed, procedural-vfx-system reference),
 * evaluated from the seed's numbers the manifest states, never from the page's constants.
 */

import { smoothstep } from '../shared/shader-math.js';

export type V3 = [number, number, number];

const dot = (a: V3, b: V3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const sub = (a: V3, b: V3, k = 1): V3 => [a[0] - b[0] * k, a[1] - b[1] * k, a[2] - b[2] * k];
const length = (a: V3) => Math.hypot(a[0], a[1], a[2]);
export const normalize = (a: V3): V3 => {
  const l = length(a);
  if (!(l > 0)) throw new RangeError('cannot normalise a zero vector');
  return [a[0] / l, a[1] / l, a[2] / l];
};
const cross = (a: V3, b: V3): V3 => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];

/** The mechanism's band in [0, 1] (two incommensurate sines); the seed fixes its frequencies and mix, not its shape. */
export const band = (u: number) => 0.5 + 0.25 * Math.sin(2 * Math.PI * u) + 0.25 * Math.sin(2 * Math.PI * 1.618 * u + 1.3);

/** facing = saturate(dot(normalWorld, -fall)); mask = smoothstep(low, high, facing). */
export function facingMask(normal: V3, fall: V3, low: number, high: number): number {
  return smoothstep(low, high, Math.min(Math.max(-dot(normalize(normal), fall), 0), 1));
}

export interface ShellNoiseConstants {
  coarseFrequency: number;
  fineFrequency: number;
  coarseMix: number;
  fineMix: number;
  filamentExponent: number;
  timeSpeed: number;
  flowSpeed: number;
}

/** Coarse and fine world-space bands moving along the fall direction; filament = fine^exponent; noise = coarse * mix + filament * mix. */
export function shellNoise(
  p: V3,
  fall: V3,
  time: number,
  externalFlow: number,
  c: ShellNoiseConstants,
): { coarse: number; fine: number; noise: number } {
  const flow = time * c.timeSpeed + externalFlow * c.flowSpeed;
  const along = dot(p, fall);
  const coarse = band(along * c.coarseFrequency - flow);
  const fine = band(along * c.fineFrequency - flow);
  return { coarse, fine, noise: coarse * c.coarseMix + fine ** c.filamentExponent * c.fineMix };
}

export interface WakeProfile {
  profileLength: number;
  profileRadius: number;
  trailLength: number;
  expansion: number;
}

/**
 * Vertex (i, j) of an R x L capsule-profile tube in the wake frame: t = j / L, theta = 2 pi i / R,
 * z = -trailLength t, radial spread 1 + t^1.24 expansion, axial spread 1 + 0.1 t, turbulence
 * 1 + sin(3.3 theta + 8.7 t) 0.1 t, on a stadium profile whose caps are centred at +-(length / 2 - radius).
 */
export function wakeVertex(w: WakeProfile, i: number, j: number, R: number, L: number): V3 {
  const t = j / L;
  const theta = (2 * Math.PI * i) / R;
  const turbulence = 1 + Math.sin(theta * 3.3 + t * 8.7) * 0.1 * t;
  const radius = w.profileRadius * (1 + t ** 1.24 * w.expansion);
  const straight = Math.max(w.profileLength / 2 - w.profileRadius, 0) * (1 + 0.1 * t);
  const cap = Math.cos(theta) >= 0 ? straight : -straight;
  return [(cap + radius * Math.cos(theta)) * turbulence, radius * Math.sin(theta) * turbulence, -w.trailLength * t];
}

/**
 * forward = fall, up = local up projected off it (local right when |projection| < eps), right = up x forward.
 */
export function wakeFrame(fall: V3, eps = 1e-3): { right: V3; up: V3; forward: V3 } {
  const forward = normalize(fall);
  let up = sub([0, 1, 0], forward, forward[1]);
  if (length(up) < eps) up = sub([1, 0, 0], forward, forward[0]);
  up = normalize(up);
  return { right: cross(up, forward), up, forward };
}

/** Support value h(d) = max over the ellipsoid of p . d = |diag(radii) d| (d unit). */
export const ellipsoidSupport = (radii: V3, d: V3) => Math.hypot(radii[0] * d[0], radii[1] * d[1], radii[2] * d[2]);

/**
 * Worst relative shortfall of the best vertex of a sphere tessellated at `widthSegments` x
 * `heightSegments` against the smooth support value: the nearest vertex is at most half a cell
 * diagonal away in angle, and h scales by its cosine (the ellipsoid is the sphere under a linear map).
 */
export const tessellatedSupportShortfall = (widthSegments: number, heightSegments: number) =>
  1 - Math.cos(Math.hypot(Math.PI / widthSegments, Math.PI / (2 * heightSegments)));

/** The seed's colour hierarchy as channel orders of each term's mean colour; returns the terms that break theirs. */
export function hierarchyViolations(mean: Record<'core' | 'envelope' | 'sheath' | 'shock', V3>): string[] {
  const [cr, cg, cb] = mean.core;
  const [er, eg, eb] = mean.envelope;
  const [sr, sg, sb] = mean.sheath;
  const [kr, kg, kb] = mean.shock;
  const rules: [string, boolean][] = [
    // hot core orange -> near white: red >= green >= blue
    ['core', cr >= cg && cg >= cb && cr > cb],
    // ion envelope magenta -> violet: green the weakest
    ['envelope', eg < er && eg < eb],
    // outer sheath violet -> cyan: blue the strongest
    ['sheath', sb >= sr && sb >= sg],
    // shock white -> blue: blue >= green >= red
    ['shock', kb >= kg && kg >= kr],
  ];
  return rules.filter(([, ok]) => !ok).map(([t]) => t);
}
