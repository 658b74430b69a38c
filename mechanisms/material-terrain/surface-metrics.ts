import type { DecodedTarget } from '../shared/decoded-target.js';
import { fact } from '../shared/material-common.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { facetOf, fitFacetPlane } from './facets.js';
import { MATERIAL_TERRAIN_FACTS } from './facts.js';
import { TERRAIN_IDENTITIES } from './identities.js';

/** A pixel is inside a filtered transition when some weight lies within (0.02, 0.98): min(w, 1 - w) above 0.02 (half-float weights: 0 and 1 are exact). */
const PARTIAL = 0.02;
/** The projected footprint of a filtered step: smoothstep(edge - fwidth, edge + fwidth) spans at most sqrt(2) px each side; 2 px Chebyshev covers it. */
const FOOTPRINT_PX = 2;

export const SURFACE_METRICS = [
  'terrain.partial-weights-beyond-footprint',
  'terrain.excluded-reef-max-weight',
  'terrain.caster-surface-height-max-diff',
  'terrain.surface-height-max-error',
  'terrain.normal-from-height-max-error',
  'terrain.cliff-facet-normal-max-excess',
];

/** Whether a pixel within `r` (Chebyshev) of (x, y) holds another semantic id. */
function nearIdChange(id: DecodedTarget, x: number, y: number, r: number): boolean {
  const own = Math.round(id.data[(y * id.width + x) * id.channels]!);
  for (let dy = -r; dy <= r; dy++)
    for (let dx = -r; dx <= r; dx++) {
      const [u, v] = [x + dx, y + dy];
      if (u < 0 || v < 0 || u >= id.width || v >= id.height) continue;
      if (Math.round(id.data[(v * id.width + u) * id.channels]!) !== own) return true;
    }
  return false;
}

/** receivedShadowPositionNode of the built material, a fact needing no readback. */
export function receivedShadowMetric(inputs: MetricInputs, out: MetricSet): void {
  const set = fact(inputs, MATERIAL_TERRAIN_FACTS.receivedShadowPositionSet);
  if (set === undefined) out.missing('terrain.received-shadow-position-set', 'the page did not report receivedShadowPositionNode');
  else
    out.put(
      'terrain.received-shadow-position-set',
      set,
      'flag',
      'Measured',
      "1 when the built terrain material's receivedShadowPositionNode is not null",
    );
}

/**
 * The weights, exclusion and displacement of the terrain surface: partial identity weights only
 * within one projected footprint of a semantic-id change (the transition width comes from the
 * footprint), no reef weight inside the Authored hard exclusion, the caster geometry of the shadow
 * pass at the visible displaced height and the displaced surface at the field's elevation in metres.
 */
