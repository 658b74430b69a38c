import type * as THREE from 'three/webgpu';
import { abs, dFdx, dFdy, exp, float, fwidth, max, mix, mx_noise_float, normalize, normalView, normalViewGeometry, positionLocal, positionView, positionViewDirection, positionWorld, pow, smoothstep, sqrt, uv, vec2, vec3, floor } from 'three/tsl';
import type { GraphOf } from './types.js';

/**
 * The shared cause graph of the identity plates:
 * stable coordinates -> structural fields -> identity weights -> causal modifiers
 * -> filtered microstructure -> derivative normal and specular AA -> PBR slot nodes.
 * Every slot reads the same fields; no channel samples its own noise.
 */

export type PlateGraph = GraphOf<'material-plate'>;
type N = THREE.Node<'float'>;
type V3 = THREE.Node<'vec3'>;
type Identity = PlateGraph['identities'][number];

/** Authored response bundles (linear colours, roughness ranges, metalness endpoints). */
export const BUNDLES = {
  walnut: { low: [0.12, 0.055, 0.025], high: [0.2, 0.1, 0.045], roughness: [0.5, 0.65], height: 1 },
  ebony: { low: [0.02, 0.016, 0.014], high: [0.045, 0.035, 0.03], roughness: [0.3, 0.4], height: 0.4 },
  'antique-gold': { metal: [0.95, 0.7, 0.32], tarnish: [0.12, 0.1, 0.07], roughness: [0.28, 0.65], height: 0.6 },
  lava: { crust: [0.03, 0.025, 0.022], roughness: [0.85, 0.4], height: 1.5, coolK: 900, hotK: 2200 },
} as const;

export const rgb = (c: readonly number[]): V3 => vec3(c[0]!, c[1]!, c[2]!);

/** Height bands: frequency (cycles per texture period) doubles and amplitude halves per band (Authored). */
const BAND_BASE_FREQUENCY = 2;
/** Cap on the slope variance moved into alpha (Authored clamp, seed: clamp and expose). */
const MAX_TRANSFERRED_VARIANCE = 0.18;
/** Fade a band between 0.25 and 0.5 cycles per pixel: gone at Nyquist. */
const bandWeight = (cyclesPerPixel: N, enabled: boolean): N => (enabled ? float(1).sub(smoothstep(0.25, 0.5, cyclesPerPixel)) : float(1));

/** Normal-incidence-aware Schlick Fresnel, used only by the known-mistake colour path. */
const schlick = (f0: number, cosTheta: N): N => float(f0).add(float(1 - f0).mul(pow(float(1).sub(cosTheta.clamp(0, 1)), 5)));

/**
 * Mikkelsen's surface-gradient normal from a height in world units, with the screen derivatives of
 * the view position left unnormalised so the slope is the height's real slope (three's bumpMap()
 * normalises them, which ties bump strength to pixel size). Derivatives run in uniform control flow.
 */
export function surfaceGradientNormal(heightWorld: N): V3 {
  const sigmaX = dFdx(positionView);
  const sigmaY = dFdy(positionView);
  const n = normalViewGeometry;
  const r1 = sigmaY.cross(n);
  const r2 = n.cross(sigmaX);
  const det = sigmaX.dot(r1);
  const grad = det.sign().mul(dFdx(heightWorld).mul(r1).add(dFdy(heightWorld).mul(r2)));
  return normalize(det.abs().mul(n).sub(grad)) as unknown as V3;
}

/**
 * Blackbody-style ramp: Planck radiance at 610/550/465 nm relative to 550 nm at `hotK`, so the
 * emission is in scene-linear HDR units scaled by `scale` (Authored) and rises steeply with T.
 */
export function blackbody(temperatureK: N, hotK: number, scale: number): V3 {
  const c2 = 1.4388e7; // second radiation constant, nm K
  const reference = Math.exp(c2 / (550 * hotK)) - 1;
  const band = (lambda: number) => float(((550 / lambda) ** 5) * reference).div(exp(float(c2 / lambda).div(temperatureK)).sub(1));
  return vec3(band(610), band(550), band(465)).mul(scale);
}

