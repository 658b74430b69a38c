import { and, channelPlane, count, dilate, localVariance, meanAbsDifference, not } from '../../server/image/ao-measures.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { probesOf, regionPixels } from './gtao-probes.js';
import { AO_REGION, AO_VIEW } from './probe-views.js';

/** Window radius of the high-frequency variance (a 5x5 window spans GTAO's half-resolution grain). */
const VARIANCE_RADIUS = 2;
/** Background pixels this close to a foreground silhouette are where a halo would show. */
const HALO_BAND_PX = 3;

/**
 * Reconstruction: grain of the raw GTAO target against the visibility the materials receive, and
 * cross-edge leakage at foreground silhouettes against the same frame with the foreground hidden.
 */
export function gtaoReconstructionMetrics(inputs: MetricInputs, out: MetricSet): void {
  const p = probesOf(inputs, inputs.primary);
  if (typeof p === 'string') return;
  const arm = inputs.primary;

  const raw = inputs.targets.get(`${arm}.${AO_VIEW.rawVisibility}`);
  if (!raw) out.missing('ao.denoise-variance-ratio', `readback ${arm}.${AO_VIEW.rawVisibility} missing: arm ${arm} has no reconstruction`);
  else {
    // Per surface kind so the windows never straddle a depth or normal edge.
    const surfaces = [AO_REGION.receiver, AO_REGION.occluder].map((r) => regionPixels(p, r));
    const rawPlane = channelPlane(raw, 0);
    const pooled = (plane: typeof rawPlane) => {
      let total = 0;
      let pixels = 0;
      for (const m of surfaces) {
        const v = localVariance(plane, m, VARIANCE_RADIUS);
        if (v.pixels > 0) {
          total += v.variance * v.pixels;
          pixels += v.pixels;
        }
      }
      return { variance: pixels ? total / pixels : NaN, pixels };
    };
    const r = pooled(rawPlane);
    const d = pooled(p.visibility);
    const what = `high-frequency variance (mean squared deviation from the ${2 * VARIANCE_RADIUS + 1}x${2 * VARIANCE_RADIUS + 1} window mean, windows inside one surface kind) over ${r.pixels} pixels`;
    out.put(
      'ao.raw-local-variance',
      r.variance,
      'visibility^2',
      'Measured',
      `${what} of the raw GTAO target sampled with screenUV, arm ${arm}, ${inputs.adapter}`,
    );
    out.put(
      'ao.denoised-local-variance',
      d.variance,
      'visibility^2',
      'Measured',
      `${what} of the reconstructed visibility the materials receive, arm ${arm}, ${inputs.adapter}`,
    );
    if (r.variance > 0)
      out.put(
        'ao.denoise-variance-ratio',
        d.variance / r.variance,
        'ratio',
        'Measured',
        `denoised / raw high-frequency variance = ${d.variance.toExponential(3)} / ${r.variance.toExponential(3)}, arm ${arm}, ${inputs.adapter}`,
      );
    else out.missing('ao.denoise-variance-ratio', 'the raw visibility has no high-frequency variance to reduce');
  }

  const fg = regionPixels(p, AO_REGION.foreground);
  if (count(fg) === 0) return;
  const noFg = inputs.targets.get(`${arm}.${AO_VIEW.visibilityNoForeground}`);
  if (!noFg) {
    out.missing('ao.silhouette-leakage', `readback ${arm}.${AO_VIEW.visibilityNoForeground} missing`);
    return;
  }
  // Background pixels within the band of a silhouette, themselves neither foreground nor sky.
  const band = and(and(dilate(fg, HALO_BAND_PX), not(fg)), p.surface);
  const n = count(band);
  if (n === 0) {
    out.missing('ao.silhouette-leakage', 'no background pixel borders the foreground silhouettes');
    return;
  }
  const leakage = meanAbsDifference(p.visibility, channelPlane(noFg, 0), band);
  const where = `over ${n} background pixels within ${HALO_BAND_PX} px of their silhouettes (band Authored here), same camera and graph, arm ${arm}, ${inputs.adapter}`;
  out.put(
    'ao.silhouette-leakage',
    leakage,
    'visibility',
    'Measured',
    `mean |visibility - visibility with the foreground slats hidden| ${where}`,
  );

  // The same leakage of the raw half-scale target, which reaches the full-resolution pixels through texture filtering alone.
  const rawFiltered = inputs.targets.get(`${arm}.${AO_VIEW.rawVisibility}`);
  const rawNoFg = inputs.targets.get(`${arm}.${AO_VIEW.rawVisibilityNoForeground}`);
  if (!rawFiltered || !rawNoFg) return;
  const rawLeakage = meanAbsDifference(channelPlane(rawFiltered, 0), channelPlane(rawNoFg, 0), band);
  out.put(
    'ao.raw-silhouette-leakage',
    rawLeakage,
    'visibility',
    'Measured',
    `mean |raw GTAO target - the same with the foreground slats hidden|, both sampled with screenUV, ${where}`,
  );
  if (rawLeakage > 0)
    out.put(
      'ao.reconstruction-leakage-ratio',
      leakage / rawLeakage,
      'ratio',
      'Measured',
      `reconstructed / raw silhouette leakage = ${leakage.toExponential(3)} / ${rawLeakage.toExponential(3)}, arm ${arm}, ${inputs.adapter}`,
    );
  else out.missing('ao.reconstruction-leakage-ratio', 'the raw visibility leaks nothing across the silhouettes');
}