export function terrainSurfaceMetrics(
  inputs: MetricInputs,
  out: MetricSet,
  id: DecodedTarget,
  covered: Uint8Array,
  byName: Map<string, DecodedTarget>,
): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-terrain') return;
  const probe = byName.get('weight-probe')!;
  const { width, height } = id;
  let partial = 0;
  let beyond = 0;
  let reefMax = 0;
  let excludedPixels = 0;
  const [from, to] = g.reefExclusionMeters ?? [0, -1];
  for (let y = 0; y < height; y++)
    for (let x = 0; x < width; x++) {
      const i = y * width + x;
      if (!covered[i]) continue;
      if (probe.data[i * probe.channels]! > PARTIAL) {
        partial++;
        if (!nearIdChange(id, x, y, FOOTPRINT_PX)) beyond++;
      }
      // Pixel centre in metres from the plate centre along x (the top-down camera spans the plate).
      const xm = ((x + 0.5) / width - 0.5) * g.extentMeters;
      const half = g.extentMeters / width / 2;
      if (xm - half >= from && xm + half <= to) {
        reefMax = Math.max(reefMax, probe.data[i * probe.channels + 1]!);
        excludedPixels++;
      }
    }
  out.put(
    'terrain.partial-weights-beyond-footprint',
    partial ? beyond / partial : 0,
    'fraction',
    'Measured',
    `fraction of ${partial} pixels with an identity weight in (${PARTIAL}, ${1 - PARTIAL}) that lie farther than ${FOOTPRINT_PX} px from a semantic-id change (${beyond}), weights read back from the lit material, ${inputs.adapter}`,
  );
  if (g.reefExclusionMeters === undefined || excludedPixels === 0)
    out.missing('terrain.excluded-reef-max-weight', 'the manifest authors no reef exclusion covering a whole pixel');
  else
    out.put(
      'terrain.excluded-reef-max-weight',
      reefMax,
      'weight',
      'Measured',
      `max reef weight read back over the ${excludedPixels} pixels wholly inside the Authored exclusion x in [${from}, ${to}] m, ${inputs.adapter}`,
    );

  const [caster, elevation] = [byName.get('caster-height')!, byName.get('elevation')!];
  let casterDiff = 0;
  let surfaceErr = 0;
  let pixels = 0;
  for (let i = 0; i < covered.length; i++) {
    if (!covered[i]) continue;
    const s = elevation.data[i * elevation.channels + 1]!;
    casterDiff = Math.max(casterDiff, Math.abs(caster.data[i * caster.channels]! - s));
    surfaceErr = Math.max(surfaceErr, Math.abs(s - elevation.data[i * elevation.channels]!));
    pixels++;
  }
  out.put(
    'terrain.caster-surface-height-max-diff',
    casterDiff,
    'm',
    'Measured',
    `max |caster height - visible surface height| over ${pixels} pixels: the caster drawn through r185's shadow-pass override (castShadowPositionNode, else positionNode), the surface through the lit material, world z x metersPerWorldUnit ${g.metersPerWorldUnit}, ${inputs.adapter}`,
  );
  out.put(
    'terrain.surface-height-max-error',
    surfaceErr,
    'm',
    'Measured',
    `max |displaced surface height - field elevation| over ${pixels} pixels (world z x metersPerWorldUnit ${g.metersPerWorldUnit} against the per-fragment elevation in metres; ${g.displacementSegments} segments per side), ${inputs.adapter}`,
  );
  normalFromHeight(inputs, out, id, byName.get('normal')!, elevation, g.extentMeters);
  cliffFacets(inputs, out, id, byName.get('normal')!, elevation, g.extentMeters, g.displacementSegments);
}

/** Pixels this far inside one semantic id have one identity normal strength over their central differences. */
const NORMAL_INSIDE_PX = 3;
/** Semantic id of cliff rock, whose normal the geometry owns. */
const CLIFF_ID = TERRAIN_IDENTITIES.findIndex((t) => t.id === 'cliff-rock');

/**
 * The surface-gradient normal from the same height: inside each identity the normal read back
 * (view space, which the top-down camera makes world space) against the Derived
 * normalize(-k de/dx, -k de/dy, 1) of the elevation readback's central differences over two pixels,
 * k the identity's normal strength. Readback rows run top-down, so world +y is one row up.
 */
function normalFromHeight(
  inputs: MetricInputs,
  out: MetricSet,
  id: DecodedTarget,
  normal: DecodedTarget,
  elevation: DecodedTarget,
  extentMeters: number,
): void {
  const { width, height } = id;
  const r = NORMAL_INSIDE_PX;
  const p = extentMeters / width;
  const at = (t: DecodedTarget, x: number, y: number, c = 0) => t.data[(y * width + x) * t.channels + c]!;
  let worst = 0;
  let pixels = 0;
  for (let y = r; y < height - r; y++)
    for (let x = r; x < width - r; x++) {
      if (nearIdChange(id, x, y, r) || Math.round(at(id, x, y)) === CLIFF_ID) continue;
      const k = TERRAIN_IDENTITIES[Math.round(at(id, x, y))]?.normalStrength;
      if (k === undefined) continue;
      const ex = (at(elevation, x + 1, y) - at(elevation, x - 1, y)) / (2 * p);
      const ey = (at(elevation, x, y - 1) - at(elevation, x, y + 1)) / (2 * p);
      const len = Math.hypot(k * ex, k * ey, 1);
      const derived = [(-k * ex) / len, (-k * ey) / len, 1 / len];
      worst = Math.max(worst, ...derived.map((d, c) => Math.abs(at(normal, x, y, c) - d)));
      pixels++;
    }
  out.put(
    'terrain.normal-from-height-max-error',
    pixels ? worst : NaN,
    'normal component',
    'Measured',
    `max component |normal readback - normalize(-k grad e, 1)| with grad e from central differences of the elevation readback (${p} m pixels) and k the identity's Authored normal strength, over ${pixels} pixels at least ${r} px inside one semantic id other than cliff rock, ${inputs.adapter}`,
  );
}

