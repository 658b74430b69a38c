import { and, channelPlane, count, maskWhere, meanAbsDifference } from '../../server/image/ao-measures.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { probesOf, receiverBand } from './gtao-probes.js';
import { AO_SCENE, AO_VIEW } from './probe-views.js';

/** Receiver pixels this close (world units) to the box are its contact band, as for the placement gates. */
const CONTACT_WITHIN = 0.15;

/**
 * Dynamic contact: the visibility of the box's contact band (receiver pixels within the band of
 * the box, beyond the radius from the wall) with the box in place against the same pixels with the
 * box lifted 2 m, the same camera. Occlusion that follows inter-object contact changes there.
 */
export function gtaoDynamicContactMetrics(inputs: MetricInputs, out: MetricSet): void {
  const graph = inputs.manifest.graph;
  const lifted = inputs.targets.get(`${inputs.primary}.${AO_VIEW.visibilityLifted}`);
  if (graph.kind !== 'gtao' || !lifted) return;
  const key = 'ao.lifted-occluder-contact-change';
  const p = probesOf(inputs, inputs.primary);
  if (typeof p === 'string') return out.missing(key, `readback ${p} missing`);
  const band = and(
    receiverBand(p, 0, CONTACT_WITHIN, 1),
    maskWhere(p.worldZ, (z) => z > AO_SCENE.wallFrontZ + graph.radius),
  );
  const n = count(band);
  if (n === 0) return out.missing(key, `no receiver pixel within ${CONTACT_WITHIN} of the box beyond the radius from the wall`);
  out.put(
    key,
    meanAbsDifference(channelPlane(lifted, 0), p.visibility, band),
    'visibility',
    'Measured',
    `mean |V(box lifted 2 m) - V(box in contact)| over ${n} receiver pixels of the box's contact band (within ${CONTACT_WITHIN}, beyond the radius from the wall), same camera, arm ${inputs.primary}, ${inputs.adapter}`,
  );
}
