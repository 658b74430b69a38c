import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { ConfigurationResult, GateResult, type MetricValue } from '../../schemas/bundle-files.js';
import { type ClaimName, LabelledNumber } from '../../schemas/labelled.js';
import type { GateComparison, GateSpec } from '../../schemas/manifest.js';
import { evaluateConfiguration, evaluateGate, type GateContext } from '../../server/gates/evaluate-gates.js';

const hardware: GateContext = { adapterClass: 'hardware', unavailable: [] };

function gate(
  comparison: GateComparison,
  threshold: number,
  opts: { tolerance?: number; claim?: ClaimName; metric?: string } = {},
): GateSpec {
  return {
    id: 'g',
    claim: opts.claim ?? 'mechanismCorrectness',
    metric: opts.metric ?? 'timing.delta-ao',
    comparison,
    threshold: { value: threshold, unit: 'ms', label: 'Gated', source: 'test budget' },
    ...(opts.tolerance !== undefined ? { tolerance: opts.tolerance } : {}),
  };
}

function metric(value: number, ci?: [number, number]): MetricValue {
  const l = (v: number, unit = 'ms') => ({ value: v, unit, label: 'Measured' as const, source: 'bootstrap' });
  return {
    value,
    unit: 'ms',
    label: 'Measured',
    source: 'paired GPU timestamps',
    ...(ci ? { ci: { low: l(ci[0]), high: l(ci[1]), confidence: l(0.95, 'fraction') } } : {}),
  };
}

describe('evaluateGate: point values (no CI)', () => {
  // threshold 2 ms; a point value is the degenerate interval [v, v]
  it.each([
    ['<=', 1, 'PASS'],
    ['<=', 2, 'PASS'],
    ['<=', 3, 'FAIL'],
    ['<', 1, 'PASS'],
    ['<', 2, 'FAIL'],
    ['<', 3, 'FAIL'],
    ['>=', 3, 'PASS'],
    ['>=', 2, 'PASS'],
    ['>=', 1, 'FAIL'],
    ['>', 3, 'PASS'],
    ['>', 2, 'FAIL'],
    ['>', 1, 'FAIL'],
  ] as const)('%s 2: value %d -> %s', (comparison, value, verdict) => {
    expect(evaluateGate(gate(comparison, 2), metric(value), hardware).verdict).toBe(verdict);
  });

  it("'==' holds inside [t - tol, t + tol], edges included", () => {
    // t = 2, tol = 0.5 -> accepted band [1.5, 2.5] (all exact in binary)
    const g = gate('==', 2, { tolerance: 0.5 });
    expect(evaluateGate(g, metric(2), hardware).verdict).toBe('PASS');
    expect(evaluateGate(g, metric(1.5), hardware).verdict).toBe('PASS');
    expect(evaluateGate(g, metric(2.5), hardware).verdict).toBe('PASS');
    expect(evaluateGate(g, metric(1.25), hardware).verdict).toBe('FAIL');
    expect(evaluateGate(g, metric(2.75), hardware).verdict).toBe('FAIL');
  });

  it("'==' with tolerance 0 is exact equality; a missing tolerance behaves as 0", () => {
    const g = gate('==', 36, { tolerance: 0 });
    expect(evaluateGate(g, metric(36), hardware).verdict).toBe('PASS');
    expect(evaluateGate(g, metric(35), hardware).verdict).toBe('FAIL');
    expect(evaluateGate(g, metric(37), hardware).verdict).toBe('FAIL');
    // the manifest schema forbids '==' without tolerance; the evaluator still treats it as tol 0
    expect(evaluateGate(gate('==', 36), metric(36), hardware).verdict).toBe('PASS');
    expect(evaluateGate(gate('==', 36), metric(36.5), hardware).verdict).toBe('FAIL');
  });

  it('spells the reason out', () => {
    expect(evaluateGate(gate('<=', 2), metric(1.5), hardware).reason).toBe('1.5 ms <= 2 ms: holds');
    expect(evaluateGate(gate('>', 0), metric(0), hardware).reason).toBe('0 ms > 0 ms: violated');
    expect(evaluateGate(gate('==', 36, { tolerance: 0 }), metric(36), hardware).reason).toBe('36 ms == 36 ± 0 ms: holds');
  });

  it('never passes a non-finite value', () => {
    for (const c of ['<=', '<', '>=', '>', '=='] as const) {
      expect(evaluateGate(gate(c, 2, { tolerance: 1 }), metric(NaN), hardware).verdict).toBe('INSUFFICIENT_EVIDENCE');
    }
  });
});

