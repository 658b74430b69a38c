import { fact, interior } from '../shared/material-common.js';
import { srgbDecode } from '../shared/material-formulas.js';
import { type MetricInputs, type MetricSet, primaryView } from '../shared/metric-set.js';
import { MATERIAL_ATLAS_FACTS } from './facts.js';

/** Atlas bleed: pixels whose sampled colour is not their own tile's, away from the tile boundaries on screen. */
export function materialAtlasMetrics(inputs: MetricInputs, out: MetricSet): void {
  if (inputs.manifest.graph.kind !== 'material-atlas') return;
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
