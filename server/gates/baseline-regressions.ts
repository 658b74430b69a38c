import type { GatePoint } from '../../schemas/api.js';
import type { GateResult } from '../../schemas/bundle-files.js';

export interface Regression {
  gate: string;
  reason: string;
}

/** A gate as runs are compared and trended: its value, CI and verdict, and which way is worse. */
export function gatePoint(g: GateResult): GatePoint {
  return {
    id: g.id,
    metric: g.metric,
    unit: g.value?.unit ?? g.threshold.unit,
    label: g.value?.label ?? 'Measured',
    comparison: g.comparison,
    value: g.value?.value ?? null,
    ...(g.value?.ci ? { low: g.value.ci.low.value, high: g.value.ci.high.value } : {}),
    verdict: g.verdict,
  };
}

/**
 * Gates of a new run that regressed against the baseline run of the same workload: a verdict that
 * went from PASS to FAIL, or a value that moved the wrong way for its comparison by more than both
 * CIs (intervals that no longer overlap). Gates absent from either side or without values on both
 * sides are not compared beyond their verdicts. The CLI's --baseline and the dashboard share it.
 */
export function baselineRegressions(baseline: GatePoint[], next: GatePoint[]): Regression[] {
  const out: Regression[] = [];
  for (const g of next) {
    const b = baseline.find((x) => x.id === g.id);
    if (!b) continue;
    if (b.verdict === 'PASS' && g.verdict === 'FAIL') {
      out.push({ gate: g.id, reason: `PASS in the baseline, FAIL now (${b.value ?? '—'} -> ${g.value ?? '—'} ${g.unit})`.trim() });
      continue;
    }
    const [bl, bh, nl, nh] = [b.low, b.high, g.low, g.high];
    if (bl === undefined || bh === undefined || nl === undefined || nh === undefined) continue;
    const higherIsWorse = g.comparison === '<=' || g.comparison === '<';
    const lowerIsWorse = g.comparison === '>=' || g.comparison === '>';
    if (higherIsWorse && nl > bh)
      out.push({ gate: g.id, reason: `rose beyond its CI: [${nl}, ${nh}] above the baseline's [${bl}, ${bh}] (${g.comparison} gate)` });
    if (lowerIsWorse && nh < bl)
      out.push({ gate: g.id, reason: `fell beyond its CI: [${nl}, ${nh}] below the baseline's [${bl}, ${bh}] (${g.comparison} gate)` });
  }
  return out;
}
