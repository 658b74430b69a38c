import type { MetricValue } from '../../schemas/bundle-files.js';
import type { BootstrapCi } from '../stats/statistics.js';
import type { TimingAnalysis } from '../run/timing-analysis.js';
import type { MetricSet } from './metric-set.js';

function interval(ci: BootstrapCi, source: string): NonNullable<MetricValue['ci']> {
  return {
    low: { value: ci.low, unit: 'ms', label: 'Measured', source },
    high: { value: ci.high, unit: 'ms', label: 'Measured', source },
    confidence: { value: ci.confidence, unit: 'probability', label: 'Authored', source: 'manifest framePolicy confidence' },
  };
}

/** Per-arm medians and, for each paired group, the median delta with its bootstrap CI. */
export function timingMetrics(timing: TimingAnalysis, adapter: string, set: MetricSet): void {
  for (const arm of timing.arms) {
    if (!arm.summary) {
      set.missing(`timing.${arm.name}.p50`, 'no frame of this arm produced a GPU timestamp');
      continue;
    }
    const { p50, medianCi, n } = arm.summary;
    const src = `median GPU timestamp time per frame of arm ${arm.name} over ${n} frames, seeded percentile bootstrap, ${adapter}`;
    set.put(`timing.${arm.name}.p50`, p50, 'ms', 'Measured', src, Number.isFinite(medianCi.low) ? interval({ ...medianCi, estimate: p50, iterations: 0, n }, src) : undefined);
  }
  for (const g of timing.groups) {
    if (g.baseline === null) continue;
    const key = `timing.${g.metric}`;
    if (!g.ci) {
      set.missing(key, 'no complete timestamp pair was measured');
      continue;
    }
    const src = `median of ${g.n} paired ABBA deltas (${g.candidate} - ${g.baseline}), seeded percentile bootstrap, ${adapter}`;
    set.put(key, g.ci.estimate, 'ms', 'Measured', src, interval(g.ci, src));
  }
}
