import { describe, expect, it } from 'vitest';
import type { GateResult } from '../../schemas/bundle-files.js';
import type { Decision } from '../../schemas/decision.js';
import { RunResults } from '../../schemas/run-results.js';
import { loadLedgers } from '../../server/claims/claims-ledgers.js';
import { junitXml, runResults, summaryMarkdown } from '../../server/cli/reports.js';
import { decide, type RowEvidence, runDecisions } from '../../server/gates/decisions.js';

type V = GateResult['verdict'];
const gate = (id: string, verdict: V): GateResult => ({
  id,
  claim: 'mechanismCorrectness',
  metric: 'test.metric',
  value: null,
  comparison: '<=',
  threshold: { value: 1, unit: 'ms', label: 'Gated', source: 'test' },
  verdict,
  reason: `${id} ${verdict}`,
});
const run = (workloadId: string, gates: Record<string, V>): RowEvidence => ({
  workloadId,
  bundleId: `${workloadId}-b1`,
  gates: Object.entries(gates).map(([id, v]) => gate(id, v)),
});

const ledgers = await loadLedgers();
const ao = ledgers.find((l) => l.skill === 'threejs-ambient-contact-shading')!;
const claim = ao.claims.find((c) => c.id === 'decision-first-passing-row')!;
const table = (claim.status !== 'not-gated' && claim.decision) as Decision;

/** The four rows of the seed's table as a software adapter measures them: the budget gate undecided. */
const asShipped = (over: Partial<Record<'authored' | 'deferred' | 'budget' | 'off', Record<string, V>>> = {}): RowEvidence[] => [
  run('gtao-authored-aomap', {
    'authored-occlusion-darkens-indirect': 'PASS',
    'one-forward-scene-render': 'PASS',
    'authored-contact-static': 'PASS',
    ...over.authored,
  }),
  run('gtao-deferred-indirect', { 'contact-darkens-indirect': 'PASS', 'one-geometry-pass': 'PASS', ...over.deferred }),
  run('gtao-budget-delta-ao', {
    'delta-ao-attributed': 'INSUFFICIENT_EVIDENCE',
    'delta-ao-budget': 'INSUFFICIENT_EVIDENCE',
    ...over.budget,
  }),
  run('gtao-ao-off', { 'ao-off-graph-has-no-ao-node': 'PASS', 'no-unneeded-attachments': 'PASS', ...over.off }),
];
const choose = (evidence: RowEvidence[]) => decide(claim.id, ao.skill, table, evidence);

