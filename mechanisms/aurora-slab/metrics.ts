import { lumaOf, maskedMean, maskMismatches } from '../../server/image/bands.js';
import { mean, quantile } from '../../server/stats/statistics.js';
import { luminances } from '../shared/decoded-target.js';
import { BUILT_FACTS } from '../shared/facts.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView, seedValues } from '../shared/metric-set.js';
import { is, pipelineViolations } from '../shared/pipeline-rules.js';
import { compositionMetrics } from './composition-metrics.js';
import { elevationDeg, type RasterCamera, rasterRay, rayOrigin, slabInterval, type Vec3 } from './derived.js';
import { marchDiagnosticMetrics } from './diagnostic-metrics.js';

/** Rays below this elevation (degrees above the horizontal) form the near-horizontal band. */
export const HORIZON_BAND_DEG = 8;

/** Brightness must not depend on ray-step count: compare the screen steps with each reference count. */
export function auroraSlabMetrics(inputs: MetricInputs, out: MetricSet): void {
  if (inputs.manifest.graph.kind !== 'aurora-slab') return;
  stepMetrics(inputs, out);
  geometryMetrics(inputs, out);
  auroraPassMetrics(inputs, out);
  const geometry = slabGeometry(inputs);
  marchDiagnosticMetrics(inputs, out, geometry);
  compositionMetrics(inputs, out, geometry);
}

/** The curtain's pass (screen or probe material): additive, depth test and depth write off, from the GPU pipeline it was drawn with. */
export function auroraPassMetrics(inputs: MetricInputs, out: MetricSet): void {
  const f = primaryFacts(inputs);
  const n = f['drawn.aurora.passes'] ?? 0;
  const bad = pipelineViolations(f, 'drawn.aurora', n, [
    ['blend-additive', is(1)],
    ['depth-write', is(0)],
    ['depth-test', is(0)],
  ]);
  if (!bad) out.missing('aurora.pass-violations', 'no pipeline descriptor was recorded for the curtain');
  else
    out.put(
      'aurora.pass-violations',
      bad.length,
      'violations',
      'Measured',
      `GPU pipeline descriptors of the ${n} render objects of the curtain against additive blend, no depth test, no depth write${bad.length ? `: ${bad.join(', ')}` : ''}, ${inputs.adapter}`,
    );
}

function stepMetrics(inputs: MetricInputs, out: MetricSet): void {
  if (inputs.manifest.graph.kind !== 'aurora-slab') return;
  const base = primaryView(inputs, 'hdr');
  const refs = inputs.manifest.graph.referenceSteps.map((n) => ({ n, t: primaryView(inputs, `hdr-steps-${n}`) }));
  if (!base || refs.some((r) => !r.t)) {
    out.missing('aurora.step-mean-relative-change', 'step-count readbacks missing');
    out.missing('aurora.step-p95-relative-change', 'step-count readbacks missing');
    return;
  }
  const y0 = luminances(base);
  const steps = inputs.manifest.graph.steps;
  const worst = (stat: (v: number[]) => number) =>
    Math.max(
      ...refs.map((r) => {
        const ref = stat(luminances(r.t!));
        return Math.abs(stat(y0) - ref) / Math.max(Math.abs(ref), 1e-12);
      }),
    );
  const against = refs.map((r) => r.n).join(', ');
  out.put(
    'aurora.step-mean-relative-change',
    worst(mean),
    'relative change',
    'Measured',
    `max |mean L(${steps}) - mean L(N)| / mean L(N) over N in {${against}}, HDR luminance readback, ${inputs.adapter}`,
  );
  out.put(
    'aurora.step-p95-relative-change',
    worst((v) => quantile(v, 0.95)),
    'relative change',
    'Measured',
    `max |p95 L(${steps}) - p95 L(N)| / p95 L(N) over N in {${against}}, HDR luminance readback, ${inputs.adapter}`,
  );
}

/**
 * The camera the page built (its basis and FOV, the renderer's own object), the observer height the
 * manifest asks for, and the slab and origin advance from the seed's numbers the manifest states:
 * the analytic hit mask is the seed's slab, not whatever slab the page happened to build.
 */
