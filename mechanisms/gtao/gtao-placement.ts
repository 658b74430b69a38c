import {
  and,
  count,
  luminancePlane,
  type Mask,
  maskedStats,
  maskInRange,
  maskWhere,
  occlusionFootprint,
  relativeChange,
} from '../../server/image/ao-measures.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { type AoProbes, describeMask, probesOf, receiverBand, regionPixels } from './gtao-probes.js';
import { AO_REGION, AO_VIEW } from './probe-views.js';

/** Occluded: where the visibility the materials receive is below this, AO has something to change. */
const OCCLUDED_BELOW = 0.9;
/** Receiver pixels this close (world units) to an occluder are the contact band. */
const CONTACT_WITHIN = 0.15;
/** The footprint is measured out to this distance from occluders. */
const FOOTPRINT_WITHIN = 1.5;
const AUTHORED = 'Authored here';

/**
 * Where AO lands: direct light and emission untouched (AO on vs off), sky and open receivers at
 * full visibility, contact darkened, screen-UV sampling independent of mesh UVs, transparent
 * materials outside the context, and a footprint that does not depend on the viewport's aspect.
 */
export function gtaoPlacementMetrics(inputs: MetricInputs, out: MetricSet): void {
  const graph = inputs.manifest.graph;
  if (graph.kind !== 'gtao') return;
  const p = probesOf(inputs, inputs.primary);
  if (typeof p === 'string') {
    for (const key of ['ao.sky-visibility-min', 'ao.open-visibility-mean', 'ao.contact-delta', 'ao.placement-relative-change'])
      out.missing(key, `readback ${p} missing: arm ${inputs.primary} built no AO visibility`);
    return;
  }
  const src = (what: string) => `${what}, arm ${inputs.primary}, ${inputs.adapter}`;

  // Sky: GTAO discards depth >= 1 and its target is cleared to 1. Eroded so filtered edges stay out.
  const sky = regionPixels(p, AO_REGION.sky, 2);
  const skyStats = maskedStats(p.visibility, sky);
  if (skyStats.n === 0) out.missing('ao.sky-visibility-min', 'no sky pixel two pixels away from geometry');
  else
    out.put(
      'ao.sky-visibility-min',
      skyStats.min,
      'visibility',
      'Measured',
      src(`minimum visibility over ${skyStats.n} sky pixels (eroded 2 px from geometry), mean ${skyStats.mean.toFixed(4)}`),
    );

  // Open receiver: nothing within two radii.
  const open = receiverBand(p, 2 * graph.radius, Infinity, 2);
  const openStats = maskedStats(p.visibility, open);
  if (openStats.n === 0)
    out.missing('ao.open-visibility-mean', `no receiver pixel farther than 2 * radius = ${2 * graph.radius} from every occluder`);
  else {
    out.put(
      'ao.open-visibility-mean',
      openStats.mean,
      'visibility',
      'Measured',
      src(`mean visibility over ${openStats.n} receiver pixels farther than 2 * radius (${2 * graph.radius}) from any occluder`),
    );
    out.put(
      'ao.open-visibility-min',
      openStats.min,
      'visibility',
      'Measured',
      src(`minimum visibility over the same ${openStats.n} open receiver pixels`),
    );
  }

  // Contact: open minus the contact band.
  const contact = receiverBand(p, 0, CONTACT_WITHIN, 1);
  const contactStats = maskedStats(p.visibility, contact);
  if (contactStats.n === 0 || openStats.n === 0)
    out.missing('ao.contact-delta', `needs contact (${contactStats.n}) and open (${openStats.n}) receiver pixels`);
  else
    out.put(
      'ao.contact-delta',
      openStats.mean - contactStats.mean,
      'visibility',
      'Measured',
      src(
        `mean open-receiver visibility ${openStats.mean.toFixed(4)} minus mean over ${contactStats.n} receiver pixels within ${CONTACT_WITHIN} of an occluder ${contactStats.mean.toFixed(4)} (band ${AUTHORED})`,
      ),
    );

  placementChange(inputs, p, out);
  scrambledUv(inputs, p, out);
  aspectFootprint(inputs, p, out);
}

