import { channelPlane } from '../../server/image/ao-measures.js';
import { median } from '../../server/stats/statistics.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { AO_REGION, AO_VIEW } from './probe-views.js';

/** Pixels whose world x is nearer the origin than this (metres) are left out: their ratio is all rounding. */
const MIN_METERS_FROM_ORIGIN = 0.25;

/**
 * sRender measured from the rendered world positions: the comparison's two arms draw the same
 * metre-authored scene from the same camera path at two world scales, so at each surface pixel the
 * geometry view's world x (render units) of the candidate over the baseline's is
 * sRender(candidate) / sRender(baseline). The seed's ordinary mapping sRender = 1 / metersPerWorldUnit
 * predicts metersPerWorldUnit(baseline) / metersPerWorldUnit(candidate), both as the manifest states them.
 */
export function gtaoWorldScaleMetrics(inputs: MetricInputs, out: MetricSet): void {
  const graph = inputs.manifest.graph;
  const c = inputs.manifest.comparison;
  if (graph.kind !== 'gtao' || !c) return;
  const metersPerUnit = (params: Record<string, unknown> | undefined) =>
    typeof params?.metersPerWorldUnit === 'number' ? params.metersPerWorldUnit : graph.metersPerWorldUnit;
  const [mb, mc] = [metersPerUnit(c.baseline.params), metersPerUnit(c.candidate.params)];
  if (mb === mc) return;
  const key = 'ao.s-render-measured-ratio';
  const a = inputs.targets.get(`${c.baseline.name}.${AO_VIEW.geometry}`);
  const b = inputs.targets.get(`${c.candidate.name}.${AO_VIEW.geometry}`);
  if (!a || !b || a.width !== b.width || a.height !== b.height)
    return out.missing(key, `needs geometry readbacks of one size from arms ${c.baseline.name} and ${c.candidate.name}`);
  const [regionA, regionB, xa, xb] = [channelPlane(a, 0), channelPlane(b, 0), channelPlane(a, 2), channelPlane(b, 2)];
  const minX = MIN_METERS_FROM_ORIGIN / mb;
  const ratios: number[] = [];
  for (let i = 0; i < xa.values.length; i++) {
    const same = regionA.values[i] === regionB.values[i] && regionA.values[i] !== AO_REGION.sky;
    if (same && Math.abs(xa.values[i]!) >= minX) ratios.push(xb.values[i]! / xa.values[i]!);
  }
  if (ratios.length === 0)
    return out.missing(key, `no surface pixel farther than ${MIN_METERS_FROM_ORIGIN} m from the origin in both arms`);
  const predicted = mb / mc;
  const measured = median(ratios);
  out.put(
    'ao.s-render-ratio-measured',
    measured,
    'ratio',
    'Measured',
    `median over ${ratios.length} surface pixels of world x(${c.candidate.name}) / world x(${c.baseline.name}) from the geometry readbacks, ${inputs.adapter}`,
  );
  out.put(
    key,
    measured / predicted,
    'ratio',
    'Measured',
    `measured sRender ratio ${measured.toPrecision(6)} / (metersPerWorldUnit ${mb} of ${c.baseline.name} / ${mc} of ${c.candidate.name} = ${predicted}, Authored in the manifest), ${inputs.adapter}`,
  );
}
