import { maskedMax, pairedChange, thresholdMask, unitLengthError } from '../../server/image/material-measures.js';
import { regionMean } from '../../server/image/readback.js';
import { type DecodedTarget, unpackChannel } from '../shared/decoded-target.js';
import { BUILT_FACTS } from '../shared/facts.js';
import { fresnelF0 } from '../shared/formulas.js';
import { attachmentMetrics, interior, views } from '../shared/material-common.js';
import {
  detailBands,
  halfSpacing,
  IDENTITY_HEIGHT_WEIGHT,
  lavaEmission,
  meanNormalVariance,
  transferredVariance,
  unitNormalFromXY,
} from '../shared/material-formulas.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView } from '../shared/metric-set.js';
import { bestQuadFit, boxVarianceAt, derivativeNormal, quadDerivatives } from '../shared/normal-derivatives.js';
import { bloomMetrics } from './bloom-metrics.js';
import { MATERIAL_PLATE_FACTS, NORMAL_MIP_LEVEL } from './facts.js';

/** The centre quarter of a target: away from plate edges, at normal incidence. */
function centre(width: number, height: number) {
  return {
    x: Math.floor(width / 4),
    y: Math.floor(height / 4),
    w: Math.max(1, Math.floor(width / 2)),
    h: Math.max(1, Math.floor(height / 2)),
  };
}

function centreLuma(inputs: MetricInputs, name: string): number | undefined {
  const t = primaryView(inputs, name);
  if (!t) return undefined;
  const rect = centre(t.width, t.height);
  const [r, g, b] = [0, 1, 2].map((c) => regionMean(t.data, t.width, t.channels, rect, c).mean);
  return 0.2126 * r! + 0.7152 * g! + 0.0722 * b!;
}

export function materialPlateMetrics(inputs: MetricInputs, out: MetricSet): void {
  const ior = primaryFacts(inputs)[BUILT_FACTS.dielectricProbeIor];
  if (ior === undefined) out.missing('derived.dielectric-f0', 'the page did not report the built probe ior');
  else
    out.put(
      'derived.dielectric-f0',
      fresnelF0(ior),
      'reflectance',
      'Derived',
      `((n2 - 1)/(n2 + 1))^2 with the built material's ior ${ior}`,
    );

  const d = centreLuma(inputs, 'f0-dielectric');
  const black = centreLuma(inputs, 'f0-conductor-black');
  const white = centreLuma(inputs, 'f0-conductor-white');
  if (d === undefined || black === undefined || white === undefined) out.missing('materials.measured-f0', 'probe readbacks missing');
  else if (white - black <= 1e-6)
    out.missing('materials.measured-f0', `white and black conductor probes do not differ (${white} vs ${black}): no reflection to measure`);
  else {
    out.put(
      'materials.measured-f0',
      (d - black) / (white - black),
      'reflectance',
      'Measured',
      `(L_dielectric - L_black) / (L_white - L_black), centre-quarter luminance of mirror plates at normal incidence under uniform radiance, ${inputs.adapter}`,
    );
  }

  derivativeMetrics(inputs, out);
  stylizeMetrics(inputs, out);
  metalnessMetrics(inputs, out);
  normalMetrics(inputs, out, 'normal', 'materials');
  derivativeNormalMetrics(inputs, out);
  boxVarianceMetrics(inputs, out);
  normalMipMetrics(inputs, out);
  heightEvaluationMetrics(inputs, out);
  specularAAMetrics(inputs, out);
  footprintAAMetrics(inputs, out);
  footprintNormalMetrics(inputs, out);
  emissionMetrics(inputs, out);
  bloomMetrics(inputs, out);
  attachmentMetrics(inputs, out);
}

