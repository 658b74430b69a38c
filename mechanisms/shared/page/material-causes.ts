import {
  abs,
  array,
  dFdx,
  dFdy,
  exp,
  Fn,
  float,
  floor,
  fwidth,
  Loop,
  max,
  mix,
  mx_noise_float,
  normalize,
  normalView,
  normalViewGeometry,
  positionLocal,
  positionView,
  positionViewDirection,
  positionWorld,
  pow,
  smoothstep,
  sqrt,
  uniform,
  uv,
  vec2,
  vec3,
} from 'three/tsl';
import type * as THREE from 'three/webgpu';
import { DETAIL_BANDS, detailBands, IDENTITY_HEIGHT_WEIGHT, LAVA_RAMP, PLANCK_C2_NM_K } from '../material-formulas.js';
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
  walnut: { low: [0.12, 0.055, 0.025], high: [0.2, 0.1, 0.045], roughness: [0.5, 0.65], height: IDENTITY_HEIGHT_WEIGHT.walnut },
  ebony: { low: [0.02, 0.016, 0.014], high: [0.045, 0.035, 0.03], roughness: [0.3, 0.4], height: IDENTITY_HEIGHT_WEIGHT.ebony },
  'antique-gold': {
    metal: [0.95, 0.7, 0.32],
    tarnish: [0.12, 0.1, 0.07],
    roughness: [0.28, 0.65],
    height: IDENTITY_HEIGHT_WEIGHT['antique-gold'],
  },
  lava: {
    crust: [0.03, 0.025, 0.022],
    roughness: [0.85, 0.4],
    height: IDENTITY_HEIGHT_WEIGHT.lava,
    coolK: LAVA_RAMP.coolK,
    hotK: LAVA_RAMP.hotK,
  },
} as const;

export const rgb = (c: readonly number[]): V3 => vec3(c[0]!, c[1]!, c[2]!);

/** `vector[i] = value` for a vector variable and a loop counter (three's ArrayElementNode, untyped on vectors). */
export const assignComponent = (vector: THREE.Node, i: THREE.Node<'int'>, value: N): void => {
  (vector as unknown as { element(i: THREE.Node<'int'>): { assign(value: N): void } }).element(i).assign(value);
};

/** Fade a band to its mean as its footprint nears Nyquist (DETAIL_BANDS), unless band-limiting is off. */
const bandWeight = (cyclesPerPixel: N, enabled: boolean): N =>
  enabled ? float(1).sub(smoothstep(DETAIL_BANDS.fadeStart, DETAIL_BANDS.fadeEnd, cyclesPerPixel)) : float(1);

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
 * Blackbody-style ramp: Planck radiance at the ramp's three wavelengths relative to 550 nm at
 * `hotK` (planckRelative), so the emission is in scene-linear HDR units scaled by `scale`
 * (Authored) and rises steeply with T.
 */
export function blackbody(temperatureK: N, hotK: number, scale: number): V3 {
  const reference = Math.expm1(PLANCK_C2_NM_K / (550 * hotK));
  const band = (lambda: number) => float((550 / lambda) ** 5 * reference).div(exp(float(PLANCK_C2_NM_K / lambda).div(temperatureK)).sub(1));
  const [r, g, b] = LAVA_RAMP.wavelengthsNm;
  return vec3(band(r), band(g), band(b)).mul(scale);
}

export interface PlateSlots {
  color: V3;
  /** Environmental occlusion for the aoNode (ambient response only), or null when the graph applies none. */
  occlusion: N | null;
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
  /** Four unit full-detail tangent normals over the pixel footprint and the statistic of their mean. */
  footprintNormals: { taps: V3[]; variance: N };
  /** The one height (world units) the derivative normal is built from. */
  height: N;
  /** The unit full-detail tangent normal of every band, unfaded, at the pixel centre. */
  detailNormal: V3;
  /** The box statistic (|dNdx|^2 + |dNdy|^2) / 12 of the full-detail normal over one pixel. */
  normalBoxVariance: N;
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
  // Stable coordinates in texture periods: world units -> metres -> periods. Scales an extreme changes
  // are uniforms, not literals: arms that differ only in them share their shaders and pipelines.
  const p = coordinates.mul(uniform(graph.metersPerWorldUnit / graph.textureScaleMeters));
  const fw = fwidth(p);
  const cyclesPerPixel = (fx: number, fy: number): N => max(fw.x.mul(fx), fw.y.mul(fy));
  const limit = graph.bandLimit;

