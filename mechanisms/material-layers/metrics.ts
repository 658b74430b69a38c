import { classifyMetalness } from '../material-plate/metrics.js';
import { type DecodedTarget, unpackChannel } from '../shared/decoded-target.js';
import { views } from '../shared/material-common.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { LAYERS, type Layer } from './masks.js';

/**
 * Oxide, dirt, coating and substrate as separate masks and response bundles: the metalness
 * readback is identity (0 or 1 off filtered boundaries); over the pixels each layer's mask owns
 * (dirt over oxide over substrate, read back from the mask view, a pixel whose 3x3 neighbourhood
 * holds another layer left out), the base colour, roughness and metalness the material's slots
 * used equal that layer's Authored bundle; the clearcoat equals the coating's Authored clearcoat
 * times its own mask.
 */
export function materialLayersMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-layers') return;
  const keys = [
    'layers.metalness-interior-mixture-fraction',
    ...LAYERS.map((l) => `layers.${l}.bundle-max-error`),
    'layers.coating.clearcoat-max-error',
  ];
  const v = views(inputs, ['response', 'base-colour', 'masks']);
  if (typeof v === 'string') return keys.forEach((k) => out.missing(k, v));
  const [response, colour, masks] = v as DecodedTarget[];
  const { width, height } = response!;
  const m = unpackChannel(response!, 0, 'metalness');
  const { interior, covered } = classifyMetalness(m.data, width, height, m.channels);
  out.put(
    keys[0]!,
    covered ? interior / covered : NaN,
    'fraction of covered pixels',
    'Measured',
    `metalness slot of the lit material (MRT channel view), pixels farther than 1e-3 from 0 and 1 and not on a filtered identity boundary, ${inputs.adapter}`,
  );

  const at = (t: DecodedTarget, i: number, c: number) => t.data[i * t.channels + c]!;
  const layerOf = (i: number): Layer => (at(masks!, i, 1) > 0.5 ? 'dirt' : at(masks!, i, 0) > 0.5 ? 'oxide' : 'substrate');
  const inside = (x: number, y: number) => {
    const own = layerOf(y * width + x);
    for (let dy = -1; dy <= 1; dy++)
      for (let dx = -1; dx <= 1; dx++) {
        const nx = Math.min(width - 1, Math.max(0, x + dx));
        const ny = Math.min(height - 1, Math.max(0, y + dy));
        if (layerOf(ny * width + nx) !== own) return false;
      }
    return true;
  };
  const worst: Record<Layer, number> = { substrate: 0, oxide: 0, dirt: 0 };
  const pixels: Record<Layer, number> = { substrate: 0, oxide: 0, dirt: 0 };
  let coatingError = 0;
  for (let y = 0; y < height; y++)
    for (let x = 0; x < width; x++) {
      const i = y * width + x;
      coatingError = Math.max(coatingError, Math.abs(at(response!, i, 2) - g.coatingClearcoat * at(masks!, i, 2)));
      if (!inside(x, y)) continue;
      const layer = layerOf(i);
      const b = g[layer];
      const errors = [
        ...b.color.map((c, k) => Math.abs(at(colour!, i, k) - c)),
        Math.abs(at(response!, i, 1) - b.roughness),
        Math.abs(at(response!, i, 0) - b.metalness),
      ];
      worst[layer] = Math.max(worst[layer], ...errors);
      pixels[layer]++;
    }
  for (const layer of LAYERS) {
    const key = `layers.${layer}.bundle-max-error`;
    if (pixels[layer] === 0) out.missing(key, `no pixel owned by the ${layer} mask away from another layer`);
    else
      out.put(
        key,
        worst[layer],
        'linear value',
        'Measured',
        `max |base colour, roughness, metalness read from the lit material's slots - the manifest's ${layer} bundle| over the ${pixels[layer]} pixels the ${layer} mask owns (3x3 neighbourhood one layer), ${inputs.adapter}`,
      );
  }
  out.put(
    keys[4]!,
    coatingError,
    'clearcoat',
    'Measured',
    `max |clearcoat slot - the manifest's coatingClearcoat ${g.coatingClearcoat} x coating mask| over every pixel, ${inputs.adapter}`,
  );
}
