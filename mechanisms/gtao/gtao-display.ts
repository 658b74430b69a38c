import { and, channelPlane, count, luminancePlane, type Mask, maskWhere, not, relativeChange } from '../../server/image/ao-measures.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { type MetricInputs, type MetricSet, primaryFacts } from '../shared/metric-set.js';
import { displayOf } from './display-transform.js';
import { GTAO_FACTS } from './facts.js';
import { AO_VIEW, isUiRow } from './probe-views.js';

/** Occluded: where the visibility is below this, multiplying by it would show. */
const OCCLUDED_BELOW = 0.9;

/** Mean over the mask of max-channel |display - displayOf(hdr)|. */
function toneMapError(display: DecodedTarget, hdr: DecodedTarget, mask: Mask): number {
  let sum = 0;
  let n = 0;
  for (let i = 0; i < display.width * display.height; i++) {
    if (!mask.bits[i]) continue;
    let worst = 0;
    for (let ch = 0; ch < 3; ch++)
      worst = Math.max(worst, Math.abs(display.data[i * display.channels + ch]! - displayOf(hdr.data[i * hdr.channels + ch]!)));
    sum += worst;
    n++;
  }
  return n ? sum / n : NaN;
}

/**
 * A display output: the UI rows unchanged by AO (AO on vs off), the displayed frame equal to the
 * output transform of the AO-lit HDR frame (so AO acted before tone mapping, not on its result),
 * and the number of output transforms the frame passes through.
 */
export function gtaoDisplayMetrics(inputs: MetricInputs, out: MetricSet): void {
  const graph = inputs.manifest.graph;
  if (graph.kind !== 'gtao' || graph.output !== 'display') return;
  const facts = primaryFacts(inputs);
  const transforms = facts[GTAO_FACTS.outputTransforms];
  if (transforms !== undefined)
    out.put(
      'graph.output-transforms',
      transforms,
      'transforms',
      'Measured',
      `RenderOutputNodes in arm ${inputs.primary}'s output graph plus the RenderPipeline's own outputColorTransform, as built`,
    );

  const on = inputs.targets.get(`${inputs.primary}.${AO_VIEW.hdr}`);
  const hdr = inputs.targets.get(`${inputs.primary}.${AO_VIEW.litHdr}`);
  const vis = inputs.targets.get(`${inputs.primary}.${AO_VIEW.visibility}`);
  const offArm = inputs.manifest.comparison?.baseline.name;
  const off = offArm ? inputs.targets.get(`${offArm}.${AO_VIEW.hdr}`) : undefined;
  if (!on || !hdr || !vis) {
    for (const k of ['ao.ui-relative-change', 'ao.display-tone-map-error'])
      out.missing(k, `arm ${inputs.primary} lacks its display, lit HDR or visibility readback`);
    return;
  }
  const v = channelPlane(vis, 0);
  const ui = maskWhere(v, (_x, i) => isUiRow(Math.floor(i / vis.width)));
  const occluded = maskWhere(v, (x) => x < OCCLUDED_BELOW);
  const uiOccluded = and(ui, occluded);
  const sceneOccluded = and(occluded, not(ui));

  if (!off) out.missing('ao.ui-relative-change', 'needs a comparison whose baseline is the AO-off graph');
  else if (count(uiOccluded) === 0)
    out.missing('ao.ui-relative-change', `no UI pixel lies over visibility below ${OCCLUDED_BELOW}: the test has nothing AO could change`);
  else
    out.put(
      'ao.ui-relative-change',
      relativeChange(luminancePlane(on), luminancePlane(off), uiOccluded),
      'relative',
      'Measured',
      `sum |Y(${inputs.primary}) - Y(${offArm})| / sum Y(${offArm}) over ${count(uiOccluded)} UI-row pixels over visibility below ${OCCLUDED_BELOW}, display frames, ${inputs.adapter}`,
    );

  if (count(sceneOccluded) === 0) out.missing('ao.display-tone-map-error', `no scene pixel with visibility below ${OCCLUDED_BELOW}`);
  else
    out.put(
      'ao.display-tone-map-error',
      toneMapError(on, hdr, sceneOccluded),
      'display value',
      'Measured',
      `mean over ${count(sceneOccluded)} occluded non-UI pixels of the largest channel |display - sRGB(Reinhard(lit HDR))|, the transform recomputed here from arm ${inputs.primary}'s lit HDR readback, ${inputs.adapter}`,
    );
}
