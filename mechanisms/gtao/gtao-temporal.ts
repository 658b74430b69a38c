import { channelPlane, luminancePlane, maskWhere, meanAbsDifference, relativeChange } from '../../server/image/ao-measures.js';
import { type MetricInputs, type MetricSet, primaryFacts } from '../shared/metric-set.js';
import { GTAO_FACTS } from './facts.js';
import type { AoHistoryEvent } from './params.js';
import { AO_VIEW, historyKeys } from './probe-views.js';

/**
 * Temporal AO: a live TRAA resolve (a TRAANode in the output graph that sized its resolve target
 * to the beauty pass), and per history event a TRAA rebuild and no trail on the first frame after it.
 */
export function gtaoTemporalMetrics(inputs: MetricInputs, out: MetricSet): void {
  const graph = inputs.manifest.graph;
  if (graph.kind !== 'gtao' || graph.temporal === 'off') return;
  const arm = inputs.build.arms.find((a) => a.name === inputs.primary);
  const facts = primaryFacts(inputs);
  const traaNodes = arm?.nodeCounts.TRAANode ?? 0;
  const resolved = facts[GTAO_FACTS.traaResolved] === 1;
  out.put(
    'ao.traa-live',
    traaNodes > 0 && resolved ? 1 : 0,
    'graphs',
    'Measured',
    `${traaNodes} TRAANode in arm ${inputs.primary}'s output graph; its resolve target ${resolved ? 'was' : 'was not'} sized to the beauty pass after a drawn frame`,
  );

  for (const [key, fact, when] of [
    ['ao.traa-resize-history-seeds', GTAO_FACTS.traaResizeHistorySeeds, 'the first two frames at a half-size drawing buffer'],
    ['ao.traa-same-size-history-seeds', GTAO_FACTS.traaSameSizeHistorySeeds, 'the last frame before it, at the arm size'],
  ] as const) {
    const seeds = facts[fact];
    if (seeds === undefined) out.missing(key, `the page recorded no ${fact} (no TRAANode drew)`);
    else
      out.put(
        key,
        seeds,
        'copies',
        'Measured',
        `copyTextureToTexture calls from the beauty pass's texture into the TRAANode's history texture during ${when}, counted on the renderer by the node that drew the history, arm ${inputs.primary}`,
      );
  }

  if (graph.cameraCut === 'none') return;
  for (const e of graph.historyEvents) historyEventMetrics(inputs, e, graph.cameraCut, out);
}

/** The metric names of one history event; the camera cut keeps its original ones. */
export function historyMetrics(e: AoHistoryEvent) {
  if (e === 'camera-cut')
    return { reset: 'ao.traa-rebuilt-at-cut', trail: 'ao.camera-cut-trail', visibility: 'ao.camera-cut-visibility-change' };
  return { reset: `ao.history.${e}.reset`, trail: `ao.history.${e}.trail`, visibility: `ao.history.${e}.visibility-change` };
}

/**
 * One history event: whether the output node that drew the first frame after it is not the one
 * that drew the history (TRAA replaced), the trail (that frame against a TRAANode that never drew,
 * same state, jitter and rotation phase), and the change of the scalar visibility it makes.
 */
function historyEventMetrics(inputs: MetricInputs, e: AoHistoryEvent, policy: string, out: MetricSet): void {
  const facts = primaryFacts(inputs);
  const keys = historyKeys(e);
  const names = historyMetrics(e);
  const arm = inputs.primary;
  const created = facts[GTAO_FACTS.traaNodesCreated] ?? 0;
  const before = facts[keys.historyNode];
  const afterId = facts[keys.afterNode];
  if (before === undefined || afterId === undefined)
    out.missing(names.reset, `the page did not report the output nodes around the ${e} event`);
  else
    out.put(
      names.reset,
      before !== afterId ? 1 : 0,
      'rebuilds',
      'Measured',
      `1 when the RenderPipeline output node that drew the first frame after the ${e} event (node id ${afterId}) is not the one that drew the history before it (node id ${before}), read from arm ${arm}'s pipeline; ${created} TRAANode(s) created in all`,
    );
  const after = inputs.targets.get(`${arm}.${keys.after}`);
  const fresh = inputs.targets.get(`${arm}.${keys.fresh}`);
  if (!after || !fresh) out.missing(names.trail, `readback ${arm}.${after ? keys.fresh : keys.after} missing`);
  else {
    const y = luminancePlane(fresh);
    out.put(
      names.trail,
      relativeChange(
        luminancePlane(after),
        y,
        maskWhere(y, () => true),
      ),
      'relative',
      'Measured',
      `sum |Y(first TRAA frame after the ${e} event) - Y(the same state drawn with no temporal state)| / sum Y over all ${y.values.length} pixels, the reference a TRAANode that never drew, at the same jitter and GTAO rotation phase (cameraCut '${policy}'), arm ${arm}, ${inputs.adapter}`,
    );
  }
  const v0 = inputs.targets.get(`${arm}.${AO_VIEW.visibility}`);
  const v1 = inputs.targets.get(`${arm}.${keys.visibilityAfter}`);
  if (!v0 || !v1) out.missing(names.visibility, `readback ${arm}.${v0 ? keys.visibilityAfter : AO_VIEW.visibility} missing`);
  else {
    const p0 = channelPlane(v0, 0);
    out.put(
      names.visibility,
      meanAbsDifference(
        channelPlane(v1, 0),
        p0,
        maskWhere(p0, () => true),
      ),
      'visibility',
      'Measured',
      `mean |V(after the ${e} event) - V| over all ${p0.values.length} pixels of arm ${arm}, both drawn at the same GTAO rotation phase, ${inputs.adapter}`,
    );
  }
}