describe('evaluateGate: values with a CI', () => {
  // threshold 2 ms; decided only when the whole interval [low, high] agrees
  it.each([
    ['<=', [1, 2], 'PASS'],
    ['<=', [2.5, 3], 'FAIL'],
    ['<=', [1, 3], 'INSUFFICIENT_EVIDENCE'],
    ['<=', [2, 3], 'INSUFFICIENT_EVIDENCE'], // low = t satisfies, high does not
    ['<', [1, 1.5], 'PASS'],
    ['<', [2, 3], 'FAIL'], // low = t already violates '<'
    ['<', [1, 2], 'INSUFFICIENT_EVIDENCE'],
    ['>=', [2, 3], 'PASS'],
    ['>=', [1, 1.5], 'FAIL'],
    ['>=', [1, 2], 'INSUFFICIENT_EVIDENCE'],
    ['>', [2.5, 3], 'PASS'],
    ['>', [1, 2], 'FAIL'], // high = t already violates '>'
    ['>', [2, 3], 'INSUFFICIENT_EVIDENCE'],
  ] as const)('%s 2: CI %j -> %s', (comparison, [low, high], verdict) => {
    expect(evaluateGate(gate(comparison, 2), metric((low + high) / 2, [low, high]), hardware).verdict).toBe(verdict);
  });

  it("'==' with tolerance: band [1.5, 2.5] must contain the interval to pass, miss it entirely to fail", () => {
    const g = gate('==', 2, { tolerance: 0.5 });
    expect(evaluateGate(g, metric(2, [1.5, 2.5]), hardware).verdict).toBe('PASS'); // both edges exactly on the band
    expect(evaluateGate(g, metric(2.8, [2.6, 3]), hardware).verdict).toBe('FAIL'); // 2.6 > 2.5
    expect(evaluateGate(g, metric(1.2, [1, 1.4]), hardware).verdict).toBe('FAIL'); // 1.4 < 1.5
    expect(evaluateGate(g, metric(1.5, [1, 2]), hardware).verdict).toBe('INSUFFICIENT_EVIDENCE');
    expect(evaluateGate(g, metric(2.5, [2.4, 2.6]), hardware).verdict).toBe('INSUFFICIENT_EVIDENCE');
    expect(evaluateGate(g, metric(2, [1, 3]), hardware).verdict).toBe('INSUFFICIENT_EVIDENCE'); // band inside the interval
  });

  it('uses the interval, not the point estimate, and names the CI in the reason', () => {
    // 1.9 <= 2 alone would pass; [1.5, 2.5] straddles 2
    const r = evaluateGate(gate('<=', 2), metric(1.9, [1.5, 2.5]), hardware);
    expect(r.verdict).toBe('INSUFFICIENT_EVIDENCE');
    // confidence 0.95 * 100 = 95
    expect(r.reason).toBe('1.9 [1.5, 2.5] (95% CI) ms <= 2 ms: the interval straddles the threshold');
  });

  it('PASS means every point of the interval satisfies the comparison, FAIL means none does (property)', () => {
    const num = fc.double({ min: -100, max: 100, noNaN: true });
    const holds = (c: '<=' | '<' | '>=' | '>', x: number, t: number) =>
      c === '<=' ? x <= t : c === '<' ? x < t : c === '>=' ? x >= t : x > t;
    fc.assert(
      fc.property(fc.constantFrom('<=', '<', '>=', '>' as const), num, num, num, (c, a, b, t) => {
        const [low, high] = a <= b ? [a, b] : [b, a];
        const { verdict } = evaluateGate(gate(c, t), metric(low, [low, high]), hardware);
        // the comparisons are monotone, so checking the two endpoints covers the interval
        const ends = [holds(c, low, t), holds(c, high, t)];
        if (verdict === 'PASS') return ends.every(Boolean);
        if (verdict === 'FAIL') return ends.every((e) => !e);
        return ends[0] !== ends[1];
      }),
    );
  });
});