/** AO on (primary) vs AO off (comparison baseline) on occluded pixels, by surface kind. */
function placementChange(inputs: MetricInputs, p: AoProbes, out: MetricSet): void {
  const offArm = inputs.manifest.comparison?.baseline.name;
  const on = inputs.targets.get(`${inputs.primary}.${AO_VIEW.hdr}`);
  const off = offArm ? inputs.targets.get(`${offArm}.${AO_VIEW.hdr}`) : undefined;
  if (!on || !off) {
    out.missing(
      'ao.placement-relative-change',
      offArm ? `readback ${offArm}.hdr missing` : 'needs a comparison whose baseline is the AO-off graph',
    );
    return;
  }
  const lumOn = luminancePlane(on);
  const lumOff = luminancePlane(off);
  const occluded = maskWhere(p.visibility, (v) => v < OCCLUDED_BELOW);
  const measure = (key: string, mask: Mask, what: string) => {
    const n = count(mask);
    if (n === 0) {
      out.missing(key, `no ${what} pixel with visibility below ${OCCLUDED_BELOW}: the test has nothing AO could change`);
      return;
    }
    out.put(
      key,
      relativeChange(lumOn, lumOff, mask),
      'relative',
      'Measured',
      `sum |Y(${inputs.primary}) - Y(${offArm})| / sum Y(${offArm}) over ${n} ${what} pixels whose AO visibility is below ${OCCLUDED_BELOW} (threshold ${AUTHORED}), ${inputs.adapter}`,
    );
  };
  const opaque = and(
    occluded,
    and(
      p.surface,
      maskWhere(p.region, (r) => r !== AO_REGION.transparent),
    ),
  );
  measure('ao.placement-relative-change', opaque, 'opaque occluded');
  const transparent = regionPixels(p, AO_REGION.transparent);
  if (count(transparent) > 0) measure('ao.transparent-relative-change', and(occluded, transparent), 'transparent-material occluded');
}

/** The final image with every mesh's uvs scrambled against the same frame with authored uvs. */
function scrambledUv(inputs: MetricInputs, p: AoProbes, out: MetricSet): void {
  const a = inputs.targets.get(`${inputs.primary}.${AO_VIEW.hdr}`);
  const b = inputs.targets.get(`${inputs.primary}.${AO_VIEW.hdrScrambledUv}`);
  if (!a || !b) {
    out.missing('ao.scrambled-uv-change', `readback ${inputs.primary}.${AO_VIEW.hdrScrambledUv} missing`);
    return;
  }
  out.put(
    'ao.scrambled-uv-change',
    relativeChange(luminancePlane(b), luminancePlane(a), p.surface),
    'relative',
    'Measured',
    `sum |Y(scrambled uvs) - Y(authored uvs)| / sum Y over ${describeMask(p.surface, 'non-sky')}, same graph and frame, arm ${inputs.primary}, ${inputs.adapter}`,
  );
}

/**
 * Landscape (primary) against the `portrait` extreme: the occlusion-weighted mean distance from
 * occluders over receiver pixels in the world window both views see.
 */
function aspectFootprint(inputs: MetricInputs, p: AoProbes, out: MetricSet): void {
  const key = 'ao.aspect-footprint-difference';
  const q = probesOf(inputs, 'x-portrait');
  if (typeof q === 'string') {
    out.missing(key, `readback ${q} missing: declare an extreme 'portrait' with resolution 'transpose'`);
    return;
  }
  const band = (x: AoProbes) => receiverBand(x, 0, FOOTPRINT_WITHIN, 1);
  const range = (x: AoProbes, plane: 'worldX' | 'worldZ') => {
    const s = maskedStats(x[plane], band(x));
    return [s.min, s.max] as const;
  };
  const [ax0, ax1] = range(p, 'worldX');
  const [bx0, bx1] = range(q, 'worldX');
  const [az0, az1] = range(p, 'worldZ');
  const [bz0, bz1] = range(q, 'worldZ');
  const x0 = Math.max(ax0, bx0);
  const x1 = Math.min(ax1, bx1);
  const z0 = Math.max(az0, bz0);
  const z1 = Math.min(az1, bz1);
  if (!(x1 > x0 && z1 > z0)) {
    out.missing(key, 'the landscape and portrait views share no receiver window near an occluder');
    return;
  }
  const inWindow = (x: AoProbes) => and(band(x), and(maskInRange(x.worldX, x0, x1), maskInRange(x.worldZ, z0, z1)));
  const fa = occlusionFootprint(p.visibility, p.distance, inWindow(p), FOOTPRINT_WITHIN);
  const fb = occlusionFootprint(q.visibility, q.distance, inWindow(q), FOOTPRINT_WITHIN);
  if (!(fa.footprint > 0) || !Number.isFinite(fb.footprint)) {
    out.missing(key, `no occlusion in the shared window (landscape ${fa.pixels} px, portrait ${fb.pixels} px)`);
    return;
  }
  out.put(
    'ao.footprint-landscape',
    fa.footprint,
    'world units',
    'Measured',
    `occlusion-weighted mean distance from occluders over ${fa.pixels} receiver pixels of arm ${inputs.primary} in world window x [${x0.toFixed(2)}, ${x1.toFixed(2)}], z [${z0.toFixed(2)}, ${z1.toFixed(2)}], ${inputs.adapter}`,
  );
  out.put(
    'ao.footprint-portrait',
    fb.footprint,
    'world units',
    'Measured',
    `the same over ${fb.pixels} receiver pixels of arm x-portrait (${q.visibility.width}x${q.visibility.height}), ${inputs.adapter}`,
  );
  out.put(
    key,
    Math.abs(fa.footprint - fb.footprint) / fa.footprint,
    'relative',
    'Measured',
    `|footprint(landscape) - footprint(portrait)| / footprint(landscape) = |${fa.footprint.toFixed(4)} - ${fb.footprint.toFixed(4)}| / ${fa.footprint.toFixed(4)}, ${inputs.adapter}`,
  );
}
