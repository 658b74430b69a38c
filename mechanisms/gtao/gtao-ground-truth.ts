import { and, maskInRange } from '../../server/image/ao-measures.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { probesOf, regionPixels } from './gtao-probes.js';
import { cosineDirections, floorVisibility, presentedBox } from './hemisphere-visibility.js';
import { AO_REGION, AO_SCENE, AO_VIEW } from './probe-views.js';

/** Directions per reference point: a 48 x 48 stratified cosine-weighted grid. */
const GRID = 48;
/** Reference points at most: an even stride over the contact band keeps the CPU cost flat in resolution. */
const MAX_POINTS = 2000;

/**
 * GTAO's slice integration against the seed's ground truth A(p) = (1/pi) integral V (n . w) dw:
 * for floor pixels within the AO radius of an occluder, the visibility each material received
 * against the hemisphere integral ray-cast on the CPU at the pixel's read-back world position
 * through the scene's own boxes (`AO_SCENE`), V = 0 for a hit within radiusRender = radiusMeters *
 * sRender (the manifest's radius, never the built one). Only for the `wall-receiver` scene, whose
 * occluders are exactly those boxes, at origin offset 0 and a world-unit radius.
 */
export function gtaoGroundTruthMetrics(inputs: MetricInputs, out: MetricSet): void {
  const graph = inputs.manifest.graph;
  if (graph.kind !== 'gtao' || !inputs.manifest.gates.some((g) => g.metric.startsWith('ao.ground-truth-'))) return;
  const keys = ['ao.ground-truth-mae', 'ao.ground-truth-bias'];
  const refuse = (why: string) => keys.forEach((k) => out.missing(k, why));
  if (graph.scene !== 'wall-receiver' || graph.originOffset !== 0 || graph.radiusPixels !== undefined)
    return refuse('the ground truth ray-casts the wall-receiver boxes at origin offset 0 with a world-unit radius');
  const p = probesOf(inputs, inputs.primary);
  if (typeof p === 'string') return refuse(`readback ${p} missing`);
  // The seed's sRender = 1 / metersPerWorldUnit for the ordinary authored-world mapping.
  const s = 1 / graph.metersPerWorldUnit;
  const radius = graph.radius * s;
  const boxes = [presentedBox(AO_SCENE.wall, s), presentedBox(AO_SCENE.box, s)];
  const band = and(regionPixels(p, AO_REGION.receiver, 1), maskInRange(p.distance, -Infinity, radius));
  const inBand = [...band.bits.keys()].filter((i) => band.bits[i] === 1);
  const stride = Math.max(1, Math.ceil(inBand.length / MAX_POINTS));
  const points = inBand.filter((_, k) => k % stride === 0);
  if (points.length === 0) return refuse('no floor pixel lies within the AO radius of an occluder');
  const inverseDirections = cosineDirections(GRID).map((v) => 1 / v);
  let abs = 0;
  let signed = 0;
  for (const i of points) {
    const reference = floorVisibility([p.worldX.values[i]!, 0, p.worldZ.values[i]!], boxes, radius, inverseDirections);
    const e = p.visibility.values[i]! - reference;
    abs += Math.abs(e);
    signed += e;
  }
  const src = `${inputs.primary}.${AO_VIEW.visibility} at ${points.length} floor pixels within radiusRender ${radius} of an occluder (every ${stride} of ${inBand.length}) against (1/pi) integral V (n . w) dw ray-cast on the CPU through the scene's boxes (${GRID}x${GRID} stratified cosine-weighted directions, V = 0 for a hit within the radius), ${inputs.adapter}`;
  out.put('ao.ground-truth-mae', abs / points.length, 'visibility', 'Measured', `mean |V - A| of ${src}`);
  out.put('ao.ground-truth-bias', signed / points.length, 'visibility', 'Measured', `mean (V - A) of ${src}`);
}
