import type { ConfigurationResult, GateResult, MetricValue } from '../../schemas/bundle-files.js';
import type { Verdict } from '../../schemas/labelled.js';
import type { ConfigurationCheckSpec, GateSpec } from '../../schemas/manifest.js';
import type { Threshold } from '../measurement.js';

export interface GateContext {
  adapterClass: 'hardware' | 'software' | 'unknown';
  unavailable: { metric: string; reason: string }[];
}

type Decided = Exclude<Verdict, 'NOT_CLAIMED'>;

/** Compare an interval [low, high] with a threshold: decided only when the whole interval agrees. */
export function compareInterval(low: number, high: number, spec: Threshold): Decided {
  const t = spec.value;
  switch (spec.comparison) {
    case '<=':
      return high <= t ? 'PASS' : low > t ? 'FAIL' : 'INSUFFICIENT_EVIDENCE';
    case '<':
      return high < t ? 'PASS' : low >= t ? 'FAIL' : 'INSUFFICIENT_EVIDENCE';
    case '>=':
      return low >= t ? 'PASS' : high < t ? 'FAIL' : 'INSUFFICIENT_EVIDENCE';
    case '>':
      return low > t ? 'PASS' : high <= t ? 'FAIL' : 'INSUFFICIENT_EVIDENCE';
    case '==': {
      // Widen by a few ulps so 0.04 ± 0.004 treats 0.036 and 0.044 alike despite binary rounding.
      const tol = (spec.tolerance ?? 0) + 4 * Number.EPSILON * Math.max(Math.abs(t), spec.tolerance ?? 0);
      if (low >= t - tol && high <= t + tol) return 'PASS';
      return high < t - tol || low > t + tol ? 'FAIL' : 'INSUFFICIENT_EVIDENCE';
    }
  }
}

/** Six significant digits are plenty for a sentence; the exact value stays in the labelled number. */
const round = (x: number) => Number(x.toPrecision(6));

function describe(spec: ConfigurationCheckSpec): string {
  const tol = spec.comparison === '==' ? ` ± ${spec.tolerance ?? 0}` : '';
  return `${spec.comparison} ${spec.threshold.value}${tol} ${spec.threshold.unit}`;
}

/** One check from one metric, claim aside. A missing metric is never a PASS. */
function evaluateCheck(
  spec: ConfigurationCheckSpec,
  metric: MetricValue | undefined,
  ctx: GateContext,
): { result: ConfigurationResult; shown: string; verdict: Decided } {
  const base = {
    id: spec.id,
    metric: spec.metric,
    comparison: spec.comparison,
    threshold: spec.threshold,
    ...(spec.tolerance !== undefined
      ? {
          tolerance: {
            value: spec.tolerance,
            unit: spec.threshold.unit,
            label: 'Gated' as const,
            source: `tolerance of gate ${spec.id} as the manifest states it: part of its acceptance threshold`,
          },
        }
      : {}),
  };
  if (!metric) {
    const why = ctx.unavailable.find((u) => u.metric === spec.metric)?.reason ?? 'this run produced no such metric';
    return {
      result: { ...base, value: null, verdict: 'INSUFFICIENT_EVIDENCE', reason: `metric ${spec.metric} unavailable: ${why}` },
      shown: '',
      verdict: 'INSUFFICIENT_EVIDENCE',
    };
  }
  const low = metric.ci ? metric.ci.low.value : metric.value;
  const high = metric.ci ? metric.ci.high.value : metric.value;
  const verdict = compareInterval(low, high, { comparison: spec.comparison, value: spec.threshold.value, tolerance: spec.tolerance });
  const shown = metric.ci
    ? `${round(metric.value)} [${round(low)}, ${round(high)}] (${round(metric.ci.confidence.value * 100)}% CI)`
    : `${round(metric.value)}`;
  const outcome = verdict === 'INSUFFICIENT_EVIDENCE' ? 'the interval straddles the threshold' : verdict === 'PASS' ? 'holds' : 'violated';
  return { result: { ...base, value: metric, verdict, reason: `${shown} ${metric.unit} ${describe(spec)}: ${outcome}` }, shown, verdict };
}

/** A configuration check: evaluated like a gate, reported as configuration, read by no claim. */
export function evaluateConfiguration(
  spec: ConfigurationCheckSpec,
  metric: MetricValue | undefined,
  ctx: GateContext,
): ConfigurationResult {
  return evaluateCheck(spec, metric, ctx).result;
}

/** One gate from one metric. A missing metric or a non-transferable timing is never a PASS. */
export function evaluateGate(spec: GateSpec, metric: MetricValue | undefined, ctx: GateContext): GateResult {
  const {
    result: { id, ...result },
    shown,
    verdict,
  } = evaluateCheck(spec, metric, ctx);
  // Off a hardware adapter GPU timestamps time CPU emulation: no timing gate of any claim is decided on them.
  if (metric && (spec.claim === 'performanceCompliance' || spec.metric.startsWith('timing.')) && ctx.adapterClass !== 'hardware') {
    return {
      id,
      claim: spec.claim,
      ...result,
      verdict: 'INSUFFICIENT_EVIDENCE',
      reason: `${ctx.adapterClass} adapter: its GPU timestamps measure CPU emulation, so ${shown} ${metric.unit} is Measured and shown but decides nothing on a GPU (would be ${verdict} against ${describe(spec)})`,
    };
  }
  return { id, claim: spec.claim, ...result };
}