/** A palette policy quantizes colour only: colours on the palette, every other slot identical to the unstylized arm. */
function stylizeMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-plate' || g.stylize === 'none') return;
  const colour = primaryView(inputs, 'colour');
  if (!colour) out.missing('materials.off-palette-fraction', `readback ${inputs.primary}.colour missing`);
  else {
    const steps = g.paletteLevels - 1;
    const mask = interior(colour);
    let off = 0;
    let covered = 0;
    for (let i = 0; i < mask.length; i++) {
      if (!mask[i]) continue;
      covered++;
      for (let c = 0; c < 3; c++) {
        const v = colour.data[i * colour.channels + c]!;
        // Half-float storage: a palette level k/steps is off by at most ~2^-11 relative.
        if (Math.abs(v - Math.round(v * steps) / steps) > 2e-3) {
          off++;
          break;
        }
      }
    }
    out.put(
      'materials.off-palette-fraction',
      covered ? off / covered : NaN,
      'fraction of covered pixels',
      'Measured',
      `base-colour readback pixels with a channel farther than 2e-3 from the ${g.paletteLevels}-level palette, over ${covered} covered pixels, ${inputs.adapter}`,
    );
  }
  const baseline = inputs.manifest.comparison?.baseline.name;
  if (!baseline) return;
  let change = 0;
  for (const view of ['slots', 'normal']) {
    const a = inputs.targets.get(`${baseline}.${view}`);
    const b = primaryView(inputs, view);
    if (!a || !b) return out.missing('materials.stylize-slot-change', `${view} readback of ${baseline} or ${inputs.primary} missing`);
    for (let i = 0; i < a.data.length; i++) if (i % 4 !== 3) change = Math.max(change, Math.abs(a.data[i]! - b.data[i]!));
  }
  out.put(
    'materials.stylize-slot-change',
    change,
    'slot value',
    'Measured',
    `max |stylized - unstylized (${baseline})| over the metalness, roughness (before/after AA) and normal readbacks of the same plate, ${inputs.adapter}`,
  );
}

/** Derivative normals and AA need uniform control flow: where the generated fragment WGSL puts them. */
function derivativeMetrics(inputs: MetricInputs, out: MetricSet): void {
  const facts = primaryFacts(inputs);
  const total = facts[MATERIAL_PLATE_FACTS.wgslFragmentDerivativeOps];
  const branched = facts[MATERIAL_PLATE_FACTS.wgslFragmentDerivativesInControlFlow];
  if (total === undefined || branched === undefined) {
    for (const k of ['materials.wgsl.derivative-ops', 'materials.wgsl.derivatives-in-control-flow'])
      out.missing(k, `the page read no fragment WGSL for arm ${inputs.primary} (a post pipeline draws it)`);
    return;
  }
  const src = `the fragment WGSL three generated for the plate material of arm ${inputs.primary}, read after its first render`;
  out.put(
    'materials.wgsl.derivative-ops',
    total,
    'call sites',
    'Measured',
    `dpdx/dpdy/fwidth and implicit-derivative textureSample call sites in ${src}`,
  );
  out.put(
    'materials.wgsl.derivatives-in-control-flow',
    branched,
    'call sites',
    'Measured',
    `of those, the call sites inside an if/else/switch/loop body in ${src}`,
  );
}

function metalnessMetrics(inputs: MetricInputs, out: MetricSet): void {
  const slots = primaryView(inputs, 'slots');
  if (!slots) {
    for (const k of ['materials.metalness-interior-mixture-fraction', 'materials.metalness-boundary-fraction'])
      out.missing(k, `readback of ${inputs.primary}.slots (metalness channel) missing`);
    return;
  }
  const m = unpackChannel(slots, 0, 'metalness');
  const { interior, boundary, covered } = classifyMetalness(m.data, m.width, m.height, m.channels);
  const src = `metalness property of the lit material (MRT channel view), pixels farther than 1e-3 from 0 and 1, ${inputs.adapter}`;
  out.put(
    'materials.metalness-interior-mixture-fraction',
    covered ? interior / covered : NaN,
    'fraction of covered pixels',
    'Measured',
    `${src}, not on a filtered identity boundary`,
  );
  out.put(
    'materials.metalness-boundary-fraction',
    covered ? boundary / covered : NaN,
    'fraction of covered pixels',
    'Measured',
    `${src}, on a filtered identity boundary (3x3 range >= 0.25)`,
  );
}

/** The structural noise field each identity reads (walnut and ebony share the grain), besides the height bands. */
const STRUCTURAL_FIELD = { walnut: 'grain', ebony: 'grain', 'antique-gold': 'tarnish', lava: 'crack' } as const;

/**
 * One height evaluation per band (the seed's derivative normal): the Perlin evaluations per
 * fragment of the plate's fragment WGSL (call sites times their constant loops and calls), less
 * the structural fields its identities read, per detail band. A finite-difference normal
 * evaluates each band three or five times; a count through a loop the WGSL does not bound is refused.
 */
