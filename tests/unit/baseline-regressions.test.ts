import { describe, expect, it } from 'vitest';
import type { GateResult } from '../../schemas/bundle-files.js';
import { gatePoint, baselineRegressions as onPoints } from '../../server/gates/baseline-regressions.js';

/** The rule over gate results as a run writes them (gates.json), through the shared point form. */
const baselineRegressions = (a: GateResult[], b: GateResult[]) => onPoints(a.map(gatePoint), b.map(gatePoint));

const L = (value: number) => ({ value, unit: 'ms', label: 'Measured' as const, source: 'test' });
const gate = (
  id: string,
  verdict: GateResult['verdict'],
  comparison: GateResult['comparison'],
  v: number | null,
  ci?: [number, number],
): GateResult => ({
  id,
  claim: 'performanceCompliance',
  metric: `timing.${id}`,
  value:
    v === null
      ? null
      : {
          ...L(v),
          ...(ci
            ? { ci: { low: L(ci[0]), high: L(ci[1]), confidence: { value: 0.95, unit: 'probability', label: 'Authored', source: 'test' } } }
            : {}),
        },
  comparison,
  threshold: { ...L(10), label: 'Gated' },
  verdict,
  reason: 'test',
});

describe('baseline regressions', () => {
  it('flags a PASS that became a FAIL', () => {
    expect(baselineRegressions([gate('a', 'PASS', '<=', 5)], [gate('a', 'FAIL', '<=', 12)]).map((r) => r.gate)).toEqual(['a']);
    expect(baselineRegressions([gate('a', 'FAIL', '<=', 12)], [gate('a', 'FAIL', '<=', 13)])).toEqual([]);
  });
  it('flags a value that moved the wrong way beyond both CIs, not one inside them', () => {
    const base = [gate('cost', 'INSUFFICIENT_EVIDENCE', '<=', 5, [4, 6]), gate('gain', 'PASS', '>=', 5, [4, 6])];
    expect(
      baselineRegressions(base, [
        gate('cost', 'INSUFFICIENT_EVIDENCE', '<=', 8, [6.5, 9]),
        gate('gain', 'PASS', '>=', 5.5, [4.5, 6.5]),
      ]).map((r) => r.gate),
    ).toEqual(['cost']);
    expect(
      baselineRegressions(base, [gate('cost', 'INSUFFICIENT_EVIDENCE', '<=', 5.8, [5.5, 7]), gate('gain', 'PASS', '>=', 3, [2, 3.9])]).map(
        (r) => r.gate,
      ),
    ).toEqual(['gain']);
    // Better is never a regression.
    expect(baselineRegressions(base, [gate('cost', 'PASS', '<=', 1, [0.5, 1.5])])).toEqual([]);
  });
  it('ignores gates new in this run, and values without CIs beyond their verdicts', () => {
    expect(baselineRegressions([], [gate('new', 'FAIL', '<=', 1)])).toEqual([]);
    expect(baselineRegressions([gate('a', 'PASS', '<=', 1)], [gate('a', 'PASS', '<=', 9)])).toEqual([]);
    expect(baselineRegressions([gate('a', 'PASS', '<=', null)], [gate('a', 'INSUFFICIENT_EVIDENCE', '<=', null)])).toEqual([]);
  });
});
