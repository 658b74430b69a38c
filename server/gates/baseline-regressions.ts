import type { GateResult } from '../../schemas/bundle-files.js';

export interface Regression {
  gate: string;
  reason: string;
}

/**
 * Gates of a new run that regressed against the baseline run of the same workload: a verdict that
 * went from PASS to FAIL, or a value that moved the wrong way for its comparison by more than both
 * CIs (intervals that no longer overlap). Gates absent from either side or without values on both
 * sides are not compared beyond their verdicts.
 */
export function baselineRegressions(baseline: GateResult[], next: GateResult[]): Regression[] {
  const out: Regression[] = [];
  for (const g of next) {
    const b = baseline.find((x) => x.id === g.id);
    if (!b) continue;
    if (b.verdict === 'PASS' && g.verdict === 'FAIL') {
      out.push({ gate: g.id, reason: `PASS in the baseline, FAIL now (${b.value?.value ?? '—'} -> ${g.value?.value ?? '—'} ${g.value?.unit ?? ''})`.trim() });
      continue;
    }
    const [bl, bh] = [b.value?.ci?.low.value, b.value?.ci?.high.value];
    const [nl, nh] = [g.value?.ci?.low.value, g.value?.ci?.high.value];
    if (bl === undefined || bh === undefined || nl === undefined || nh === undefined) continue;
    const higherIsWorse = g.comparison === '<=' || g.comparison === '<';
    const lowerIsWorse = g.comparison === '>=' || g.comparison === '>';
    if (higherIsWorse && nl > bh) out.push({ gate: g.id, reason: `rose beyond its CI: [${nl}, ${nh}] above the baseline's [${bl}, ${bh}] (${g.comparison} gate)` });
    if (lowerIsWorse && nh < bl) out.push({ gate: g.id, reason: `fell beyond its CI: [${nl}, ${nh}] below the baseline's [${bl}, ${bh}] (${g.comparison} gate)` });
  }
  return out;
}