function heightEvaluationMetrics(inputs: MetricInputs, out: MetricSet): void {
  const key = 'materials.wgsl.height-evaluations-per-band';
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-plate') return;
  const facts = primaryFacts(inputs);
  const calls = facts[MATERIAL_PLATE_FACTS.wgslFragmentNoiseCalls];
  if (calls === undefined) return out.missing(key, `the page read no fragment WGSL for arm ${inputs.primary} (a post pipeline draws it)`);
  const unbounded = facts[MATERIAL_PLATE_FACTS.wgslFragmentNoiseCallsUnbounded];
  if (unbounded === undefined)
    return out.missing(key, `the page did not say whether arm ${inputs.primary}'s noise calls sit in bounded loops`);
  if (unbounded > 0)
    return out.missing(
      key,
      `${unbounded} mx_perlin_noise_float call sites of arm ${inputs.primary} sit in a loop whose trip count the fragment WGSL does not fix: evaluations per fragment unknown`,
    );
  const structural = new Set(g.identities.map((id) => STRUCTURAL_FIELD[id])).size;
  out.put(
    key,
    (calls - structural) / g.detailBands,
    'evaluations per band',
    'Measured',
    `(${calls} mx_perlin_noise_float evaluations per fragment, call sites times their constant loops and calls, in the fragment WGSL three generated for arm ${inputs.primary} - ${structural} structural fields of ${g.identities.join(', ')}) / ${g.detailBands} detail bands`,
  );
}

/** Pixel size of the plate camera's view in world units (an orthographic 2 x 2 view). */
const PLATE_VIEW_WORLD = 2;

/**
 * The derivative normal against the seed's formula, per pixel of a plate at normal incidence: from
 * the height readback's quad differences, the Derived n = normalize(n_g - d_x h t - d_y h b) the
 * normal readback must hold (read with the quad derivative, fine or coarse, the adapter uses).
 */
function derivativeNormalMetrics(inputs: MetricInputs, out: MetricSet): void {
  const key = 'materials.derivative-normal-max-error';
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-plate') return;
  const v = views(inputs, ['height', 'normal']);
  if (typeof v === 'string') return out.missing(key, v);
  if (g.viewAngleDeg !== 0)
    return out.missing(key, 'the per-pixel derivative normal needs the plate at normal incidence (t, b on the screen axes)');
  const [h, n] = v as [DecodedTarget, DecodedTarget];
  const [px, py] = [PLATE_VIEW_WORLD / h.width, PLATE_VIEW_WORLD / h.height];
  // Whole quads one pixel inside the plate's edge.
  const fit = bestQuadFit(interior(h, 2), h.width, (i, x, y, mode) => {
    const derived = derivativeNormal(...quadDerivatives(h, x, y, 0, mode), px, py);
    return Math.max(...derived.map((d, c) => Math.abs(n.data[i * n.channels + c]! - d)));
  });
  out.put(
    key,
    fit.pixels ? fit.worst : NaN,
    'normal component',
    'Measured',
    `max component |normal readback - Derived normalize(n_g - d_x h t - d_y h b)| with d h from the height readback, over ${fit.pixels} pixels of the plate at normal incidence (${px} x ${py} world units per pixel), ${fit.note}, ${inputs.adapter}`,
  );
}

/**
 * The box statistic against the seed's formula, per pixel: from the full-detail normal readback's
 * quad differences, the Derived (|dNdx|^2 + |dNdy|^2) / 12 the box-statistic view must hold,
 * beyond half-float rounding (read with the quad derivative the adapter uses).
 */
function boxVarianceMetrics(inputs: MetricInputs, out: MetricSet): void {
  const key = 'materials.normal-box-variance-max-excess';
  if (inputs.manifest.graph.kind !== 'material-plate') return;
  const v = views(inputs, ['detail-normal', 'footprint']);
  if (typeof v === 'string') return out.missing(key, v);
  const [detail, fp] = v as [DecodedTarget, DecodedTarget];
  let largest = 0;
  const fit = bestQuadFit(interior(detail, 2), detail.width, (i, x, y, mode) => {
    const box = boxVarianceAt(detail, x, y, mode);
    largest = Math.max(largest, box.v);
    return Math.abs(fp.data[i * fp.channels + 2]! - box.v) - box.bound;
  });
  out.put(
    key,
    fit.pixels ? fit.worst : NaN,
    'vector variance',
    'Measured',
    `max of |box-statistic readback - Derived (|dNdx|^2 + |dNdy|^2) / 12| less its half-float rounding bound, dN from the full-detail normal readback (largest Derived ${largest.toPrecision(3)}), over ${fit.pixels} pixels, ${fit.note}, ${inputs.adapter}`,
  );
}

