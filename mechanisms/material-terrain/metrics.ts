import { boundaryAgreement, boundaryMap } from '../../server/image/material-measures.js';
import { waterColumnDepth } from '../shared/material-formulas.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { fact, interior, views } from '../shared/material-common.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { MATERIAL_TERRAIN_FACTS } from './facts.js';

/** Per channel: which channels to compare and the jump that counts as a boundary (Authored, below every adjacent identity contrast). */
const CHANNELS: { view: string; channels: number[]; threshold: number; recall: boolean }[] = [
  { view: 'colour', channels: [0, 1, 2], threshold: 0.03, recall: true },
  { view: 'roughness', channels: [0], threshold: 0.05, recall: true },
  { view: 'normal', channels: [0, 1, 2], threshold: 0.1, recall: false },
  { view: 'wetness', channels: [0], threshold: 0.1, recall: false },
];
/** Filtered transitions span about one footprint on each side of the hard semantic edge. */
const RADIUS = 2;

/**
 * Terrain identity transitions: every channel's boundary pixels lie on the semantic-id boundaries
 * (precision: no second coastline) and, for channels that differ between every adjacent pair,
 * every semantic boundary shows in them (recall); the water-column depth equals the elevation
 * difference of the field contract.
 */
export function materialTerrainMetrics(inputs: MetricInputs, out: MetricSet): void {
  const all = views(inputs, ['semantic-id', ...CHANNELS.map((c) => c.view), 'elevation', 'water-depth']);
  if (typeof all === 'string') {
    for (const c of CHANNELS) out.missing(`terrain.boundary-precision.${c.view}`, all);
    out.missing('terrain.water-depth-max-error', all);
    return;
  }
  const byName = new Map((all as DecodedTarget[]).map((t) => [t.name.split('.').pop()!, t]));
  const id = byName.get('semantic-id')!;
  const mask = interior(id);
  const idEdges = boundaryMap(id, [0], 0.5, mask);
  const present = new Set<number>();
  for (let i = 0; i < mask.length; i++) if (mask[i]) present.add(Math.round(id.data[i * id.channels]!));
  out.put('terrain.identities-present', present.size, 'identities', 'Measured', `distinct semantic ids read back (${[...present].sort().join(', ')}), ${inputs.adapter}`);
  for (const c of CHANNELS) {
    const t = byName.get(c.view)!;
    const edges = boundaryMap(t, c.channels, c.threshold, mask);
    const a = boundaryAgreement(edges, idEdges, id.width, id.height, RADIUS);
    const src = `${c.view} readback boundary pixels (3x3 range >= ${c.threshold}, Authored) against semantic-id boundaries within ${RADIUS} px: ${a.channelEdges} channel and ${a.referenceEdges} semantic boundary pixels, ${inputs.adapter}`;
    out.put(`terrain.boundary-precision.${c.view}`, a.channelEdges ? a.precision : 1, 'fraction', 'Measured', `fraction of ${src}`);
    if (c.recall) out.put(`terrain.boundary-recall.${c.view}`, a.recall, 'fraction', 'Measured', `fraction of semantic boundary pixels with a ${c.view} boundary near them, ${src}`);
  }

  const w = fact(inputs, MATERIAL_TERRAIN_FACTS.waterRestElevationM);
  if (w === undefined) return out.missing('terrain.water-depth-max-error', 'the page did not report the water-rest elevation');
  const e = byName.get('elevation')!;
  const d = byName.get('water-depth')!;
  let worst = 0;
  let pixels = 0;
  for (let i = 0; i < mask.length; i++) {
    if (!mask[i]) continue;
    worst = Math.max(worst, Math.abs(d.data[i * d.channels]! - waterColumnDepth(w, e.data[i * e.channels]!)));
    pixels++;
  }
  out.put('terrain.water-depth-max-error', worst, 'm', 'Measured', `max |water-depth readback - max(${w} - elevation readback, 0)| over ${pixels} pixels (half-float readbacks), field version ${fact(inputs, MATERIAL_TERRAIN_FACTS.fieldVersion) ?? '?'}, ${inputs.adapter}`);
}