  // Structural fields, band-limited to their projected footprint.
  const grain = mx_noise_float(p.mul(vec2(1, 4)));
  const rings = mix(float(0.5), smoothstep(0.35, 0.65, grain.mul(0.5).add(0.5)), bandWeight(cyclesPerPixel(1, 4), limit));
  const tarnishField = mx_noise_float(p.mul(0.6).add(7.1));
  const crackField = abs(mx_noise_float(p.mul(1.5).add(3.3)));
  // Projected environmental occlusion of the crust's cavities (the aoNode when enabled): deep cracks see less sky.
  const cavityOcclusion = smoothstep(0, 0.3, crackField).mul(0.6).add(0.4);

  const fwMask = (field: N, edge: number) => {
    const w = fwidth(field);
    return smoothstep(float(edge).sub(w), float(edge).add(w), field);
  };
  const roughnessOf = (r: N) => (graph.roughnessOverride === undefined ? r : uniform(graph.roughnessOverride));

  const response = (id: Identity): IdentityResponse => {
    switch (id) {
      case 'walnut':
      case 'ebony': {
        const b = BUNDLES[id];
        return {
          color: mix(rgb(b.low), rgb(b.high), rings),
          roughness: roughnessOf(mix(float(b.roughness[0]), float(b.roughness[1]), rings)),
          metalness: float(0),
          heightWeight: b.height,
          emissive: null,
          molten: null,
        };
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
        // Emission only where the surface is molten.
        let emission = blackbody(temperature, b.hotK, graph.lavaEmission).mul(molten);
        // Known mistake `emission-too`: the projected environmental occlusion also darkens the emission.
        if (graph.environmentOcclusion === 'emission-too') emission = emission.mul(cavityOcclusion);
        const inColour = graph.emissionSlot === 'colour';
        return {
          // Known mistake `colour`: the emission in the colour slot, lit and bloomed, with no emissive property to debug.
          color: inColour ? rgb(b.crust).add(emission) : rgb(b.crust),
          roughness: roughnessOf(mix(float(b.roughness[0]), float(b.roughness[1]), molten)),
          metalness: float(0),
          heightWeight: b.height,
          emissive: inColour ? vec3(0, 0, 0) : emission,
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
  let removed: N = float(0);
  const bands = detailBands(graph.detailBands, heightScaleMeters, graph.textureScaleMeters);
  const weights = bands.map((band) => bandWeight(cyclesPerPixel(band.cyclesPerPeriod, band.cyclesPerPeriod), limit));
  /** Band j's phase offset in texture periods, so the bands' noise is not aligned. */
  const bandPhase = (j: number) => 11.3 * j;
  /** Band j's height in metres at texture coordinates q (periods), times its fade weight. */
  const bandHeight = (q: THREE.Node<'vec2'>, j: number): N =>
    mx_noise_float(q.mul(bands[j]!.cyclesPerPeriod).add(bandPhase(j)))
      .mul(weights[j]!)
      .mul(bands[j]!.amplitudeMeters);
  bands.forEach((band, j) => {
    // Seed, random-phase sinusoid: v_j = (2 pi A_j f_j)^2 / 2 * (1 - w_j^2), f_j in cycles per metre.
    const slope = 2 * Math.PI * band.amplitudeMeters * band.cyclesPerMeter;
    removed = removed.add(uniform((slope * slope) / 2).mul(float(1).sub(weights[j]!.mul(weights[j]!))));
  });
  /**
   * The unit tangent normal of the unfaded bands `js` at q, from forward differences in texture space (one height per tap).
   * One noise call in a loop over the three heights and the bands, not one inlined per height and band: SwiftShader's compile
   * time grows faster than the shader. q (and any screen derivative in it) is evaluated before the loops, in uniform control flow.
   */
  const detailNormal = (q: THREE.Node<'vec2'>, js: number[]): V3 => {
    const d = 1e-3;
    const steps = array([vec2(0, 0), vec2(d, 0), vec2(0, d)]);
    const cycles = array(js.map((j) => float(bands[j]!.cyclesPerPeriod)));
    const phases = array(js.map((j) => float(bandPhase(j))));
    const amplitudes = array(js.map((j) => float(bands[j]!.amplitudeMeters)));
    const toSlope = heightWeight.mul(uniform(-1 / (d * graph.textureScaleMeters)));
    return Fn(() => {
      const centre = q.toVar();
      const slopeScale = toSlope.toVar();
      const heights = vec3(0, 0, 0).toVar();
      Loop(3, ({ i: k }) => {
        // A variable before the band loop, whose own counter shadows k inside it.
        const at = centre.add(steps.element(k)).toVar();
        const sum = float(0).toVar();
        Loop(js.length, ({ i: j }) => {
          sum.addAssign(mx_noise_float(at.mul(cycles.element(j)).add(phases.element(j))).mul(amplitudes.element(j)));
        });
        assignComponent(heights, k, sum);
      });
      const slope = (h: N) => h.sub(heights.x).mul(slopeScale);
      return normalize(vec3(slope(heights.y), slope(heights.z), 1));
    })() as unknown as V3;
  };
  const heightMeters = bands.reduce<N>((h, _band, j) => h.add(bandHeight(p, j)), float(0)).mul(heightWeight);
  const transferredVariance = removed.mul(heightWeight.mul(heightWeight)).mul(graph.aaCalibration).min(DETAIL_BANDS.maxTransferredVariance);
  const height = heightMeters.div(uniform(graph.metersPerWorldUnit));
  const normal = surfaceGradientNormal(height);

  let roughnessAfter: N;
  if (graph.specularAA === 'none') roughnessAfter = roughnessBefore;
  else {
    roughnessAfter = sqrt(alphaBase.add(transferredVariance)).min(1);
    if (graph.specularAA === 'band-and-box') {
      // Known mistake: the one-pixel box statistic (|dNdx|^2 + |dNdy|^2) / 12 of the two finest bands' full-detail normal
      // added on top of the band term, which already moved that unresolved energy into alpha. The normal comes from forward
      // differences of the unfaded bands in texture space (a derivative of the screen-derivative normal is constant per quad).
      const box = boxVariance(detailNormal(p, bands.map((_b, j) => j).slice(-2)));
      roughnessAfter = sqrt(alphaBase.add(transferredVariance).add(box)).min(1);
    }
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
  const finest = bands[bands.length - 1]!.cyclesPerPeriod;
  const footprint = cyclesPerPixel(finest, finest);

  // Footprint normal statistic: four stratified taps of the full-detail normal over the pixel's parallelogram.
  const all = bands.map((_b, j) => j);
  const taps = [
    [-0.25, -0.25],
    [0.25, -0.25],
    [-0.25, 0.25],
    [0.25, 0.25],
  ].map(([ox, oy]) => detailNormal(p.add(dFdx(p).mul(ox!)).add(dFdy(p).mul(oy!)), all));
  // The box statistic of the full-detail normal: a normal built from screen derivatives is constant per quad, its box 0.
  const fullDetail = detailNormal(p, all);
  const normalBoxVariance = boxVariance(fullDetail);
  const mean = taps.reduce<V3>((s, t) => s.add(t), vec3(0, 0, 0)).div(taps.length);
  // Known mistake `normalized-mean`: the mean normalized before the statistic, so its length (the variance) is lost.
  const m = graph.normalStatistic === 'normalized-mean' ? (normalize(mean) as unknown as V3) : mean;
  const footprintNormals = { taps, variance: max(float(1).sub(m.dot(m)), 0) };

  const occlusion = graph.environmentOcclusion === 'none' ? null : cavityOcclusion;
  return {
    color: colour,
    occlusion,
    metalness,
    roughnessBefore,
    roughnessAfter,
    normal,
    emissive,
    moltenMask,
    transferredVariance,
    footprint,
    footprintNormals,
    height,
    detailNormal: fullDetail,
    normalBoxVariance,
  };
}

/** The seed's box estimate of a normal's variance over one pixel: (|dNdx|^2 + |dNdy|^2) / 12, a uniform over the pixel's span. */
const boxVariance = (n: V3): N =>
  dFdx(n)
    .dot(dFdx(n))
    .add(dFdy(n).dot(dFdy(n)))
    .div(12);
