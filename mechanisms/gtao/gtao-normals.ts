import { channelPlane, localVariance } from '../../server/image/ao-measures.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { probesOf, regionPixels } from './gtao-probes.js';
import { AO_REGION, AO_VIEW } from './probe-views.js';

/** Window radius of the high-frequency variance: a 5x5 window spans a facet of the coarse sphere. */
const VARIANCE_RADIUS = 2;

/**
 * Faceting: the high-frequency variance of the visibility over smooth-shaded curved surfaces, the
 * primary arm against the comparison baseline (the same scene and camera, its own normal source),
 * both over the primary's curved pixels away from their silhouettes.
 */
export function gtaoNormalSourceMetrics(inputs: MetricInputs, out: MetricSet): void {
  const baseline = inputs.manifest.comparison?.baseline.name;
  if (!baseline) return;
  const p = probesOf(inputs, inputs.primary);
  if (typeof p === 'string') return;
  const curved = regionPixels(p, AO_REGION.curved, 1);
  const own = localVariance(p.visibility, curved, VARIANCE_RADIUS);
  if (own.pixels === 0) return;
  const key = 'ao.curved-variance-ratio';
  const other = inputs.targets.get(`${baseline}.${AO_VIEW.visibility}`);
  if (!other) return out.missing(key, `readback ${baseline}.${AO_VIEW.visibility} missing`);
  const base = localVariance(channelPlane(other, 0), curved, VARIANCE_RADIUS);
  const what = `high-frequency variance (mean squared deviation from the ${2 * VARIANCE_RADIUS + 1}x${2 * VARIANCE_RADIUS + 1} window mean, windows inside the curved surface) over ${own.pixels} smooth-shaded curved pixels`;
  out.put('ao.curved-variance', own.variance, 'visibility^2', 'Measured', `${what}, arm ${inputs.primary}, ${inputs.adapter}`);
  out.put('ao.curved-variance-baseline', base.variance, 'visibility^2', 'Measured', `${what}, arm ${baseline}, ${inputs.adapter}`);
  if (base.variance > 0)
    out.put(
      key,
      own.variance / base.variance,
      'ratio',
      'Measured',
      `${inputs.primary} / ${baseline} variance = ${own.variance.toExponential(3)} / ${base.variance.toExponential(3)}, ${inputs.adapter}`,
    );
  else out.missing(key, `the ${baseline} visibility has no high-frequency variance over the curved surface`);
}