describe('evaluateGate: missing metrics and adapters', () => {
  it('a missing metric is INSUFFICIENT_EVIDENCE quoting the unavailable reason', () => {
    const ctx: GateContext = {
      adapterClass: 'hardware',
      unavailable: [
        { metric: 'materials.measured-f0', reason: 'probe readbacks missing' },
        { metric: 'timing.delta-ao', reason: 'no GPU timestamps resolved' },
      ],
    };
    const r = evaluateGate(gate('<=', 2), undefined, ctx);
    expect(r.verdict).toBe('INSUFFICIENT_EVIDENCE');
    expect(r.value).toBeNull();
    expect(r.reason).toBe('metric timing.delta-ao unavailable: no GPU timestamps resolved');
    expect(GateResult.safeParse(r).success).toBe(true);
  });

  it('a missing metric with no recorded reason says so', () => {
    const r = evaluateGate(gate('>', 0), undefined, hardware);
    expect(r.verdict).toBe('INSUFFICIENT_EVIDENCE');
    expect(r.reason).toBe('metric timing.delta-ao unavailable: this run produced no such metric');
  });

  it('a performanceCompliance gate off hardware is INSUFFICIENT_EVIDENCE even when the number would pass', () => {
    const perf = gate('<=', 2, { claim: 'performanceCompliance' });
    for (const adapterClass of ['software', 'unknown'] as const) {
      const r = evaluateGate(perf, metric(1, [0.9, 1.1]), { adapterClass, unavailable: [] });
      expect(r.verdict).toBe('INSUFFICIENT_EVIDENCE');
      expect(r.value).toEqual(metric(1, [0.9, 1.1]));
      expect(r.reason).toBe(
        `${adapterClass} adapter: its GPU timestamps measure CPU emulation, so 1 [0.9, 1.1] (95% CI) ms is Measured and shown but decides nothing on a GPU (would be PASS against <= 2 ms)`,
      );
    }
    // the same gate on hardware passes
    expect(evaluateGate(perf, metric(1, [0.9, 1.1]), hardware).verdict).toBe('PASS');
  });

  it('a timing gate of any claim off hardware is INSUFFICIENT_EVIDENCE, and decided on hardware', () => {
    const attributed = gate('>', 0, { claim: 'gpuAttribution' });
    const equivalent = gate('==', 0, { claim: 'gpuAttribution', tolerance: 0.5 });
    for (const adapterClass of ['software', 'unknown'] as const) {
      for (const [spec, m] of [
        [attributed, metric(1, [0.9, 1.1])],
        [attributed, metric(-1, [-1.1, -0.9])],
        [equivalent, metric(0, [-0.1, 0.1])],
      ] as const) {
        const r = evaluateGate(spec, m, { adapterClass, unavailable: [] });
        expect(r.verdict).toBe('INSUFFICIENT_EVIDENCE');
        expect(r.value).toEqual(m);
        expect(r.reason).toMatch(new RegExp(`^${adapterClass} adapter: its GPU timestamps measure CPU emulation`));
      }
    }
    expect(evaluateGate(attributed, metric(1, [0.9, 1.1]), hardware).verdict).toBe('PASS');
    expect(evaluateGate(attributed, metric(-1, [-1.1, -0.9]), hardware).verdict).toBe('FAIL');
    expect(evaluateGate(equivalent, metric(0, [-0.1, 0.1]), hardware).verdict).toBe('PASS');
  });

  it('other claims are decided normally on a software adapter', () => {
    const r = evaluateGate(gate('==', 0, { tolerance: 0, metric: 'readback.non-finite-values' }), metric(0), {
      adapterClass: 'software',
      unavailable: [],
    });
    expect(r.verdict).toBe('PASS');
  });
});

describe('evaluateGate: result shape', () => {
  it('carries the spec through and the tolerance as a labelled number in the threshold unit', () => {
    const spec: GateSpec = {
      id: 'dielectric-f0-measured',
      claim: 'visualCorrectness',
      metric: 'materials.measured-f0',
      comparison: '==',
      threshold: { value: 0.04, unit: 'reflectance', label: 'Derived', source: 'ior 1.5 -> F0 0.04' },
      tolerance: 0.004,
    };
    const r = evaluateGate(spec, { value: 0.041, unit: 'reflectance', label: 'Measured', source: 'probe' }, hardware);
    // |0.041 - 0.04| = 0.001 <= 0.004
    expect(r.verdict).toBe('PASS');
    expect(r).toMatchObject({ id: spec.id, claim: spec.claim, metric: spec.metric, comparison: '==', threshold: spec.threshold });
    expect(r.tolerance).toMatchObject({ value: 0.004, unit: 'reflectance', label: 'Gated' });
    expect(r.tolerance!.source).toMatch(/manifest/);
    expect(LabelledNumber.safeParse(r.tolerance).success).toBe(true);
    expect(GateResult.safeParse(r).success).toBe(true);
  });

  it('has no tolerance field when the spec has none', () => {
    const r = evaluateGate(gate('<=', 2), metric(1), hardware);
    expect(r).not.toHaveProperty('tolerance');
    expect(GateResult.safeParse(r).success).toBe(true);
  });
});

describe("'==' tolerance edges under binary rounding", () => {
  it('treats both edges of 0.04 ± 0.004 alike', () => {
    // 0.04 - 0.004 is 0.036000000000000004 in doubles; both 0.036 and 0.044 lie on the band's edge.
    const g = gate('==', 0.04, { tolerance: 0.004 });
    expect(evaluateGate(g, metric(0.036), hardware).verdict).toBe('PASS');
    expect(evaluateGate(g, metric(0.044), hardware).verdict).toBe('PASS');
    expect(evaluateGate(g, metric(0.0359), hardware).verdict).toBe('FAIL');
  });
});

describe('configuration checks', () => {
  it('are evaluated like gates but carry no claim, so no claim verdict reads them', () => {
    const { claim: _claim, ...spec } = gate('==', 9, { tolerance: 0, metric: 'derived.material-texture-samples' });
    const value: MetricValue = { value: 8, unit: 'samples', label: 'Derived', source: 'formula of manifest parameters' };
    const r = evaluateConfiguration(spec, value, hardware);
    expect(ConfigurationResult.parse(r)).toEqual(r);
    expect(r.verdict).toBe('FAIL');
    expect('claim' in r).toBe(false);
    expect(evaluateConfiguration(spec, undefined, hardware).verdict).toBe('INSUFFICIENT_EVIDENCE');
  });
});