export interface PlateSlots {
  color: V3;
  metalness: N;
  roughnessBefore: N;
  roughnessAfter: N;
  normal: V3;
  emissive: V3 | null;
  moltenMask: N | null;
  /** Slope variance removed by band-limiting and moved into alpha (0 when nothing is removed). */
  transferredVariance: N;
  /** Cycles per pixel of the finest detail band: the footprint band-limiting is decided on. */
  footprint: N;
}

interface IdentityResponse {
  color: V3;
  roughness: N;
  metalness: N;
  heightWeight: number;
  emissive: V3 | null;
  molten: N | null;
}

export function plateSlots(graph: PlateGraph, heightScaleMeters: number): PlateSlots {
  const coordinates = { uv: uv().mul(2), object: positionLocal.xy, world: positionWorld.xy }[graph.projection];
  // Stable coordinates in texture periods: world units -> metres -> periods.
  const p = coordinates.mul(graph.metersPerWorldUnit / graph.textureScaleMeters);
  const fw = fwidth(p);
  const cyclesPerPixel = (fx: number, fy: number): N => max(fw.x.mul(fx), fw.y.mul(fy));
  const limit = graph.bandLimit;

  // Structural fields, band-limited to their projected footprint.
  const grain = mx_noise_float(p.mul(vec2(1, 4)));
  const rings = mix(float(0.5), smoothstep(0.35, 0.65, grain.mul(0.5).add(0.5)), bandWeight(cyclesPerPixel(1, 4), limit));
  const tarnishField = mx_noise_float(p.mul(0.6).add(7.1));
  const crackField = abs(mx_noise_float(p.mul(1.5).add(3.3)));

  const fwMask = (field: N, edge: number) => {
    const w = fwidth(field);
    return smoothstep(float(edge).sub(w), float(edge).add(w), field);
  };
  const roughnessOf = (r: N) => (graph.roughnessOverride === undefined ? r : float(graph.roughnessOverride));

  const response = (id: Identity): IdentityResponse => {
    switch (id) {
      case 'walnut':
      case 'ebony': {
        const b = BUNDLES[id];
        return { color: mix(rgb(b.low), rgb(b.high), rings), roughness: roughnessOf(mix(float(b.roughness[0]), float(b.roughness[1]), rings)), metalness: float(0), heightWeight: b.height, emissive: null, molten: null };
      }
      case 'antique-gold': {
        const b = BUNDLES[id];
        // Tarnish is a separate dielectric identity with its own mask, not fractional metalness.
        const tarnish = fwMask(tarnishField, 0.45);
        return {
          color: mix(rgb(b.metal), rgb(b.tarnish), tarnish),
          roughness: roughnessOf(mix(float(b.roughness[0]), float(b.roughness[1]), tarnish)),
          metalness: tarnish.oneMinus().mul(graph.goldMetalness),
          heightWeight: b.height,
          emissive: null,
          molten: null,
        };
      }
      case 'lava': {
        const b = BUNDLES.lava;
        const molten = fwMask(crackField, 0.12).oneMinus();
        const temperature = mix(float(b.coolK), float(b.hotK), molten);
        return {
          color: rgb(b.crust),
          roughness: roughnessOf(mix(float(b.roughness[0]), float(b.roughness[1]), molten)),
          metalness: float(0),
          heightWeight: b.height,
          // Emission only where the surface is molten.
          emissive: blackbody(temperature, b.hotK, graph.lavaEmission).mul(molten),
          molten,
        };
      }
    }
  };

  const ids = graph.identities;
  const a = response(ids[0]!);
  const b = ids[1] ? response(ids[1]) : null;
  const split = uv().x.sub(0.5);
  // Right half: identities[0]; left half: identities[1]; the boundary filtered over one footprint.
  const wA = b ? smoothstep(fwidth(split).negate(), fwidth(split), split) : float(1);
  const blend = <T extends N | V3>(x: T, y: T | undefined): T => (y === undefined ? x : (mix(y, x, wA) as T));

  let colour = blend(a.color, b?.color);
  const metalness = blend(a.metalness, b?.metalness);
  // Roughness mixes as alpha = r^2, then sqrt (seed: one GGX lobe for a subpixel mixture).
  const alphaBase = blend(a.roughness.mul(a.roughness), b ? b.roughness.mul(b.roughness) : undefined);
  const roughnessBefore = sqrt(alphaBase);
  const heightWeight = blend(float(a.heightWeight), b ? float(b.heightWeight) : undefined);
  const emit = (r: IdentityResponse) => r.emissive ?? vec3(0, 0, 0);
  const emissive = a.emissive || b?.emissive ? blend(emit(a), b ? emit(b) : undefined) : null;
  const moltenMask = a.molten || b?.molten ? blend(a.molten ?? float(0), b ? (b.molten ?? float(0)) : undefined) : null;

  // Filtered microstructure: one height drives the normal and the removed-slope variance.
  let heightMeters: N = float(0);
  let removed: N = float(0);
  for (let j = 0; j < graph.detailBands; j++) {
    const f = BAND_BASE_FREQUENCY * 2 ** j;
    const amplitude = heightScaleMeters * 0.5 ** j;
    const w = bandWeight(cyclesPerPixel(f, f), limit);
    heightMeters = heightMeters.add(mx_noise_float(p.mul(f).add(11.3 * j)).mul(w).mul(amplitude));
    // Seed, random-phase sinusoid: v_j = (2 pi A_j f_j)^2 / 2 * (1 - w_j^2), f_j in cycles per metre.
    const slope = 2 * Math.PI * amplitude * (f / graph.textureScaleMeters);
    removed = removed.add(float((slope * slope) / 2).mul(float(1).sub(w.mul(w))));
  }
  heightMeters = heightMeters.mul(heightWeight);
  const transferredVariance = removed.mul(heightWeight.mul(heightWeight)).mul(graph.aaCalibration).min(MAX_TRANSFERRED_VARIANCE);
  const normal = surfaceGradientNormal(heightMeters.div(graph.metersPerWorldUnit));

  let roughnessAfter: N;
  if (graph.specularAA === 'none') roughnessAfter = roughnessBefore;
  else {
    roughnessAfter = sqrt(alphaBase.add(transferredVariance)).min(1);
    if (graph.specularAA === 'geometric-again') {
      // Known mistake: r185's getRoughness() already adds this geometric-normal term.
      const dxy = max(abs(dFdx(normalViewGeometry)), abs(dFdy(normalViewGeometry)));
      roughnessAfter = roughnessAfter.add(max(max(dxy.x, dxy.y), dxy.z)).min(1);
    }
  }

  if (graph.colorFresnel === 'multiplied') {
    // Known mistake: a second Fresnel lobe multiplied into the colour slot.
    colour = colour.mul(schlick(0.04, normalView.dot(positionViewDirection)).add(1));
  }

  if (graph.stylize === 'palette') {
    // An identity transform: the palette applies to the identity's colour only; every other slot is the identity's own.
    const steps = graph.paletteLevels - 1;
    colour = floor(colour.mul(steps).add(0.5)).div(steps);
  }

  // The footprint diagnostic: cycles per pixel of the finest detail band (band-limiting fades it past 0.5).
  const footprint = cyclesPerPixel(BAND_BASE_FREQUENCY * 2 ** (graph.detailBands - 1), BAND_BASE_FREQUENCY * 2 ** (graph.detailBands - 1));

  return { color: colour, metalness, roughnessBefore, roughnessAfter, normal, emissive, moltenMask, transferredVariance, footprint };
}
