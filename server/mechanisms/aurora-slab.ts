import { mean, quantile } from '../stats/statistics.js';
import { luminances } from './decoded-target.js';
import { primaryView, type MetricInputs, type MetricSet } from './metric-set.js';

/** Brightness must not depend on ray-step count: compare the screen steps with each reference count. */
export function auroraSlabMetrics(inputs: MetricInputs, out: MetricSet): void {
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
    Math.max(...refs.map((r) => {
      const ref = stat(luminances(r.t!));
      return Math.abs(stat(y0) - ref) / Math.max(Math.abs(ref), 1e-12);
    }));
  const against = refs.map((r) => r.n).join(', ');
  out.put('aurora.step-mean-relative-change', worst(mean), 'relative change', 'Measured', `max |mean L(${steps}) - mean L(N)| / mean L(N) over N in {${against}}, HDR luminance readback, ${inputs.adapter}`);
  out.put('aurora.step-p95-relative-change', worst((v) => quantile(v, 0.95)), 'relative change', 'Measured', `max |p95 L(${steps}) - p95 L(N)| / p95 L(N) over N in {${against}}, HDR luminance readback, ${inputs.adapter}`);
}