const MIP_KEYS = ['materials.normal-mip-mean-max-error', 'materials.normal-mip-variance-max-error'];

/**
 * The normal-mean texture against the seed, per pixel: its level-NORMAL_MIP_LEVEL texel read back
 * must be the unnormalized mean of the level-0 texels (the full-detail normal) read back under it,
 * on blocks the plate covers wholly, (the mip chain stores the
 * mean, its length intact), and the statistic read from it must be max(1 - dot(m, m), 0) of that m.
 */
function normalMipMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-plate' || !g.normalMips) return;
  const v = views(inputs, ['normal-mip-0', `normal-mip-${NORMAL_MIP_LEVEL}`, 'normal-mip-variance']);
  if (typeof v === 'string') return MIP_KEYS.forEach((k) => out.missing(k, v));
  const [base, coarse, stat] = v as [DecodedTarget, DecodedTarget, DecodedTarget];
  const block = 2 ** NORMAL_MIP_LEVEL;
  if (base.width % block || base.height % block)
    return MIP_KEYS.forEach((k) => out.missing(k, `a ${base.width}x${base.height} texture has no exact ${block}x${block} mip blocks`));
  const covered = interior(base);
  let meanError = 0;
  let varianceError = 0;
  let largest = 0;
  let blocks = 0;
  for (let by = 0; by < base.height; by += block)
    for (let bx = 0; bx < base.width; bx += block) {
      let whole = true;
      for (let y = by; y < by + block; y++) for (let x = bx; x < bx + block; x++) whole &&= covered[y * base.width + x] === 1;
      if (!whole) continue;
      const mean = [0, 0, 0];
      for (let y = by; y < by + block; y++)
        for (let x = bx; x < bx + block; x++)
          for (let c = 0; c < 3; c++) mean[c]! += base.data[(y * base.width + x) * base.channels + c]! / block ** 2;
      for (let y = by; y < by + block; y++)
        for (let x = bx; x < bx + block; x++) {
          const i = y * base.width + x;
          const m = [0, 1, 2].map((c) => coarse.data[i * coarse.channels + c]!);
          meanError = Math.max(meanError, ...m.map((mc, c) => Math.abs(mc - mean[c]!)));
          const derived = meanNormalVariance([m as [number, number, number]]);
          largest = Math.max(largest, derived);
          varianceError = Math.max(varianceError, Math.abs(stat.data[i * stat.channels]! - derived));
        }
      blocks++;
    }
  const src = `${blocks} level-${NORMAL_MIP_LEVEL} texels of the normal-mean texture wholly on the plate (each over ${block}x${block} level-0 texels), ${inputs.adapter}`;
  out.put(
    MIP_KEYS[0]!,
    blocks ? meanError : NaN,
    'normal component',
    'Measured',
    `max component |level-${NORMAL_MIP_LEVEL} readback - Derived mean of the level-0 texels read back under it|, over ${src}`,
  );
  out.put(
    MIP_KEYS[1]!,
    blocks ? varianceError : NaN,
    'vector variance',
    'Measured',
    `max |statistic readback - Derived max(1 - dot(m, m), 0)| with m the level-${NORMAL_MIP_LEVEL} readback (largest Derived ${largest.toPrecision(3)}), over ${src}`,
  );
}

/** Covered pixels of a normal view must be unit length (mean and max of | |n| - 1 |). */
export function normalMetrics(inputs: MetricInputs, out: MetricSet, view: string, prefix: string): void {
  const keys = [`${prefix}.normal-unit-length-mean-error`, `${prefix}.normal-unit-length-max-error`];
  const n = primaryView(inputs, view);
  if (!n) return keys.forEach((k) => out.missing(k, `normal view ${inputs.primary}.${view} missing`));
  const e = unitLengthError(n, interior(n));
  const src = `| |n| - 1 | of normalView read back from the lit material (MRT view ${view}) over ${e.pixels} covered pixels, ${inputs.adapter}`;
  out.put(keys[0]!, e.mean, 'length error', 'Measured', `mean ${src}`);
  out.put(keys[1]!, e.max, 'length error', 'Measured', `max ${src}`);
}

