import { boundaryAgreement, boundaryMap, maskedMax } from '../../server/image/material-measures.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { fact, interior, views } from '../shared/material-common.js';
import { waterColumnDepth } from '../shared/material-formulas.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { MATERIAL_TERRAIN_FACTS } from './facts.js';
import { GRASS_MOISTURE_RANGE, TERRAIN_IDENTITIES } from './identities.js';
import { SURFACE_METRICS, terrainSurfaceMetrics } from './surface-metrics.js';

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
  const all = views(inputs, [
    'semantic-id',
    ...CHANNELS.map((c) => c.view),
    'elevation',
    'water-depth',
    'emission',
    'weight-probe',
    'caster-height',
  ]);
  if (typeof all === 'string') {
    for (const c of CHANNELS) out.missing(`terrain.boundary-precision.${c.view}`, all);
    for (const k of ['terrain.water-depth-max-error', ...BUNDLE_METRICS, ...SURFACE_METRICS]) out.missing(k, all);
    return;
  }
  const byName = new Map((all as DecodedTarget[]).map((t) => [t.name.split('.').pop()!, t]));
  const id = byName.get('semantic-id')!;
  const mask = interior(id);
  const idEdges = boundaryMap(id, [0], 0.5, mask);
  const present = new Set<number>();
  for (let i = 0; i < mask.length; i++) if (mask[i]) present.add(Math.round(id.data[i * id.channels]!));
  out.put(
    'terrain.identities-present',
    present.size,
    'identities',
    'Measured',
    `distinct semantic ids read back (${[...present].sort().join(', ')}), ${inputs.adapter}`,
  );
  for (const c of CHANNELS) {
    const t = byName.get(c.view)!;
    const edges = boundaryMap(t, c.channels, c.threshold, mask);
    const a = boundaryAgreement(edges, idEdges, id.width, id.height, RADIUS);
    const src = `${c.view} readback boundary pixels (3x3 range >= ${c.threshold}, Authored) against semantic-id boundaries within ${RADIUS} px: ${a.channelEdges} channel and ${a.referenceEdges} semantic boundary pixels, ${inputs.adapter}`;
    out.put(`terrain.boundary-precision.${c.view}`, a.channelEdges ? a.precision : 1, 'fraction', 'Measured', `fraction of ${src}`);
    if (c.recall)
      out.put(
        `terrain.boundary-recall.${c.view}`,
        a.recall,
        'fraction',
        'Measured',
        `fraction of semantic boundary pixels with a ${c.view} boundary near them, ${src}`,
      );
  }

  bundleMetrics(inputs, out, id, mask, byName);
  terrainSurfaceMetrics(inputs, out, id, mask, byName);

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
  out.put(
    'terrain.water-depth-max-error',
    worst,
    'm',
    'Measured',
    `max |water-depth readback - max(${w} - elevation readback, 0)| over ${pixels} pixels (half-float readbacks), field version ${fact(inputs, MATERIAL_TERRAIN_FACTS.fieldVersion) ?? '?'}, ${inputs.adapter}`,
  );
}

const BUNDLE_METRICS = [
  'terrain.bundle-colour-max-error',
  'terrain.bundle-roughness-max-error',
  'terrain.bundle-metalness-max-error',
  'terrain.emission-max',
  'terrain.blend-alpha-max-error',
  'terrain.transition-off-segment-max',
];
/** Pixels this far from any other semantic id lie inside one identity, beyond its filtered transition. */
const INSIDE_RADIUS = 3;

/** Covered pixels whose (2r+1)^2 neighbourhood is covered and holds one semantic id only. */
export function insideIdentity(id: DecodedTarget, covered: Uint8Array, r: number): Uint8Array {
  const { width, height, channels } = id;
  const out = new Uint8Array(width * height);
  for (let y = r; y < height - r; y++) {
    for (let x = r; x < width - r; x++) {
      const own = Math.round(id.data[(y * width + x) * channels]!);
      let same = true;
      for (let dy = -r; dy <= r && same; dy++)
        for (let dx = -r; dx <= r && same; dx++) {
          const j = (y + dy) * width + x + dx;
          same = covered[j] === 1 && Math.round(id.data[j * channels]!) === own;
        }
      if (same) out[y * width + x] = 1;
    }
  }
  return out;
}

