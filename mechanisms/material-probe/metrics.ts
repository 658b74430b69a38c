import { and, erode, maskedMax, maskedMeanRgb, probeRatio } from '../../server/image/material-measures.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { BUILT_FACTS } from '../shared/facts.js';
import { fresnelF0 } from '../shared/formulas.js';
import { fact, interior, views } from '../shared/material-common.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { MATERIAL_PROBE_FACTS } from './facts.js';

const luma = ([r, g, b]: [number, number, number]) => 0.2126 * r + 0.7152 * g + 0.0722 * b;

/** Mean RGB of each view over the pixels every one of them covers, two pixels in from any edge. */
function sharedMeans(targets: DecodedTarget[]): { means: [number, number, number][]; pixels: number } {
  const first = targets[0]!;
  let mask = interior(first);
  for (const t of targets.slice(1)) mask = and(mask, interior(t));
  mask = erode(mask, first.width, first.height, 2);
  const pixels = mask.reduce((n, v) => n + v, 0);
  return { means: targets.map((t) => maskedMeanRgb(t, mask)), pixels };
}

/**
 * Fresnel and energy probes under uniform radiance 1. Each plate reflects F0*A + F90*B with A, B
 * shared at equal roughness and N.V, so reflectance = (L - L_black)/(L_white - L_black) per channel.
 */
export function materialProbeMetrics(inputs: MetricInputs, out: MetricSet): void {
  for (const [id, key] of [
    ['dielectric', BUILT_FACTS.dielectricProbeIor],
    ['water', MATERIAL_PROBE_FACTS.waterProbeIor],
  ] as const) {
    const ior = fact(inputs, key);
    if (ior === undefined) out.missing(`derived.f0.${id}`, `the page did not report ${key}`);
    else
      out.put(
        `derived.f0.${id}`,
        fresnelF0(ior),
        'reflectance',
        'Derived',
        `((n2 - 1)/(n2 + 1))^2 with the built ${id} probe's ior ${ior}`,
      );
  }
  const at = (prefix: string) => `${inputs.adapter}, ${prefix}`;
  const angle = fact(inputs, MATERIAL_PROBE_FACTS.viewAngleDeg) ?? 0;

  const measured = (name: string, view: string, black = 'f0-conductor-black', white = 'f0-conductor-white') => {
    const key = `materials.measured-f0.${name}`;
    const v = views(inputs, [view, black, white]);
    if (typeof v === 'string') return out.missing(key, v);
    const { means, pixels } = sharedMeans(v);
    const [l, b, w] = means.map(luma) as [number, number, number];
    out.put(
      key,
      probeRatio(l, b, w),
      'reflectance',
      'Measured',
      `(L_${name} - L_black) / (L_white - L_black), luminance over ${pixels} shared interior pixels of mirror-probe plates under uniform radiance at ${angle} deg from normal incidence, ${at('roughness as built')}`,
    );
  };
  measured('dielectric', 'f0-dielectric');
  measured('water', 'f0-water');
  measured('clearcoat', 'f0-clearcoat');

  // Clearcoat (fixed F0 0.04 in r185) used as a water film (F0 0.0204): the excess reflection.
  const film = (where: string, prefix: string) => {
    const key = `materials.water-film-mismatch.${where}`;
    const v = views(inputs, [`${prefix}clearcoat`, `${prefix}water`]);
    if (typeof v === 'string') return out.missing(key, v);
    const { means, pixels } = sharedMeans(v);
    const [cc, water] = means.map(luma) as [number, number];
    out.put(
      key,
      water > 0 ? (cc - water) / water : NaN,
      'relative radiance',
      'Measured',
      `(L_clearcoat - L_water) / L_water over ${pixels} shared pixels, ${where === 'grazing' ? `grazing view ${fact(inputs, MATERIAL_PROBE_FACTS.grazingViewDeg) ?? '?'} deg` : `${angle} deg`}: clearcoat-as-wetness overstates the film's reflection, ${inputs.adapter}`,
    );
  };
  film('normal', 'f0-');
  film('grazing', 'grazing-');

  conductorMetrics(inputs, out);
  furnaceMetrics(inputs, out);
}

/** A conductor at the probe roughness returns its base colour at normal incidence, per channel. */
function conductorMetrics(inputs: MetricInputs, out: MetricSet): void {
  const key = 'materials.conductor-base-colour-error';
  const authored = ['r', 'g', 'b'].map((c) => fact(inputs, `built.conductor-gold-${c}`));
  const v = views(inputs, ['conductor-gold', 'f0-conductor-black', 'f0-conductor-white']);
  if (typeof v === 'string') return out.missing(key, v);
  if (authored.some((x) => x === undefined)) return out.missing(key, 'the page did not report the gold bundle colour');
  const { means, pixels } = sharedMeans(v);
  const [gold, black, white] = means;
  const measured = [0, 1, 2].map((c) => probeRatio(gold![c]!, black![c]!, white![c]!));
  measured.forEach((m, c) =>
    out.put(
      `materials.conductor-gold.${'rgb'[c]}`,
      m,
      'reflectance',
      'Measured',
      `channel ${'rgb'[c]} of (L_gold - L_black)/(L_white - L_black) over ${pixels} pixels, ${inputs.adapter}`,
    ),
  );
  const error = Math.max(...measured.map((m, c) => Math.abs(m - authored[c]!)));
  out.put(
    key,
    error,
    'reflectance',
    'Measured',
    `max over RGB of |measured - authored| for the gold conductor bundle (authored ${authored.map((x) => x!.toFixed(3)).join(', ')}), ${inputs.adapter}`,
  );
}

/** White furnace: albedo-1 spheres under radiance 1 must never return more than 1. */
function furnaceMetrics(inputs: MetricInputs, out: MetricSet): void {
  const v = views(inputs, ['furnace']);
  const keys = ['materials.furnace-max-radiance', 'materials.furnace-pixels-above-incident', 'materials.furnace-mean-radiance'];
  if (typeof v === 'string') return keys.forEach((k) => out.missing(k, v));
  const t = v[0]!;
  const mask = interior(t);
  const m = maskedMax(t, mask, 1 + 2 ** -10);
  const mean = luma(maskedMeanRgb(t, mask));
  const src = `white furnace (albedo 1 dielectric and conductor spheres, uniform radiance 1, every N.V) over ${m.pixels} covered pixels, ${inputs.adapter}`;
  out.put(keys[0]!, m.maxChannel, 'radiance (incident = 1)', 'Measured', `max RGB, ${src}`);
  out.put(keys[1]!, m.above, 'pixels', 'Measured', `pixels with any channel above 1 + 2^-10 (one half-float step), ${src}`);
  out.put(keys[2]!, mean, 'radiance (incident = 1)', 'Measured', `mean luminance, ${src}`);
}
