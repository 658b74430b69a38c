import type { DecodedTarget } from '../shared/decoded-target.js';
import { interior, views } from '../shared/material-common.js';
import { type MetricInputs, type MetricSet, primaryFacts } from '../shared/metric-set.js';
import { type BloomSettings, bloomNodeReference, type Rgb } from './bloom-reference.js';
import { MATERIAL_PLATE_FACTS } from './facts.js';

const lum = (d: ArrayLike<number>, o: number) => 0.2126 * d[o]! + 0.7152 * d[o + 1]! + 0.0722 * d[o + 2]!;

function rgb(t: DecodedTarget): Rgb {
  const data = new Float32Array(t.width * t.height * 3);
  for (let i = 0; i < t.width * t.height; i++) for (let c = 0; c < 3; c++) data[i * 3 + c] = t.data[i * t.channels + c]!;
  return { width: t.width, height: t.height, data };
}

/**
 * Glow through the BloomNode from the emissive term: what the pipeline added to the frame (HDR minus
 * the same scene rendered without it) against the glow the built BloomNode's settings give for the
 * emission readback; and a base colour that stays a reflectance (<= 1), so no glow is baked into it.
 */
export function bloomMetrics(inputs: MetricInputs, out: MetricSet): void {
  if (!inputs.manifest.features.includes('bloom')) return;
  const errorKey = 'materials.bloom-relative-error';
  const colourKey = 'materials.base-colour-max-channel';
  const v = views(inputs, ['hdr', 'unbloomed', 'emission', 'colour']);
  if (typeof v === 'string') {
    out.missing(errorKey, v);
    out.missing(colourKey, v);
    return;
  }
  const [hdr, unbloomed, emission, colour] = v as [DecodedTarget, DecodedTarget, DecodedTarget, DecodedTarget];
  const facts = primaryFacts(inputs);
  const f = MATERIAL_PLATE_FACTS;
  const keys = [f.bloomStrength, f.bloomRadius, f.bloomThreshold, f.bloomSmoothWidth, f.bloomResolutionScale];
  const [strength, radius, threshold, smoothWidth, resolutionScale] = keys.map((k) => facts[k]);
  if ([strength, radius, threshold, smoothWidth, resolutionScale].some((x) => x === undefined))
    out.missing(errorKey, 'the page did not report the built BloomNode settings');
  else {
    const settings = { strength, radius, threshold, smoothWidth, resolutionScale } as BloomSettings;
    const derived = bloomNodeReference(rgb(emission), settings);
    let diff = 0;
    let derivedSum = 0;
    let measuredSum = 0;
    for (let i = 0; i < hdr.width * hdr.height; i++) {
      const m = lum(hdr.data, i * hdr.channels) - lum(unbloomed.data, i * unbloomed.channels);
      const d = lum(derived.data, i * 3);
      diff += Math.abs(m - d);
      derivedSum += d;
      measuredSum += Math.abs(m);
    }
    const scale = Math.max(derivedSum, measuredSum);
    if (scale <= 0) out.missing(errorKey, 'neither the emission nor the frame carries any glow to compare');
    else
      out.put(
        errorKey,
        diff / scale,
        'relative luminance',
        'Measured',
        `sum |Y(HDR - unbloomed) - Y(Derived glow)| / max(sum Y(Derived glow), sum |Y(HDR - unbloomed)|) over ${hdr.width}x${hdr.height} pixels; Derived glow: BloomNode's high pass, five blurred mips and composite recomputed from the emission readback with the built node's strength ${strength}, radius ${radius}, threshold ${threshold}, resolution scale ${resolutionScale} (Measured glow sum ${measuredSum.toPrecision(4)}, Derived ${derivedSum.toPrecision(4)}), ${inputs.adapter}`,
      );
  }
  const covered = interior(colour);
  let max = 0;
  let pixels = 0;
  for (let i = 0; i < colour.width * colour.height; i++) {
    if (!covered[i]) continue;
    pixels++;
    for (let c = 0; c < 3; c++) max = Math.max(max, colour.data[i * colour.channels + c]!);
  }
  out.put(
    colourKey,
    pixels ? max : NaN,
    'reflectance',
    'Measured',
    `max RGB of the base-colour slot read back over ${pixels} covered pixels, ${inputs.adapter}`,
  );
}