/**
 * Distance of a colour from its identity bundle: the largest channel difference to the bundle
 * colour times the scale in `range` that fits best (grass varies by moisture within its range).
 */
export function bundleColourError(colour: readonly number[], bundle: readonly number[], range: readonly [number, number] = [1, 1]): number {
  const dot = (a: readonly number[], b: readonly number[]) => a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;
  const s = Math.min(range[1], Math.max(range[0], dot(colour, bundle) / dot(bundle, bundle)));
  return Math.max(...[0, 1, 2].map((c) => Math.abs(colour[c]! - s * bundle[c]!)));
}

/**
 * Inside each identity, the colour and roughness read back from the lit material are that
 * identity's response bundle (no stripe painted into the shore, no baked lighting, the seabed
 * its substrate's colour and roughness), and the terrain emits nothing (the water owner, not a
 * cyan seabed, supplies shallow-water transport).
 */
function bundleMetrics(
  inputs: MetricInputs,
  out: MetricSet,
  id: DecodedTarget,
  covered: Uint8Array,
  byName: Map<string, DecodedTarget>,
): void {
  const inside = insideIdentity(id, covered, INSIDE_RADIUS);
  const colour = byName.get('colour')!;
  const rough = byName.get('roughness')!;
  const probe = byName.get('weight-probe')!;
  let colourError = 0;
  let roughError = 0;
  let metalError = 0;
  let pixels = 0;
  for (let i = 0; i < inside.length; i++) {
    if (!inside[i]) continue;
    const k = Math.round(id.data[i * id.channels]!);
    const b = TERRAIN_IDENTITIES[k];
    if (!b) return out.missing('terrain.bundle-colour-max-error', `semantic id ${k} read back names no identity`);
    const c = [0, 1, 2].map((j) => colour.data[i * colour.channels + j]!);
    colourError = Math.max(colourError, bundleColourError(c, b.colour, k === 0 ? GRASS_MOISTURE_RANGE : [1, 1]));
    roughError = Math.max(roughError, Math.abs(rough.data[i * rough.channels]! - b.roughness));
    metalError = Math.max(metalError, Math.abs(probe.data[i * probe.channels + 2]! - b.metalness));
    pixels++;
  }
  const src = `over ${pixels} pixels at least ${INSIDE_RADIUS} px inside one semantic id, against the identity's Authored response bundle, ${inputs.adapter}`;
  out.put(
    'terrain.bundle-colour-max-error',
    pixels ? colourError : NaN,
    'linear colour',
    'Measured',
    `max channel |colour readback - bundle colour| (grass scaled within its moisture range ${GRASS_MOISTURE_RANGE.join('-')}) ${src}`,
  );
  out.put(
    'terrain.bundle-roughness-max-error',
    pixels ? roughError : NaN,
    'roughness',
    'Measured',
    `max |roughness readback - bundle roughness| ${src}`,
  );
  out.put(
    'terrain.bundle-metalness-max-error',
    pixels ? metalError : NaN,
    'metalness',
    'Measured',
    `max |metalness property readback - bundle metalness endpoint| ${src}`,
  );
  blendMetrics(inputs, out, id, covered, colour, rough);
  const e = maskedMax(byName.get('emission')!, covered);
  out.put(
    'terrain.emission-max',
    e.maxChannel,
    'scene-linear radiance',
    'Measured',
    `max RGB of the terrain material's emissive property read back over ${e.pixels} covered pixels, ${inputs.adapter}`,
  );
}

