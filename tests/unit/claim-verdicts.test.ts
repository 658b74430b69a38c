import { describe, expect, it } from 'vitest';
import type { GateResult } from '../../schemas/bundle-files.js';
import { ClaimVerdicts } from '../../schemas/evidence-manifest.js';
import type { ClaimName } from '../../schemas/labelled.js';
import { claimVerdicts } from '../../server/gates/claim-verdicts.js';

let n = 0;
function g(claim: ClaimName, verdict: GateResult['verdict']): GateResult {
  n += 1;
  return {
    id: `gate-${n}`,
    claim,
    metric: 'test.metric',
    value: null,
    comparison: '<=',
    threshold: { value: 1, unit: 'ms', label: 'Gated', source: 'test' },
    verdict,
    reason: 'test',
  };
}

const hw = { adapterClass: 'hardware' as const, timestampQuerySupported: true };

describe('claimVerdicts: roll-up', () => {
  it('a claim no gate feeds is NOT_CLAIMED', () => {
    const v = claimVerdicts([], hw);
    expect(v).toEqual({
      visualCorrectness: 'NOT_CLAIMED',
      mechanismCorrectness: 'NOT_CLAIMED',
      performanceCompliance: 'NOT_CLAIMED',
      gpuAttribution: 'NOT_CLAIMED',
      lifecycleStability: 'NOT_CLAIMED',
    });
    expect(ClaimVerdicts.safeParse(v).success).toBe(true);
  });

  it('any FAIL -> FAIL, else any INSUFFICIENT_EVIDENCE -> INSUFFICIENT_EVIDENCE, else PASS', () => {
    const of = (...vs: GateResult['verdict'][]) =>
      claimVerdicts(
        vs.map((v) => g('mechanismCorrectness', v)),
        hw,
      ).mechanismCorrectness;
    expect(of('PASS', 'INSUFFICIENT_EVIDENCE', 'FAIL')).toBe('FAIL');
    expect(of('FAIL', 'PASS')).toBe('FAIL');
    expect(of('PASS', 'INSUFFICIENT_EVIDENCE')).toBe('INSUFFICIENT_EVIDENCE');
    expect(of('INSUFFICIENT_EVIDENCE')).toBe('INSUFFICIENT_EVIDENCE');
    expect(of('PASS', 'PASS')).toBe('PASS');
    expect(of('PASS')).toBe('PASS');
  });

  it('each claim rolls up only its own gates', () => {
    const v = claimVerdicts(
      [g('visualCorrectness', 'FAIL'), g('mechanismCorrectness', 'PASS'), g('lifecycleStability', 'INSUFFICIENT_EVIDENCE')],
      hw,
    );
    expect(v.visualCorrectness).toBe('FAIL');
    expect(v.mechanismCorrectness).toBe('PASS');
    expect(v.lifecycleStability).toBe('INSUFFICIENT_EVIDENCE');
    expect(v.gpuAttribution).toBe('NOT_CLAIMED');
  });
});

describe('claimVerdicts: performanceCompliance', () => {
  it('is NOT_CLAIMED off hardware whatever its gates say', () => {
    for (const adapterClass of ['software', 'unknown'] as const) {
      for (const verdict of ['PASS', 'FAIL', 'INSUFFICIENT_EVIDENCE'] as const) {
        const v = claimVerdicts([g('performanceCompliance', verdict), g('gpuAttribution', 'PASS')], {
          adapterClass,
          timestampQuerySupported: true,
        });
        expect(v.performanceCompliance).toBe('NOT_CLAIMED');
        // gpuAttribution is still reported
        expect(v.gpuAttribution).toBe('PASS');
      }
    }
  });

  it('PASSes on hardware only with gpuAttribution PASS and GPU timestamps', () => {
    const perf = g('performanceCompliance', 'PASS');
    expect(claimVerdicts([perf, g('gpuAttribution', 'PASS')], hw).performanceCompliance).toBe('PASS');
    expect(claimVerdicts([perf, g('gpuAttribution', 'PASS')], { ...hw, timestampQuerySupported: false }).performanceCompliance).toBe(
      'INSUFFICIENT_EVIDENCE',
    );
    expect(claimVerdicts([perf], hw).performanceCompliance).toBe('INSUFFICIENT_EVIDENCE'); // gpuAttribution NOT_CLAIMED
    expect(claimVerdicts([perf, g('gpuAttribution', 'INSUFFICIENT_EVIDENCE')], hw).performanceCompliance).toBe('INSUFFICIENT_EVIDENCE');
    expect(claimVerdicts([perf, g('gpuAttribution', 'FAIL')], hw).performanceCompliance).toBe('INSUFFICIENT_EVIDENCE');
  });

  it('a FAIL or INSUFFICIENT_EVIDENCE on hardware stays as it is; no gate stays NOT_CLAIMED', () => {
    const noTs = { ...hw, timestampQuerySupported: false };
    expect(claimVerdicts([g('performanceCompliance', 'FAIL')], noTs).performanceCompliance).toBe('FAIL');
    expect(
      claimVerdicts([g('performanceCompliance', 'INSUFFICIENT_EVIDENCE'), g('gpuAttribution', 'PASS')], hw).performanceCompliance,
    ).toBe('INSUFFICIENT_EVIDENCE');
    expect(claimVerdicts([g('gpuAttribution', 'PASS')], hw).performanceCompliance).toBe('NOT_CLAIMED');
  });
});

describe('claimVerdicts: visualError', () => {
  it('is present only when a gate feeds it', () => {
    expect(claimVerdicts([g('visualCorrectness', 'PASS')], hw)).not.toHaveProperty('visualError');
    const v = claimVerdicts([g('visualError', 'PASS'), g('visualError', 'FAIL')], hw);
    expect(v.visualError).toBe('FAIL');
    expect(ClaimVerdicts.safeParse(v).success).toBe(true);
    expect(
      claimVerdicts([g('visualError', 'INSUFFICIENT_EVIDENCE')], { adapterClass: 'software', timestampQuerySupported: false }).visualError,
    ).toBe('INSUFFICIENT_EVIDENCE');
  });
});
