import type { MetricSet } from '../../mechanisms/shared/metric-set.js';
import type { Measurement } from '../measurement.js';
import { quantileInterval } from '../stats/quantile-interval.js';

/**
 * Whole-frame p95 of one arm, requested by a gate as `timing.<arm>.p95` (GPU timestamp time per
 * frame: decided on hardware adapters only, like every `timing.` metric) or `cpu.<arm>.p95` (the
 * page's wall time of the draw call, encoding and submission: CPU time on any adapter, never a GPU
 * timing). Each with its order-statistic confidence interval at the manifest's confidence; a p95
 * whose upper bound needs more frames than were measured is missing, with the count it needs.
 */
const KEY = /^(timing|cpu)\.([a-z0-9-]+)\.p95$/;

export function frameQuantileMetrics(m: Measurement, requested: readonly string[], adapter: string, out: MetricSet): void {
  const confidence = m.stop.policy.confidence;
  for (const key of new Set(requested)) {
    const match = KEY.exec(key);
    if (!match) continue;
    const [, kind, arm] = match as unknown as [string, 'timing' | 'cpu', string];
    const frames = m.samples.filter((s) => s.arm === arm);
    const values = kind === 'cpu' ? frames.map((s) => s.cpuMs) : frames.flatMap((s) => (s.gpuMs === null ? [] : [s.gpuMs]));
    const what = kind === 'cpu' ? 'CPU wall time of the draw call (encoding and submission)' : 'GPU timestamp time';
    if (values.length === 0) {
      out.missing(key, `no frame of arm ${arm} has a ${what}`);
      continue;
    }
    const ci = quantileInterval(values, 0.95, confidence);
    if (!Number.isFinite(ci.high)) {
      out.missing(
        key,
        `p95 ${Number(ci.estimate.toPrecision(6))} ms over ${ci.n} frames has no upper ${Math.round(confidence * 100)}% bound: it needs at least ${Math.ceil(Math.log((1 - confidence) / 2) / Math.log(0.95))} frames`,
      );
      continue;
    }
    const src = `p95 of the ${what} per frame of arm ${arm} over ${ci.n} frames, order-statistic interval (Conover 1999), ${adapter}`;
    const bound = (value: number) => ({ value, unit: 'ms', label: 'Measured' as const, source: src });
    out.put(key, ci.estimate, 'ms', 'Measured', src, {
      // Frame times are never negative: 0 bounds a lower side that has too few frames of its own.
      low: bound(Number.isFinite(ci.low) ? ci.low : 0),
      high: bound(ci.high),
      confidence: { value: confidence, unit: 'probability', label: 'Authored', source: 'manifest framePolicy confidence' },
    });
  }
}
