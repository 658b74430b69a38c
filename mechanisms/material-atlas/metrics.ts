import { fact, interior } from '../shared/material-common.js';
import { srgbDecode } from '../shared/material-formulas.js';
import { type MetricInputs, type MetricSet, primaryView } from '../shared/metric-set.js';
import { blockBytes } from './block-compression.js';
import { MATERIAL_ATLAS_FACTS } from './facts.js';

/** Atlas bleed: pixels whose sampled colour is not their own tile's, away from the tile boundaries on screen. */
export function materialAtlasMetrics(inputs: MetricInputs, out: MetricSet): void {
  if (inputs.manifest.graph.kind !== 'material-atlas') return;
  staticMapMetrics(inputs, out);
  const view = primaryView(inputs, 'atlas-sample');
  const n = fact(inputs, MATERIAL_ATLAS_FACTS.atlasTilesPerSide);
  if (!view || n === undefined)
    return out.missing('materials.atlas-bleed-fraction', 'atlas-sample readback or the built tile layout missing');
  const colours = Array.from({ length: n * n }, (_, t) =>
    ['r', 'g', 'b'].map((c) => srgbDecode((fact(inputs, `built.atlas.tile-${t}.${c}`) ?? NaN) / 255)),
  );
  const covered = interior(view);
  let bled = 0;
  let counted = 0;
  let worst = 0;
  for (let y = 0; y < view.height; y++) {
    for (let x = 0; x < view.width; x++) {
      const i = y * view.width + x;
      if (!covered[i]) continue;
      // Skip the two pixels straddling each on-screen tile boundary: they may legitimately mix.
      const fx = (x + 0.5) * (n / view.width);
      const fy = (y + 0.5) * (n / view.height);
      if (Math.abs(fx - Math.round(fx)) < (2 * n) / view.width || Math.abs(fy - Math.round(fy)) < (2 * n) / view.height) continue;
      const own = colours[Math.min(n - 1, Math.floor(fy)) * n + Math.min(n - 1, Math.floor(fx))]!;
      const err = Math.max(...own.map((c, k) => Math.abs(view.data[i * view.channels + k]! - c)));
      worst = Math.max(worst, err);
      counted++;
      if (err > 0.02) bled++;
    }
  }
  out.put(
    'materials.atlas-bleed-fraction',
    counted ? bled / counted : NaN,
    'fraction of pixels',
    'Measured',
    `pixels whose mip-sampled atlas colour differs from their own tile's by more than 0.02 (linear) in any channel, over ${counted} pixels inside the on-screen tiles (max difference ${worst.toFixed(4)}), ${inputs.adapter}`,
  );
}

const STATIC_CHANNELS = ['roughness', 'height'] as const;

/**
 * The static map's compression error per channel: max and RMS |decoded - source| over covered
 * pixels, from the two readbacks of the same texels (the block format sampled by the GPU, and the
 * uncompressed 8-bit source it was encoded from), and its bytes against the format's Derived size.
 */
function staticMapMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-atlas' || g.staticMapFormat === 'none') return;
  const { staticMapFormat: format, staticMapTexels: texels } = g;
  const derived = blockBytes(format, texels, texels);
  out.put(
    'derived.static-map.bytes',
    derived,
    'bytes',
    'Derived',
    `${format}: ceil(${texels}/4)^2 blocks x ${derived / Math.ceil(texels / 4) ** 2} bytes, one level`,
  );
  const built = fact(inputs, 'built.static-map.bytes');
  if (built === undefined) out.missing('materials.static-map.bytes', 'the page did not report the uploaded bytes');
  else
    out.put(
      'materials.static-map.bytes',
      built,
      'bytes',
      'Measured',
      `byte length of the ${format} level the page uploaded (source RG8: ${fact(inputs, 'built.static-map.source-bytes')} bytes), ${inputs.adapter}`,
    );
  const keys = STATIC_CHANNELS.flatMap((c) => [`materials.static-map.${c}-max-error`, `materials.static-map.${c}-rms-error`]);
  const source = primaryView(inputs, 'static-source');
  const decoded = primaryView(inputs, 'static-decoded');
  if (!source || !decoded) return keys.forEach((k) => out.missing(k, 'static-source or static-decoded readback missing'));
  const covered = interior(source);
  STATIC_CHANNELS.forEach((name, c) => {
    let max = 0;
    let squares = 0;
    let n = 0;
    for (let i = 0; i < covered.length; i++) {
      if (!covered[i]) continue;
      const e = Math.abs(decoded.data[i * decoded.channels + c]! - source.data[i * source.channels + c]!);
      max = Math.max(max, e);
      squares += e * e;
      n++;
    }
    const what = `|${format} decoded - RG8 source| of the ${name} channel, sampled nearest at level 0, over ${n} covered pixels, ${inputs.adapter}`;
    out.put(`materials.static-map.${name}-max-error`, n ? max : NaN, 'unorm', 'Measured', `max ${what}`);
    out.put(`materials.static-map.${name}-rms-error`, n ? Math.sqrt(squares / n) : NaN, 'unorm', 'Measured', `RMS ${what}`);
  });
}
