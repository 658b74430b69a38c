import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { evaluateGate } from '../../server/gates/evaluate-gates.js';
import { planArms } from '../../server/run/arm-plan.js';
import { deltaShare } from '../../server/run/timing-analysis.js';
import { ratioBounds } from '../../server/stats/statistics.js';

const aoOff = WorkloadManifest.parse(JSON.parse(readFileSync('workloads/ao/gtao-budget-ao-off.json', 'utf8')));
const gate = aoOff.gates.find((g) => g.id === 'ao-off-time-equals-no-ao')!;
const hardware = { adapterClass: 'hardware' as const, unavailable: [] };
/** 40 round deltas evenly spread over centre ± 0.2 ms. */
const around = (centre: number) => Array.from({ length: 40 }, (_, i) => centre + ((i - 19.5) / 19.5) * 0.2);
const verdictOf = (overhead: number, aoCost: number) => {
  const s = deltaShare(
    'ao-off-overhead',
    'delta-ao',
    { units: around(overhead), horizon: 40 },
    { units: around(aoCost), horizon: 40 },
    0.9,
  );
  const metric = s.interval
    ? {
        value: s.estimate,
        unit: 'ratio',
        label: 'Measured' as const,
        source: s.reason,
        ci: {
          low: { value: s.interval.low, unit: 'ratio', label: 'Measured' as const, source: 'x' },
          high: { value: s.interval.high, unit: 'ratio', label: 'Measured' as const, source: 'x' },
          confidence: { value: 0.9, unit: 'probability', label: 'Authored' as const, source: 'x' },
        },
      }
    : undefined;
  return { share: s, verdict: evaluateGate(gate, metric, hardware).verdict };
};

describe('ratioBounds', () => {
  it('takes the corners of x / y for a positive y', () => {
    expect(ratioBounds({ low: 1, high: 2 }, { low: 4, high: 8 })).toEqual({ low: 1 / 8, high: 2 / 4 });
    expect(ratioBounds({ low: -1, high: 2 }, { low: 4, high: 8 })).toEqual({ low: -1 / 4, high: 2 / 4 });
    expect(ratioBounds({ low: -2, high: -1 }, { low: 4, high: 8 })).toEqual({ low: -2 / 4, high: -1 / 8 });
    expect(ratioBounds({ low: 1, high: 2 }, { low: 0, high: 8 })).toBeNull();
    expect(ratioBounds({ low: 1, high: 2 }, { low: -1, high: 8 })).toBeNull();
    expect(ratioBounds({ low: 1, high: 2 }, { low: NaN, high: 8 })).toBeNull();
  });
});

describe('AO-off equivalence: two one-sided tests on the overhead as a share of the AO cost', () => {
  it('plans the AO-on reference arm against the shared no-AO baseline', () => {
    const plan = planArms(aoOff);
    expect(plan.pairs).toEqual([
      { metric: 'ao-off-overhead', baseline: 'no-ao', candidate: 'ao-off' },
      { metric: 'delta-ao', baseline: 'no-ao', candidate: 'ao-on' },
    ]);
    expect(plan.arms.find((a) => a.name === 'ao-on')).toMatchObject({ role: 'baseline', features: ['ao', 'normal-mrt'], timed: true });
  });

  it('passes an AO-off graph that costs nothing of AO, on any scale of AO cost', () => {
    for (const aoCost of [0.8, 3, 40]) expect(verdictOf(0, aoCost).verdict, `AO cost ${aoCost} ms`).toBe('PASS');
  });

  it('fails a graph that still pays for AO (share 1) and leaves one in between undecided', () => {
    expect(verdictOf(3, 3).verdict).toBe('FAIL');
    expect(verdictOf(0.5, 1).verdict).toBe('INSUFFICIENT_EVIDENCE');
  });

  it('states no share when the reference cost is not above 0 or a sequence is unbounded', () => {
    const flat = deltaShare('a', 'b', { units: around(0), horizon: 40 }, { units: around(0), horizon: 40 }, 0.9);
    expect(flat.interval).toBeNull();
    expect(flat.reason).toMatch(/reference delta b is not above 0/);
    const few = deltaShare('a', 'b', { units: around(0).slice(0, 6), horizon: 40 }, { units: around(3), horizon: 40 }, 0.9);
    expect(few.interval).toBeNull();
    expect(few.reason).toMatch(/still unbounded/);
    expect(
      evaluateGate(gate, undefined, { adapterClass: 'hardware', unavailable: [{ metric: gate.metric, reason: few.reason }] }).verdict,
    ).toBe('INSUFFICIENT_EVIDENCE');
  });

  it('rejects a reference arm that reuses an arm name or the comparison metric', () => {
    const bad = (reference: unknown) => WorkloadManifest.safeParse({ ...aoOff, comparison: { ...aoOff.comparison, reference } });
    expect(bad({ metric: 'delta-ao', arm: { name: 'no-ao', features: ['ao'] } }).error?.issues[0]?.path).toEqual([
      'comparison',
      'reference',
      'arm',
      'name',
    ]);
    expect(bad({ metric: 'ao-off-overhead', arm: { name: 'ao-on', features: ['ao'] } }).error?.issues[0]?.path).toEqual([
      'comparison',
      'reference',
      'metric',
    ]);
  });
});