/** Roughness after AA >= before everywhere and <= 1; unchanged on the control with zero material detail. */
function specularAAMetrics(inputs: MetricInputs, out: MetricSet): void {
  // The page packs views: slots = (metalness, roughness before AA, after AA), aa-control = (before, after).
  const slots = primaryView(inputs, 'slots');
  const mainKeys = ['materials.aa-min-roughness-increase', 'materials.aa-max-roughness', 'materials.aa-mean-roughness-increase'];
  if (!slots) mainKeys.forEach((k) => out.missing(k, `readback of ${inputs.primary}.slots missing`));
  else {
    const [before, after] = [unpackChannel(slots, 1, 'roughness-before'), unpackChannel(slots, 2, 'roughness-after')];
    const c = pairedChange(before, after, interior(after));
    const src = `roughness slot after minus before specular AA, read back from the lit material over ${c.pixels} covered pixels, ${inputs.adapter}`;
    out.put(mainKeys[0]!, c.minIncrease, 'roughness', 'Measured', `min of ${src}`);
    out.put(mainKeys[1]!, c.maxAfter, 'roughness', 'Measured', `max roughness after AA over ${c.pixels} covered pixels, ${inputs.adapter}`);
    out.put(mainKeys[2]!, c.meanIncrease, 'roughness', 'Measured', `mean of ${src}`);
  }
  const control = primaryView(inputs, 'aa-control');
  if (!control) out.missing('materials.aa-control-max-change', `readback of ${inputs.primary}.aa-control missing`);
  else {
    const [before, after] = [unpackChannel(control, 0, 'aa-control-before'), unpackChannel(control, 1, 'aa-control-after')];
    const c = pairedChange(before, after, interior(after));
    out.put(
      'materials.aa-control-max-change',
      c.maxAbsChange,
      'roughness',
      'Measured',
      `max |after - before| of the AA on a sphere with zero material height (geometric normal varies, material detail none) over ${c.pixels} covered pixels, ${inputs.adapter}`,
    );
  }
}

const FOOTPRINT_METRICS = ['materials.band-variance-max-error', 'materials.aa-alpha-formula-max-error', 'materials.aa-widened-fraction'];
/** Pixels whose Derived transferred variance exceeds this must show a wider lobe (4e-3 moves roughness 0.95 by 4 half-float steps). */
const WIDENED_VARIANCE = 4e-3;

/**
 * Band-limiting and specular AA against the seed's formulas, per pixel, on a one-identity plate:
 * from the footprint readback (cycles per pixel of the finest band), the Derived slope variance
 * the bands' fade removes, v = sum_j (2 pi A_j f_j)^2 / 2 (1 - w_j^2) (Authored spectrum and
 * calibration); the variance view must hold it, and the lit roughness slot must be
 * alpha' = sqrt(alpha^2 + v) (alpha = roughness^2 before AA): widened where detail was removed,
 * and by that term alone (no box statistic on top, no band left unfaded).
 */
function footprintAAMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-plate') return;
  const v = views(inputs, ['footprint', 'slots']);
  if (typeof v === 'string') return FOOTPRINT_METRICS.forEach((k) => out.missing(k, v));
  if (g.identities.length !== 1)
    return FOOTPRINT_METRICS.forEach((k) => out.missing(k, 'the per-pixel formula needs a one-identity plate (one height weight)'));
  const [footprint, slots] = v as [DecodedTarget, DecodedTarget];
  const bands = detailBands(g.detailBands, g.heightScaleMeters, g.textureScaleMeters);
  const weight = IDENTITY_HEIGHT_WEIGHT[g.identities[0]!];
  const mask = interior(footprint, 1);
  let bandError = 0;
  let alphaError = 0;
  let varied = 0;
  let widened = 0;
  let pixels = 0;
  for (let i = 0; i < mask.length; i++) {
    if (!mask[i]) continue;
    const o = i * footprint.channels;
    // What the seed's band-limiting removes at this footprint, whatever the graph chose to do.
    const derived = transferredVariance(bands, footprint.data[o]!, weight, g.aaCalibration);
    const before = slots.data[i * slots.channels + 1]!;
    const after = slots.data[i * slots.channels + 2]!;
    bandError = Math.max(bandError, Math.abs(footprint.data[o + 1]! - derived));
    alphaError = Math.max(alphaError, Math.abs(after * after - Math.min(before * before + derived, 1)));
    if (derived > WIDENED_VARIANCE) {
      varied++;
      if (after > before) widened++;
    }
    pixels++;
  }
  const src = `${g.detailBands} bands (Authored spectrum, height weight ${weight}, calibration ${g.aaCalibration}) over ${pixels} covered pixels, ${inputs.adapter}`;
  out.put(
    FOOTPRINT_METRICS[0]!,
    pixels ? bandError : NaN,
    'slope variance',
    'Measured',
    `max |variance-view readback - Derived sum_j (2 pi A_j f_j)^2/2 (1 - w_j^2)| with w_j from the footprint readback, ${src}`,
  );
  out.put(
    FOOTPRINT_METRICS[1]!,
    pixels ? alphaError : NaN,
    'alpha',
    'Measured',
    `max |after-AA roughness^2 - min(before-AA roughness^2 + Derived v, 1)| of the lit roughness slot, ${src}`,
  );
  out.put(
    FOOTPRINT_METRICS[2]!,
    varied ? widened / varied : NaN,
    'fraction',
    'Measured',
    `of the ${varied} pixels whose Derived removed variance exceeds ${WIDENED_VARIANCE}, the share whose roughness after AA exceeds before, ${src}`,
  );
}

