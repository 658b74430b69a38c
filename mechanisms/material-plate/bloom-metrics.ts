import type { DecodedTarget } from '../shared/decoded-target.js';
import { interior, views } from '../shared/material-common.js';
import { type MetricInputs, type MetricSet, primaryFacts } from '../shared/metric-set.js';
import { type BloomSettings, bloomNodeReference, type Rgb } from './bloom-reference.js';
import { BLOOM_JITTER_OFFSETS, MATERIAL_PLATE_FACTS } from './facts.js';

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
  jitterMetrics(inputs, out);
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

/** Each pixel's luminance minus the mean of its 3 x 3 neighbourhood: the detail a highlight flickers in, not the smooth glow. */
function detailLuminance(t: DecodedTarget): Float64Array {
  const y = Float64Array.from({ length: t.width * t.height }, (_, i) => lum(t.data, i * t.channels));
  const out = new Float64Array(y.length);
  for (let py = 1; py < t.height - 1; py++)
    for (let px = 1; px < t.width - 1; px++) {
      let sum = 0;
      for (let dy = -1; dy <= 1; dy++) for (let dx = -1; dx <= 1; dx++) sum += y[(py + dy) * t.width + px + dx]!;
      out[py * t.width + px] = y[py * t.width + px]! - sum / 9;
    }
  return out;
}

/** Mean over `mask` of each pixel's detail-luminance variance across the frames (population variance). */
function meanJitterVariance(frames: DecodedTarget[], mask: Uint8Array): { variance: number; pixels: number } {
  const detail = frames.map(detailLuminance);
  let sum = 0;
  let pixels = 0;
  for (let i = 0; i < mask.length; i++) {
    if (!mask[i]) continue;
    const y = detail.map((d) => d[i]!);
    const mean = y.reduce((a, b) => a + b, 0) / y.length;
    sum += y.reduce((a, b) => a + (b - mean) ** 2, 0) / y.length;
    pixels++;
  }
  return { variance: pixels ? sum / pixels : NaN, pixels };
}

/**
 * Highlight stability before and after post: each non-emissive pixel's luminance variance under the
 * sub-pixel camera jitter, in the frame without the pipeline and in the HDR frame after it. A post
 * pass that only adds glow leaves that variance (it adds its own); one that smooths the frame lowers it.
 */
function jitterMetrics(inputs: MetricInputs, out: MetricSet): void {
  const key = 'materials.post-highlight-jitter-variance-ratio';
  const names = (frame: string) => BLOOM_JITTER_OFFSETS.map((_, k) => `jitter-${frame}-${k}`);
  const v = views(inputs, ['molten-mask', ...names('unbloomed'), ...names('hdr')]);
  if (typeof v === 'string') return out.missing(key, v);
  const [molten, ...frames] = v as [DecodedTarget, ...DecodedTarget[]];
  const n = BLOOM_JITTER_OFFSETS.length;
  const [pre, post] = [frames.slice(0, n), frames.slice(n)] as [DecodedTarget[], DecodedTarget[]];
  // Two pixels off the border, where a half-pixel shift uncovers background; molten pixels carry the emission, not a highlight.
  const covered = interior(pre[0]!, 2);
  const { width, height } = molten;
  const cool = (x: number, y: number) => molten.data[(y * width + x) * molten.channels]! < 1e-3;
  // The whole 3 x 3 neighbourhood non-molten, so the detail is the surface's, not the emission's.
  const mask = covered.map((c, i) => {
    const [x, y] = [i % width, Math.floor(i / width)];
    if (!c || x < 1 || y < 1 || x >= width - 1 || y >= height - 1) return 0;
    for (let dy = -1; dy <= 1; dy++) for (let dx = -1; dx <= 1; dx++) if (!cool(x + dx, y + dy)) return 0;
    return 1;
  });
  const before = meanJitterVariance(pre, mask);
  const after = meanJitterVariance(post, mask);
  const how = `mean over ${before.pixels} pixels with no molten pixel in their 3 x 3 neighbourhood of the variance of (luminance minus its 3 x 3 mean) across ${n} half-pixel camera offsets`;
  out.put(
    'materials.highlight-jitter-variance-before-post',
    before.variance,
    'radiance^2',
    'Measured',
    `${how}, frame without the pipeline, ${inputs.adapter}`,
  );
  out.put(
    'materials.highlight-jitter-variance-after-post',
    after.variance,
    'radiance^2',
    'Measured',
    `${how}, HDR frame after the bloom pipeline, ${inputs.adapter}`,
  );
  if (!(before.variance > 0)) return out.missing(key, `no jitter variance before post (${before.variance}) to compare with`);
  out.put(key, after.variance / before.variance, 'ratio', 'Measured', `(after post) / (before post) of the ${how}, ${inputs.adapter}`);
}
