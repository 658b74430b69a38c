import { AO_VIEW } from './probe-views.js';
import { luminancePlane, maskWhere, relativeChange } from '../../server/image/ao-measures.js';
import { primaryFacts, type MetricInputs, type MetricSet } from '../shared/metric-set.js';
import { GTAO_FACTS } from './facts.js';

/**
 * Temporal AO: a live TRAA resolve (a TRAANode in the output graph that sized its resolve target
 * to the beauty pass), and no trail on the first frame after a camera cut.
 */
export function gtaoTemporalMetrics(inputs: MetricInputs, out: MetricSet): void {
  const graph = inputs.manifest.graph;
  if (graph.kind !== 'gtao' || graph.temporal === 'off') return;
  const arm = inputs.build.arms.find((a) => a.name === inputs.primary);
  const facts = primaryFacts(inputs);
  const traaNodes = arm?.nodeCounts.TRAANode ?? 0;
  const resolved = facts[GTAO_FACTS.traaResolved] === 1;
  out.put('ao.traa-live', traaNodes > 0 && resolved ? 1 : 0, 'graphs', 'Measured', `${traaNodes} TRAANode in arm ${inputs.primary}'s output graph; its resolve target ${resolved ? 'was' : 'was not'} sized to the beauty pass after a drawn frame`);

  if (graph.cameraCut === 'none') return;
  const created = facts[GTAO_FACTS.traaNodesCreated] ?? 0;
  const before = facts[GTAO_FACTS.traaHistoryNodeId];
  const afterId = facts[GTAO_FACTS.traaAfterCutNodeId];
  if (before === undefined || afterId === undefined) out.missing('ao.traa-rebuilt-at-cut', 'the page did not report the output nodes around the cut');
  else out.put('ao.traa-rebuilt-at-cut', before !== afterId ? 1 : 0, 'rebuilds', 'Measured', `1 when the RenderPipeline output node that drew the first frame after the cut (node id ${afterId}) is not the one that drew the history before it (node id ${before}), read from arm ${inputs.primary}'s pipeline; ${created} TRAANode(s) created in all`);
  const after = inputs.targets.get(`${inputs.primary}.${AO_VIEW.afterCut}`);
  const fresh = inputs.targets.get(`${inputs.primary}.${AO_VIEW.freshAtCut}`);
  if (!after || !fresh) {
    out.missing('ao.camera-cut-trail', `readback ${inputs.primary}.${after ? AO_VIEW.freshAtCut : AO_VIEW.afterCut} missing`);
    return;
  }
  const y = luminancePlane(fresh);
  const all = maskWhere(y, () => true);
  out.put('ao.camera-cut-trail', relativeChange(luminancePlane(after), y, all), 'relative', 'Measured', `sum |Y(first TRAA frame after the cut) - Y(the cut pose drawn with no temporal state)| / sum Y over all ${y.values.length} pixels, the reference a TRAANode that never drew, at the same pose and jitter phase (cameraCut '${graph.cameraCut}'), arm ${inputs.primary}, ${inputs.adapter}`);
}