/**
 * The footprint normal statistic against the seed's formula, per pixel: from the four tap normals
 * read back (x, y; z = sqrt(1 - x^2 - y^2)), the Derived var = max(1 - dot(m, m), 0) of their
 * unnormalized mean m; the statistic view must hold it (a mean normalized first holds 0).
 */
function footprintNormalMetrics(inputs: MetricInputs, out: MetricSet): void {
  const key = 'materials.footprint-normal-variance-max-error';
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-plate' || g.identities.length !== 1) return;
  const v = views(inputs, ['footprint-normals-a', 'footprint-normals-b', 'footprint-normal-variance']);
  if (typeof v === 'string') return out.missing(key, v);
  const [a, b, stat] = v as [DecodedTarget, DecodedTarget, DecodedTarget];
  const mask = interior(stat, 1);
  let worst = 0;
  let largest = 0;
  let pixels = 0;
  for (let i = 0; i < mask.length; i++) {
    if (!mask[i]) continue;
    const [ai, bi, si] = [a, b, stat].map((t) => (c: number) => t.data[i * t.channels + c]!) as [
      (c: number) => number,
      (c: number) => number,
      (c: number) => number,
    ];
    const taps = [
      unitNormalFromXY(ai(0), ai(1)),
      unitNormalFromXY(ai(2), bi(0)),
      unitNormalFromXY(bi(1), bi(2)),
      unitNormalFromXY(si(0), si(1)),
    ];
    const derived = meanNormalVariance(taps);
    largest = Math.max(largest, derived);
    worst = Math.max(worst, Math.abs(si(2) - derived));
    pixels++;
  }
  out.put(
    key,
    pixels ? worst : NaN,
    'vector variance',
    'Measured',
    `max |statistic-view readback - Derived max(1 - dot(m, m), 0)|, m the mean of the four footprint tap normals read back, over ${pixels} covered pixels (largest Derived ${largest.toPrecision(3)}), ${inputs.adapter}`,
  );
}

/** Raw emission in scene-linear HDR: peak above 1, none outside the molten mask; the HDR frame unclipped. */
function emissionMetrics(inputs: MetricInputs, out: MetricSet): void {
  const v = views(inputs, ['emission', 'molten-mask', 'hdr']);
  if (typeof v === 'string') {
    if (inputs.manifest.graph.kind === 'material-plate' && inputs.manifest.graph.identities.includes('lava')) {
      for (const k of ['materials.emission-max-channel', 'materials.emission-outside-molten-max', 'materials.hdr-max-channel'])
        out.missing(k, v);
    }
    return;
  }
  const [emission, molten, hdr] = v as [DecodedTarget, DecodedTarget, DecodedTarget];
  const covered = interior(emission);
  const all = maskedMax(emission, covered);
  const outside = maskedMax(emission, thresholdMask(molten, 1e-3, true, covered));
  out.put(
    'materials.emission-max-channel',
    all.maxChannel,
    'scene-linear radiance',
    'Measured',
    `max RGB of the emissive property read back linear (raw-emission MRT view) over ${all.pixels} pixels, ${inputs.adapter}`,
  );
  out.put(
    'materials.emission-outside-molten-max',
    outside.pixels ? outside.maxChannel : 0,
    'scene-linear radiance',
    'Measured',
    `max RGB emission over the ${outside.pixels} covered pixels whose molten mask is < 1e-3, ${inputs.adapter}`,
  );
  const h = maskedMax(hdr, interior(hdr));
  out.put(
    'materials.hdr-max-channel',
    h.maxChannel,
    'scene-linear radiance',
    'Measured',
    `max RGB of the linear HDR frame (before any output transform) over ${h.pixels} pixels, ${inputs.adapter}`,
  );
  emissionRampMetrics(inputs, out, emission, molten);
}