describe('decisions: the first row whose gates pass', () => {
  it('the shipped AO table: the authored map is disqualified (its contact stays static), the deferred indirect term is chosen', () => {
    const d = choose(asShipped());
    expect(d).toMatchObject({ verdict: 'PASS', selectedRow: 'indirect-term' });
    expect(d.rows.map((r) => r.verdict)).toEqual(['FAIL', 'PASS', 'INSUFFICIENT_EVIDENCE', 'PASS']);
    expect(d.rows[0]!.reason).toBe('inadmissible: disqualifier authored-contact-static PASS');
    expect(d.rows[1]).toMatchObject({ bundleId: 'gtao-deferred-indirect-b1', reason: expect.stringMatching(/^admissible: /) });
  });

  it('row 1 is chosen once its contact follows the moved occluder', () => {
    expect(choose(asShipped({ authored: { 'authored-contact-static': 'FAIL' } }))).toMatchObject({
      verdict: 'PASS',
      selectedRow: 'authored-ao-map',
    });
  });

  it('row 2 failing moves the choice to row 3, whose budget gate off hardware leaves it undecided', () => {
    const d = choose(asShipped({ deferred: { 'one-geometry-pass': 'FAIL' } }));
    expect(d).toMatchObject({ verdict: 'INSUFFICIENT_EVIDENCE', selectedRow: null });
    expect(d.reason).toMatch(/^row 3 \(forward-gtao-second-pass\) is undecided \(undecided: delta-ao-budget INSUFFICIENT_EVIDENCE\)/);
  });

  it('row 3 within budget on hardware is chosen; over budget the choice falls to omitting screen AO', () => {
    const deferredFails = { deferred: { 'contact-darkens-indirect': 'FAIL' as V } };
    expect(choose(asShipped({ ...deferredFails, budget: { 'delta-ao-budget': 'PASS' } })).selectedRow).toBe('forward-gtao-second-pass');
    expect(choose(asShipped({ ...deferredFails, budget: { 'delta-ao-budget': 'FAIL' } }))).toMatchObject({
      verdict: 'PASS',
      selectedRow: 'omit-screen-ao',
    });
  });

  it('no admissible row is a FAIL', () => {
    const d = choose(
      asShipped({
        deferred: { 'one-geometry-pass': 'FAIL' },
        budget: { 'delta-ao-budget': 'FAIL' },
        off: { 'ao-off-graph-has-no-ao-node': 'FAIL' },
      }),
    );
    expect(d).toMatchObject({ verdict: 'FAIL', selectedRow: null });
    expect(d.reason).toBe(`no admissible row for ${table.route}`);
  });

  it('a row not measured in this run, or a gate its bundle lacks, leaves the choice undecided', () => {
    const missing = choose(asShipped().filter((e) => e.workloadId !== 'gtao-deferred-indirect'));
    expect(missing).toMatchObject({ verdict: 'INSUFFICIENT_EVIDENCE', selectedRow: null });
    expect(missing.rows[1]).toMatchObject({ bundleId: null, reason: 'workload gtao-deferred-indirect was not measured in this run' });
    const lacking = asShipped();
    lacking[1]!.gates = lacking[1]!.gates.filter((g) => g.id !== 'one-geometry-pass');
    expect(choose(lacking).verdict).toBe('INSUFFICIENT_EVIDENCE');
  });

  it('a run computes only the decisions whose row workloads it all set out to measure', () => {
    const ids = (e: RowEvidence[]) => e.map((x) => x.workloadId);
    expect(runDecisions(ledgers, [run('aurora-slab', {})], ['aurora-slab'])).toEqual([]);
    const some = asShipped().slice(2);
    expect(runDecisions(ledgers, some, ids(some))).toEqual([]);
    expect(runDecisions(ledgers, asShipped(), ids(asShipped())).map((d) => d.claim)).toContain('decision-first-passing-row');
    // A row workload that was run but not measured leaves the decision undecided, not skipped.
    const [d] = runDecisions(ledgers, some, ids(asShipped()));
    expect(d).toMatchObject({ verdict: 'INSUFFICIENT_EVIDENCE', selectedRow: null });
  });
});

describe('decisions in the run reports', () => {
  const decisions = [
    choose(asShipped()),
    choose(
      asShipped({
        off: { 'no-unneeded-attachments': 'FAIL' },
        deferred: { 'one-geometry-pass': 'FAIL' },
        budget: { 'delta-ao-budget': 'FAIL' },
      }),
    ),
  ];

  it('summary.md names the chosen row and every row with its bundle and verdict', () => {
    const md = summaryMarkdown([], 1, [], decisions);
    expect(md).toContain(
      '## Decisions\n\n- threejs-ambient-contact-shading / decision-first-passing-row: PASS, row indirect-term selected: row 2 (indirect-term) is the first admissible row',
    );
    expect(md).toContain('  2. indirect-term (gtao-deferred-indirect, `gtao-deferred-indirect-b1`): PASS, admissible: ');
  });

  it('junit.xml has a case per decision, failed when no row is admissible; results.json validates', () => {
    const x = junitXml([], false, decisions);
    expect(x).toContain('<testsuite name="decisions" tests="2" failures="1"');
    const r = runResults([], {
      outDir: '/out',
      version: '0.1.0',
      startedAt: '2026-01-01T00:00:00.000Z',
      finishedAt: '2026-01-01T00:00:05.000Z',
      exitCode: 1,
      strict: false,
      baseline: undefined,
      decisions,
    });
    expect(RunResults.safeParse(r).error).toBeUndefined();
    expect(r.decisions.map((d) => d.verdict)).toEqual(['PASS', 'FAIL']);
  });
});
