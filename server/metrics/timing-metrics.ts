import type { MetricSet } from '../../mechanisms/shared/metric-set.js';
import type { MetricValue } from '../../schemas/bundle-files.js';
import type { MedianSequenceInterval, TimingAnalysis } from '../measurement.js';

export const SEQUENCE_METHOD = 'time-uniform confidence sequence of the median (Howard & Ramdas 2022), valid at every look';

function interval(ci: MedianSequenceInterval, source: string): NonNullable<MetricValue['ci']> {
  return {
    low: { value: ci.low, unit: 'ms', label: 'Measured', source },
    high: { value: ci.high, unit: 'ms', label: 'Measured', source },
    confidence: { value: ci.confidence, unit: 'probability', label: 'Authored', source: 'manifest framePolicy confidence' },
  };
}

const bounded = (ci: MedianSequenceInterval) => Number.isFinite(ci.low) && Number.isFinite(ci.high);

/**
 * Per-arm medians and, for each paired group, the median round delta, each with its confidence
 * sequence. A median whose sequence is still unbounded is reported missing with its estimate in
 * the reason: a point value alone would let a gate decide on nothing.
 */
export function timingMetrics(timing: TimingAnalysis, adapter: string, set: MetricSet): void {
  const unbounded = (ci: MedianSequenceInterval, units: string) =>
    `its ${Math.round(ci.confidence * 100)}% confidence sequence is still unbounded after ${ci.n} ${units} (median ${Number(ci.estimate.toPrecision(6))} ms): more rounds are needed`;
  for (const arm of timing.arms) {
    const key = `timing.${arm.name}.p50`;
    if (!arm.summary) {
      set.missing(key, 'no frame of this arm produced a GPU timestamp');
      continue;
    }
    const { p50, medianCi, n } = arm.summary;
    if (!bounded(medianCi)) {
      set.missing(key, unbounded(medianCi, 'frames'));
      continue;
    }
    const src = `median GPU timestamp time per frame of arm ${arm.name} over ${n} frames, ${SEQUENCE_METHOD}, ${adapter}`;
    set.put(key, p50, 'ms', 'Measured', src, interval(medianCi, src));
  }
  for (const g of timing.groups) {
    if (g.baseline === null) continue;
    const key = `timing.${g.metric}`;
    if (!g.ci) {
      set.missing(key, 'no complete timestamped round was measured');
      continue;
    }
    if (!bounded(g.ci)) {
      set.missing(key, unbounded(g.ci, 'round deltas'));
      continue;
    }
    const src = `median of ${g.n} round deltas (${g.candidate} - ${g.baseline}, counterbalanced ABBA/BAAB rounds), ${SEQUENCE_METHOD}, ${adapter}`;
    set.put(key, g.ci.estimate, 'ms', 'Measured', src, interval(g.ci, src));
  }
  for (const sh of timing.shares) {
    const key = `timing.${sh.metric}`;
    if (!sh.interval) {
      set.missing(key, sh.reason);
      continue;
    }
    const src = `${sh.reason}, ${adapter}`;
    const bound = (value: number) => ({ value, unit: 'ratio', label: 'Measured' as const, source: src });
    set.put(key, sh.estimate, 'ratio', 'Measured', src, {
      low: bound(sh.interval.low),
      high: bound(sh.interval.high),
      confidence: { value: sh.interval.confidence, unit: 'probability', label: 'Authored', source: 'manifest framePolicy confidence' },
    });
  }
}
