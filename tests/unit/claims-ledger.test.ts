import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { type Claim, ClaimsLedger } from '../../schemas/claims-ledger.js';
import { Skill, WorkloadManifest } from '../../schemas/manifest.js';
import { claimsAnsweredBy, coverageLine, ledgerProblems, loadLedgers } from '../../server/claims/claims-ledgers.js';

const root = new URL('../../', import.meta.url);
const workloads = readdirSync(new URL('workloads/', root), { recursive: true, encoding: 'utf8' })
  .filter((f) => f.endsWith('.json'))
  .map((f) => WorkloadManifest.parse(JSON.parse(readFileSync(new URL(`workloads/${f}`, root), 'utf8'))));
const testText = (file: string) => (existsSync(new URL(file, root)) ? readFileSync(new URL(file, root), 'utf8') : undefined);
const ledgers = await loadLedgers(new URL('claims/', root).pathname);
const ao = ledgers.find((l) => l.skill === 'threejs-ambient-contact-shading')!;

const claim = (over: Partial<Claim> & Record<string, unknown>): Claim =>
  ({ id: 'c', quote: 'the seed says', section: 's', kind: 'identity-contract', status: 'gated', gates: [], ...over }) as Claim;
const withClaims = (claims: Claim[], coverage: 'complete' | 'partial' = 'partial') => ClaimsLedger.parse({ ...ao, coverage, claims });

describe('claims ledgers: the shipped ones', () => {
  it('there is one ledger per skill', () => {
    expect(ledgers.map((l) => l.skill).sort()).toEqual([...Skill.options].sort());
  });

  it.each(ledgers.map((l) => [l.skill, l] as const))(
    '%s names only workloads and gates that exist, and (when complete) every workload gate answers a claim',
    (_skill, ledger) => {
      expect(ledgerProblems(ledger, workloads, testText)).toEqual([]);
    },
  );

  it('the ambient-contact-shading ledger is complete and lists well over fifty claims', () => {
    expect(ao.coverage).toBe('complete');
    expect(ao.claims.length).toBeGreaterThan(50);
    expect(coverageLine(ao)).toMatch(/^gated \d+ \/ hardware-only \d+ \/ not-gated \d+ of \d+ \(\d+% gated or hardware-only\)$/);
  });
});

describe('claims ledgers: the check fails on what does not exist', () => {
  const wall = { workload: 'gtao-wall-receiver', gate: 'taps-per-pixel' };

  it('a claim naming a workload that does not exist', () => {
    expect(
      ledgerProblems(withClaims([claim({ gates: [{ workload: 'gtao-nowhere', gate: 'taps-per-pixel' }] })]), workloads, testText),
    ).toEqual(['c: no workload gtao-nowhere']);
  });

  it('a claim naming a gate its workload does not have', () => {
    expect(
      ledgerProblems(withClaims([claim({ gates: [{ workload: 'gtao-wall-receiver', gate: 'no-such-gate' }] })]), workloads, testText),
    ).toEqual(['c: workload gtao-wall-receiver has no gate no-such-gate']);
  });

  it("a gate a declared extreme implies counts as the workload's; one of an undeclared extreme does not", () => {
    const implied = claim({ gates: [{ workload: 'gtao-wall-receiver', gate: 'extreme-one-sample-finite' }] });
    const undeclared = claim({ id: 'd', gates: [{ workload: 'gtao-wall-receiver', gate: 'extreme-no-such-finite' }] });
    expect(ledgerProblems(withClaims([implied, undeclared]), workloads, testText)).toEqual([
      'd: workload gtao-wall-receiver has no gate extreme-no-such-finite',
    ]);
  });

  it('a hardware-only claim whose workload runs anywhere', () => {
    expect(ledgerProblems(withClaims([claim({ status: 'hardware-only', gates: [wall] })]), workloads, testText)).toEqual([
      'c: hardware-only, but workload gtao-wall-receiver does not declare requires.adapterClass hardware',
    ]);
  });

  it('a gate of a workload of another skill', () => {
    expect(
      ledgerProblems(
        withClaims([claim({ gates: [{ workload: 'aurora-slab', gate: 'mean-radiance-step-independent' }] })]),
        workloads,
        testText,
      ),
    ).toEqual(['c: workload aurora-slab belongs to threejs-procedural-vfx']);
  });

  it('a broken variant that is no valid manifest', () => {
    const c = claim({
      kind: 'named-mistake',
      gates: [wall],
      brokenVariant: { workload: 'gtao-wall-receiver', graph: { samples: 0 }, gate: 'taps-per-pixel' },
    });
    expect(ledgerProblems(withClaims([c]), workloads, testText)).toEqual([
      expect.stringMatching(/^c: broken variant of gtao-wall-receiver is no valid manifest: graph.samples/),
    ]);
  });

  it('a refusal whose test does not exist or does not assert the error', () => {
    const missing = claim({ refusals: [{ test: 'tests/e2e/nowhere.test.ts', error: 'some refusal' }] });
    const unasserted = claim({
      id: 'd',
      refusals: [{ test: 'tests/unit/claims-ledger.test.ts', error: 'an error no test asserts \u0000' }],
    });
    expect(ledgerProblems(withClaims([missing, unasserted]), workloads, testText)).toEqual([
      'c: refusal test tests/e2e/nowhere.test.ts does not exist',
      "d: refusal test tests/unit/claims-ledger.test.ts does not assert 'an error no test asserts \u0000'",
    ]);
  });

  it('a complete ledger that leaves a shipped workload gate unanswered', () => {
    const problems = ledgerProblems(
      withClaims(
        ao.claims.filter(
          (c) => !claimsAnsweredBy(withClaims([c]), 'gtao-open-plane').some((x) => x.gates.includes('open-plane-visibility')),
        ),
        'complete',
      ),
      workloads,
      testText,
    );
    expect(problems).toContain('gate gtao-open-plane/open-plane-visibility answers no claim of the threejs-ambient-contact-shading ledger');
  });
});

describe('claims ledgers: the schema', () => {
  it('a gated named mistake needs its broken variant, a gated claim a gate or a refusal', () => {
    const r = ClaimsLedger.safeParse({
      ...ao,
      claims: [claim({ kind: 'named-mistake', gates: [{ workload: 'gtao-wall-receiver', gate: 'taps-per-pixel' }] }), claim({ id: 'd' })],
    });
    expect(r.success).toBe(false);
    expect(r.error!.issues.map((i) => [i.path.join('.'), i.message])).toEqual([
      ['claims.0.brokenVariant', 'a gated named mistake names the broken variant whose gate fails'],
      ['claims.1.gates', 'a gated claim names at least one gate, refusal or decision'],
    ]);
  });

  it('not-gated needs its reason; ids are unique', () => {
    const { gates: _gates, ...bare } = claim({}) as Claim & { gates: unknown };
    const noReason = ClaimsLedger.safeParse({ ...ao, claims: [{ ...bare, status: 'not-gated' }] });
    expect(noReason.error!.issues.map((i) => i.path.join('.'))).toEqual(['claims.0.reason']);
    const twice = ClaimsLedger.safeParse({
      ...ao,
      claims: [
        claim({ refusals: [{ test: 'tests/e2e/x.test.ts', error: 'refused here' }] }),
        claim({ refusals: [{ test: 'tests/e2e/x.test.ts', error: 'refused here' }] }),
      ],
    });
    expect(twice.error!.issues.map((i) => [i.path.join('.'), i.message])).toEqual([['claims.1.id', 'duplicate claim id c']]);
  });
});