export function slabGeometry(
  inputs: MetricInputs,
): { cam: Omit<RasterCamera, 'width' | 'height'>; observer: Vec3; advance: number; lower: Vec3; upper: Vec3 } | string {
  const g = inputs.manifest.graph;
  if (g.kind !== 'aurora-slab') return 'not an aurora-slab graph';
  const facts = primaryFacts(inputs);
  const keys = ['camera-fov-rad'];
  for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) keys.push(`camera-basis-${r}${c}`);
  const absent = keys.find((k) => facts[`built.${k}`] === undefined);
  if (absent) return `the page did not report built.${absent}`;
  const lower = seedValues(inputs, 'slab-lower', 3);
  const upper = seedValues(inputs, 'slab-upper', 3);
  const advance = seedValues(inputs, 'origin-advance', 1);
  const observer = seedValues(inputs, 'observer', 3);
  for (const v of [lower, upper, advance, observer]) if (typeof v === 'string') return v;
  const basis = [0, 1, 2].map((r) => [0, 1, 2].map((c) => facts[`built.camera-basis-${r}${c}`]!));
  return {
    cam: { basis, fovRad: facts[BUILT_FACTS.cameraFovRad]! },
    // The seed's anchor in x and z; its height is the graph's (the seed's 10 by default, moved by the inside-slab extreme).
    observer: [(observer as number[])[0]!, g.observerHeight, (observer as number[])[2]!],
    advance: (advance as number[])[0]!,
    lower: lower as Vec3,
    upper: upper as Vec3,
  };
}

/** Hit mask vs the analytic slab interval, and the near-horizontal band, per pixel from the built camera. */
function geometryMetrics(inputs: MetricInputs, out: MetricSet): void {
  const mask = primaryView(inputs, 'hit-mask');
  const hdr = primaryView(inputs, 'hdr');
  const g = slabGeometry(inputs);
  const keys = ['aurora.hit-mask-mismatch-fraction', 'aurora.horizon-band-ratio'];
  if (!mask || !hdr || typeof g === 'string') {
    for (const k of keys) out.missing(k, !mask || !hdr ? 'hit-mask or hdr readback missing' : (g as string));
    return;
  }
  const cam: RasterCamera = { ...g.cam, width: mask.width, height: mask.height };
  const n = mask.width * mask.height;
  const expected: boolean[] = new Array(n);
  const elevation = new Float64Array(n);
  for (let y = 0; y < mask.height; y++) {
    for (let x = 0; x < mask.width; x++) {
      const dir = rasterRay(cam, x, y);
      expected[y * mask.width + x] = slabInterval(rayOrigin(g.observer, dir, g.advance), dir, g.lower, g.upper).hit;
      elevation[y * mask.width + x] = elevationDeg(dir);
    }
  }
  const measured = Float64Array.from({ length: n }, (_, i) => mask.data[i * mask.channels]!);
  const mismatches = maskMismatches(measured, expected);
  const hits = expected.filter(Boolean).length;
  out.put(
    'derived.aurora-hit-pixels',
    hits,
    'pixels',
    'Derived',
    `pixels whose ray (built camera basis and FOV, observer (${g.observer.join(', ')}) advanced ${g.advance}) meets the seed's slab [${g.lower.join(', ')}]..[${g.upper.join(', ')}] with entry > 0 and entry < exit, slab-method intersection in float64`,
  );
  out.put(
    'aurora.hit-mask-mismatch-fraction',
    mismatches / n,
    'fraction of pixels',
    'Measured',
    `${mismatches} of ${n} pixels where the page's hit-mask readback (> 0.5) disagrees with the analytic slab intersection (${hits} Derived hit pixels), ${inputs.adapter}`,
  );

  const luma = lumaOf(hdr);
  const band = Array.from(elevation, (e) => e >= 0 && e < HORIZON_BAND_DEG);
  const above = Array.from(elevation, (e) => e >= HORIZON_BAND_DEG);
  const bandMean = maskedMean(luma, band);
  const aboveMean = maskedMean(luma, above);
  const src = `mean HDR luminance of pixels whose ray elevation is in [0, ${HORIZON_BAND_DEG}) deg (${band.filter(Boolean).length} px) / mean over elevation >= ${HORIZON_BAND_DEG} deg (${above.filter(Boolean).length} px), elevations Derived from the built camera, ${inputs.adapter}`;
  if (!Number.isFinite(bandMean) || !(aboveMean > 0))
    out.missing('aurora.horizon-band-ratio', `no near-horizontal pixels or no radiance above them (${src})`);
  else out.put('aurora.horizon-band-ratio', bandMean / aboveMean, 'ratio', 'Measured', src);
}
