import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { bilateralUpsample } from './bilateral-upsample.js';
import { AO_VIEW } from './probe-views.js';

/**
 * The seed's bilateral weight formula against what the built upsampling produced: the visibility
 * each material received against w = w_spatial * exp(-|z - z_c| / sigma_z) evaluated on the CPU
 * from the same run's reduced-scale AO target and view distances, with sigma_z the manifest's
 * (metres times sRender), never a value the page reports.
 */
export function gtaoBilateralMetrics(inputs: MetricInputs, out: MetricSet): void {
  const graph = inputs.manifest.graph;
  if (graph.kind !== 'gtao' || graph.upsampling !== 'depth-weighted') return;
  const key = 'ao.bilateral-formula-max-error';
  const view = (name: string) => inputs.targets.get(`${inputs.primary}.${name}`);
  const [ao, z, vis] = [view(AO_VIEW.reducedVisibility), view(AO_VIEW.viewDistance), view(AO_VIEW.visibility)];
  if (!ao || !z || !vis) return out.missing(key, 'the reduced-scale AO, view-distance or visibility readback is missing');
  const plane = (t: NonNullable<typeof ao>) => ({
    width: t.width,
    height: t.height,
    values: Float32Array.from({ length: t.width * t.height }, (_, i) => t.data[i * t.channels]!),
  });
  const sigmaZ = graph.distanceUnits === 'meters' ? graph.sigmaZ / graph.metersPerWorldUnit : graph.sigmaZ;
  const expected = bilateralUpsample(plane(ao), plane(z), sigmaZ);
  const got = plane(vis).values;
  let max = 0;
  for (let i = 0; i < got.length; i++) max = Math.max(max, Math.abs(got[i]! - expected[i]!));
  out.put(
    key,
    max,
    'visibility',
    'Measured',
    `max over ${got.length} pixels of |${inputs.primary}.${AO_VIEW.visibility} - the seed's w_spatial * exp(-|z - z_c| / sigma_z) upsampling (sigma_z ${sigmaZ} render units, bilinear w_spatial over the four nearest texels) computed on the CPU from ${ao.width}x${ao.height} ${AO_VIEW.reducedVisibility} and ${AO_VIEW.viewDistance}|, ${inputs.adapter}`,
  );
}
