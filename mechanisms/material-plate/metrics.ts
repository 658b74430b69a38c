import { fresnelF0 } from '../shared/formulas.js';
import { maskedMax, pairedChange, thresholdMask, unitLengthError } from '../../server/image/material-measures.js';
import { regionMean } from '../../server/image/readback.js';
import { unpackChannel, type DecodedTarget } from '../shared/decoded-target.js';
import { attachmentMetrics, interior, views } from '../shared/material-common.js';
import { primaryFacts, primaryView, type MetricInputs, type MetricSet } from '../shared/metric-set.js';
import { MATERIAL_PLATE_FACTS } from './facts.js';
import { BUILT_FACTS } from '../shared/facts.js';

/** The centre quarter of a target: away from plate edges, at normal incidence. */
function centre(width: number, height: number) {
  return { x: Math.floor(width / 4), y: Math.floor(height / 4), w: Math.max(1, Math.floor(width / 2)), h: Math.max(1, Math.floor(height / 2)) };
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
  else out.put('derived.dielectric-f0', fresnelF0(ior), 'reflectance', 'Derived', `((n2 - 1)/(n2 + 1))^2 with the built material's ior ${ior}`);

  const d = centreLuma(inputs, 'f0-dielectric');
  const black = centreLuma(inputs, 'f0-conductor-black');
  const white = centreLuma(inputs, 'f0-conductor-white');
  if (d === undefined || black === undefined || white === undefined) out.missing('materials.measured-f0', 'probe readbacks missing');
  else if (white - black <= 1e-6) out.missing('materials.measured-f0', `white and black conductor probes do not differ (${white} vs ${black}): no reflection to measure`);
  else {
    out.put('materials.measured-f0', (d - black) / (white - black), 'reflectance', 'Measured', `(L_dielectric - L_black) / (L_white - L_black), centre-quarter luminance of mirror plates at normal incidence under uniform radiance, ${inputs.adapter}`);
  }

  derivativeMetrics(inputs, out);
  stylizeMetrics(inputs, out);
  metalnessMetrics(inputs, out);
  normalMetrics(inputs, out, 'normal', 'materials');
  specularAAMetrics(inputs, out);
  emissionMetrics(inputs, out);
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
    out.put('materials.off-palette-fraction', covered ? off / covered : NaN, 'fraction of covered pixels', 'Measured', `base-colour readback pixels with a channel farther than 2e-3 from the ${g.paletteLevels}-level palette, over ${covered} covered pixels, ${inputs.adapter}`);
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
  out.put('materials.stylize-slot-change', change, 'slot value', 'Measured', `max |stylized - unstylized (${baseline})| over the metalness, roughness (before/after AA) and normal readbacks of the same plate, ${inputs.adapter}`);
}

/** Derivative normals and AA need uniform control flow: where the generated fragment WGSL puts them. */
function derivativeMetrics(inputs: MetricInputs, out: MetricSet): void {
  const facts = primaryFacts(inputs);
  const total = facts[MATERIAL_PLATE_FACTS.wgslFragmentDerivativeOps];
  const branched = facts[MATERIAL_PLATE_FACTS.wgslFragmentDerivativesInControlFlow];
  if (total === undefined || branched === undefined) {
    for (const k of ['materials.wgsl.derivative-ops', 'materials.wgsl.derivatives-in-control-flow']) out.missing(k, `the page read no fragment WGSL for arm ${inputs.primary} (a post pipeline draws it)`);
    return;
  }
  const src = `the fragment WGSL three generated for the plate material of arm ${inputs.primary}, read after its first render`;
  out.put('materials.wgsl.derivative-ops', total, 'call sites', 'Measured', `dpdx/dpdy/fwidth and implicit-derivative textureSample call sites in ${src}`);
  out.put('materials.wgsl.derivatives-in-control-flow', branched, 'call sites', 'Measured', `of those, the call sites inside an if/else/switch/loop body in ${src}`);
}

function metalnessMetrics(inputs: MetricInputs, out: MetricSet): void {
  const slots = primaryView(inputs, 'slots');
  if (!slots) {
    for (const k of ['materials.metalness-interior-mixture-fraction', 'materials.metalness-boundary-fraction']) out.missing(k, `readback of ${inputs.primary}.slots (metalness channel) missing`);
    return;
  }
  const m = unpackChannel(slots, 0, 'metalness');
  const { interior, boundary, covered } = classifyMetalness(m.data, m.width, m.height, m.channels);
  const src = `metalness property of the lit material (MRT channel view), pixels farther than 1e-3 from 0 and 1, ${inputs.adapter}`;
  out.put('materials.metalness-interior-mixture-fraction', covered ? interior / covered : NaN, 'fraction of covered pixels', 'Measured', `${src}, not on a filtered identity boundary`);
  out.put('materials.metalness-boundary-fraction', covered ? boundary / covered : NaN, 'fraction of covered pixels', 'Measured', `${src}, on a filtered identity boundary (3x3 range >= 0.25)`);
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
    out.put('materials.aa-control-max-change', c.maxAbsChange, 'roughness', 'Measured', `max |after - before| of the AA on a sphere with zero material height (geometric normal varies, material detail none) over ${c.pixels} covered pixels, ${inputs.adapter}`);
  }
}

/** Raw emission in scene-linear HDR: peak above 1, none outside the molten mask; the HDR frame unclipped. */
function emissionMetrics(inputs: MetricInputs, out: MetricSet): void {
  const v = views(inputs, ['emission', 'molten-mask', 'hdr']);
  if (typeof v === 'string') {
    if (inputs.manifest.graph.kind === 'material-plate' && inputs.manifest.graph.identities.includes('lava')) {
      for (const k of ['materials.emission-max-channel', 'materials.emission-outside-molten-max', 'materials.hdr-max-channel']) out.missing(k, v);
    }
    return;
  }
  const [emission, molten, hdr] = v as [DecodedTarget, DecodedTarget, DecodedTarget];
  const covered = interior(emission);
  const all = maskedMax(emission, covered);
  const outside = maskedMax(emission, thresholdMask(molten, 1e-3, true, covered));
  out.put('materials.emission-max-channel', all.maxChannel, 'scene-linear radiance', 'Measured', `max RGB of the emissive property read back linear (raw-emission MRT view) over ${all.pixels} pixels, ${inputs.adapter}`);
  out.put('materials.emission-outside-molten-max', outside.pixels ? outside.maxChannel : 0, 'scene-linear radiance', 'Measured', `max RGB emission over the ${outside.pixels} covered pixels whose molten mask is < 1e-3, ${inputs.adapter}`);
  const h = maskedMax(hdr, interior(hdr));
  out.put('materials.hdr-max-channel', h.maxChannel, 'scene-linear radiance', 'Measured', `max RGB of the linear HDR frame (before any output transform) over ${h.pixels} pixels, ${inputs.adapter}`);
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