/**
 * The weight w of identity a against b at a transition pixel, from its colour readback projected on
 * the segment between the two bundle colours, and how far the colour lies off that segment.
 */
export function transitionWeight(colour: readonly number[], a: readonly number[], b: readonly number[]): { w: number; residual: number } {
  const d = [0, 1, 2].map((c) => a[c]! - b[c]!);
  const len2 = d[0]! ** 2 + d[1]! ** 2 + d[2]! ** 2;
  if (len2 === 0) throw new RangeError('the two bundle colours are equal: no weight can be read from colour');
  const w = [0, 1, 2].reduce((s, c) => s + (colour[c]! - b[c]!) * d[c]!, 0) / len2;
  const residual = Math.max(...[0, 1, 2].map((c) => Math.abs(colour[c]! - (b[c]! + w * d[c]!))));
  return { w, residual };
}

/** A transition pixel's colour must lie this close to the segment between its two bundles (8 half-float steps), else a third identity takes part. */
const SEGMENT_RESIDUAL = 0.002;

/**
 * Identity transitions blend alpha = roughness^2, then sqrt: at every pixel whose 3x3
 * neighbourhood holds exactly two identities (grass left out: its colour varies by moisture), the
 * weight read from the colour readback gives the Derived roughness sqrt(w r_a^2 + (1 - w) r_b^2)
 * that the roughness readback must show. Colour and roughness read the same weights.
 */
function blendMetrics(
  inputs: MetricInputs,
  out: MetricSet,
  id: DecodedTarget,
  covered: Uint8Array,
  colour: DecodedTarget,
  rough: DecodedTarget,
): void {
  const { width, height } = id;
  const idAt = (x: number, y: number) => Math.round(id.data[(y * width + x) * id.channels]!);
  let worst = 0;
  let offSegment = 0;
  let transitions = 0;
  let pixels = 0;
  for (let y = 1; y < height - 1; y++) {
    for (let x = 1; x < width - 1; x++) {
      const ids = new Set<number>();
      let all = true;
      for (let dy = -1; dy <= 1; dy++)
        for (let dx = -1; dx <= 1; dx++) {
          all &&= covered[(y + dy) * width + x + dx] === 1;
          ids.add(idAt(x + dx, y + dy));
        }
      if (!all || ids.size !== 2 || ids.has(0)) continue;
      const [a, b] = [...ids].map((k) => TERRAIN_IDENTITIES[k]);
      if (!a || !b) continue;
      const i = y * width + x;
      const c = [0, 1, 2].map((j) => colour.data[i * colour.channels + j]!);
      const { w, residual } = transitionWeight(c, a.colour, b.colour);
      if (w < 0.05 || w > 0.95) continue;
      // Normalized weights put a two-identity colour on the segment between the bundles.
      offSegment = Math.max(offSegment, residual);
      transitions++;
      if (residual > SEGMENT_RESIDUAL) continue;
      const derived = Math.sqrt(w * a.roughness ** 2 + (1 - w) * b.roughness ** 2);
      worst = Math.max(worst, Math.abs(rough.data[i * rough.channels]! - derived));
      pixels++;
    }
  }
  out.put(
    'terrain.transition-off-segment-max',
    transitions ? offSegment : NaN,
    'linear colour',
    'Measured',
    `max channel distance of the colour readback from the segment between its two bundle colours, over ${transitions} two-identity transition pixels (grass left out, 0.05 <= w <= 0.95): weights that do not sum to 1 leave it, ${inputs.adapter}`,
  );
  out.put(
    'terrain.blend-alpha-max-error',
    pixels ? worst : NaN,
    'roughness',
    'Measured',
    `max |roughness readback - Derived sqrt(w r_a^2 + (1 - w) r_b^2)| with w read from the colour readback, over ${pixels} two-identity transition pixels (grass left out, colour within ${SEGMENT_RESIDUAL} of the bundle segment, 0.05 <= w <= 0.95), ${inputs.adapter}`,
  );
}