/** Below this Derived radiance a channel's error is taken absolute, not relative (Authored floor, 1/1000 of an HDR unit). */
const RAMP_FLOOR = 1e-3;

/**
 * Emission against the blackbody ramp, per pixel of the lava half away from the identity split
 * (the plate fills the view at normal incidence; identities[0] is the right half): from the molten
 * mask readback m, the Derived emission scale * m * Planck RGB at T = mix(coolK, hotK, m) must be
 * what the emissive property holds: nothing outside the ramp (an occlusion, say) darkens or brightens it.
 */
function emissionRampMetrics(inputs: MetricInputs, out: MetricSet, emission: DecodedTarget, molten: DecodedTarget): void {
  const key = 'materials.emission-ramp-max-relative-error';
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-plate') return;
  const side = g.identities.indexOf('lava');
  if (g.viewAngleDeg !== 0) return out.missing(key, 'the per-pixel ramp needs the plate at normal incidence (its halves at known columns)');
  const covered = interior(emission);
  const { width, height } = emission;
  let worst = 0;
  let pixels = 0;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      // identities[0] covers uv.x > 0.5 (right), identities[1] the left; stay 3 px off the filtered split.
      const onLava = g.identities.length === 1 || (side === 0 ? x >= width / 2 + 3 : x < width / 2 - 3);
      const i = y * width + x;
      if (!onLava || !covered[i]) continue;
      // The mask is read back in half float: the ramp is steep in m, so hold the emission to the ramp over m's rounding interval.
      const m = molten.data[i * molten.channels]!;
      const r = halfSpacing(m) / 2;
      const [lo, hi] = [lavaEmission(Math.max(m - r, 0), g.lavaEmission), lavaEmission(Math.min(m + r, 1), g.lavaEmission)];
      for (let c = 0; c < 3; c++) {
        const e = emission.data[i * emission.channels + c]!;
        worst = Math.max(worst, Math.max(0, lo[c]! - e, e - hi[c]!) / Math.max(hi[c]!, RAMP_FLOOR));
      }
      pixels++;
    }
  }
  out.put(
    key,
    pixels ? worst : NaN,
    'relative radiance',
    'Measured',
    `max per channel distance of the emissive readback outside the Derived scale m Planck(T(m)) over the half-float rounding interval of m (the molten-mask readback), relative to max(Derived, ${RAMP_FLOOR}), over ${pixels} lava pixels, ${inputs.adapter}`,
  );
}

/**
 * A fractional metalness pixel is a filtered boundary when its 3x3 neighbourhood spans the
 * transition; a broad mixture (e.g. 0.78 everywhere) has flat neighbours and counts as interior.
 */
export function classifyMetalness(data: Float32Array, width: number, height: number, channels: number) {
  const at = (x: number, y: number) => data[(y * width + x) * channels]!;
  let interior = 0;
  let boundary = 0;
  let covered = 0;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const v = at(x, y);
      if (!Number.isFinite(v)) continue;
      covered++;
      // Half-float resolution near 1 is 2^-11; anything further from an endpoint is a mixture.
      if (Math.min(Math.abs(v), Math.abs(1 - v)) <= 1e-3) continue;
      let lo = v;
      let hi = v;
      for (let dy = -1; dy <= 1; dy++) {
        for (let dx = -1; dx <= 1; dx++) {
          const nx = x + dx;
          const ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          const n = at(nx, ny);
          if (Number.isFinite(n)) {
            lo = Math.min(lo, n);
            hi = Math.max(hi, n);
          }
        }
      }
      if (hi - lo >= 0.25) boundary++;
      else interior++;
    }
  }
  return { interior, boundary, covered };
}