/**
 * Cliff facets survive the material normal: on every facet (triangle of the displaced plate) that
 * lies one projected footprint (FOOTPRINT_PX, beyond any partial weight) inside cliff rock, the normal readback (view space = world space from the
 * top-down camera) against the Derived facet normal normalize(-grad s, 1) of the least-squares
 * plane through the facet's displaced surface-height readback, beyond what half-float rounding of
 * those heights and of the normal (2^-12) can move it. Pixels on a facet diagonal are left out.
 */
function cliffFacets(
  inputs: MetricInputs,
  out: MetricSet,
  id: DecodedTarget,
  normal: DecodedTarget,
  elevation: DecodedTarget,
  extentMeters: number,
  segments: number,
): void {
  const key = 'terrain.cliff-facet-normal-max-excess';
  const { width, height } = id;
  if (width !== height) return out.missing(key, `the facet grid needs a square view of the plate, got ${width}x${height}`);
  const r = FOOTPRINT_PX;
  const p = extentMeters / width;
  const facets = new Map<string, { pixels: number[]; inside: boolean }>();
  for (let y = 0; y < height; y++)
    for (let x = 0; x < width; x++) {
      const f = facetOf(x, y, width, segments);
      if (f === null) continue;
      const inside =
        x >= r &&
        y >= r &&
        x < width - r &&
        y < height - r &&
        Math.round(id.data[(y * width + x) * id.channels]!) === CLIFF_ID &&
        !nearIdChange(id, x, y, r);
      const entry = facets.get(f) ?? { pixels: [], inside: true };
      entry.pixels.push(y * width + x);
      entry.inside &&= inside;
      facets.set(f, entry);
    }
  let worst = Number.NEGATIVE_INFINITY;
  let largest = 0;
  let [count, pixels] = [0, 0];
  for (const { pixels: members, inside } of facets.values()) {
    if (!inside) continue;
    // Metres from the plate centre, y up (rows run top-down).
    const plane = fitFacetPlane(
      members.map((i) => [((i % width) + 0.5) * p, -(Math.floor(i / width) + 0.5) * p, elevation.data[i * elevation.channels + 1]!]),
    );
    if (!plane) continue;
    const [b, c] = plane.slope;
    const len = Math.hypot(b, c, 1);
    const derived = [-b / len, -c / len, 1 / len];
    for (const i of members) {
      const e = Math.max(...derived.map((d, ch) => Math.abs(normal.data[i * normal.channels + ch]! - d)));
      largest = Math.max(largest, e);
      worst = Math.max(worst, e - plane.bound - 2 ** -12);
      pixels++;
    }
    count++;
  }
  if (!count) return out.missing(key, `no facet lies ${r} px inside cliff rock (semantic id ${CLIFF_ID})`);
  out.put(
    key,
    worst,
    'normal component',
    'Measured',
    `max over pixels of |normal readback - Derived facet normal normalize(-grad s, 1)| (largest ${largest.toPrecision(3)}) less its half-float rounding bound, grad s of the least-squares plane through each facet's displaced surface-height readback, ${count} facets (${pixels} pixels, ${segments} segments per side, ${p} m pixels) at least ${r} px inside cliff rock, ${inputs.adapter}`,
  );
}
