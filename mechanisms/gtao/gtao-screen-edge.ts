import { and, channelPlane, count, maskWhere } from '../../server/image/ao-measures.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { probesOf, receiverBand } from './gtao-probes.js';
import { AO_SCENE, AO_VIEW } from './probe-views.js';

/** Receiver pixels this close (world units) to the box are its contact band, as for the placement gates. */
const CONTACT_WITHIN = 0.15;

/**
 * Contact at the screen edge: the `screen-edge` frame against the same view with its window moved
 * right by half its width, so the box leaves the view while its contact band stays on the left
 * edge. Pixel (x, y) of the moved window is pixel (x + width / 2, y) of the centred one, so both
 * visibilities are compared at the same receiver points: the band right of the box's face and
 * farther than the radius from the wall (only the box occludes it).
 */
export function gtaoScreenEdgeMetrics(inputs: MetricInputs, out: MetricSet): void {
  const graph = inputs.manifest.graph;
  if (graph.kind !== 'gtao' || graph.camera !== 'screen-edge') return;
  const key = 'ao.edge-contact-loss';
  const p = probesOf(inputs, inputs.primary);
  const edge = inputs.targets.get(`${inputs.primary}.${AO_VIEW.visibilityEdge}`);
  if (typeof p === 'string' || !edge)
    return out.missing(key, `readback ${typeof p === 'string' ? p : `${inputs.primary}.${AO_VIEW.visibilityEdge}`} missing`);
  const { width, height } = p.visibility;
  const half = width / 2;
  if (!Number.isInteger(half) || edge.width !== width || edge.height !== height)
    return out.missing(
      key,
      `the moved window must match the ${width}x${height} frame and shift it by a whole number of pixels (an even width)`,
    );
  const band = and(
    receiverBand(p, 0, CONTACT_WITHIN, 1),
    maskWhere(p.worldX, (x, i) => x > AO_SCENE.boxRightX && i % width >= half && p.worldZ.values[i]! > AO_SCENE.wallFrontZ + graph.radius),
  );
  const n = count(band);
  if (n === 0)
    return out.missing(key, `no receiver pixel within ${CONTACT_WITHIN} of the box, right of its face and beyond the radius from the wall`);
  const moved = channelPlane(edge, 0);
  let loss = 0;
  let centre = 0;
  for (let i = 0; i < band.bits.length; i++) {
    if (!band.bits[i]) continue;
    centre += p.visibility.values[i]!;
    loss += moved.values[i - half]! - p.visibility.values[i]!;
  }
  out.put(
    'ao.edge-contact-visibility',
    centre / n,
    'visibility',
    'Measured',
    `mean visibility over ${n} receiver pixels within ${CONTACT_WITHIN} of the box in view, arm ${inputs.primary}, ${inputs.adapter}`,
  );
  out.put(
    key,
    loss / n,
    'visibility',
    'Measured',
    `mean V(box out of view) - V(box in view) over the same ${n} receiver points (the window moved by ${half} px, the band on its left edge), arm ${inputs.primary}, ${inputs.adapter}`,
  );
}
