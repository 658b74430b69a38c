import { describe, expect, it } from 'vitest';
import type { GateResult } from '../../schemas/bundle-files.js';
import type { Decision } from '../../schemas/decision.js';
import { loadLedgers } from '../../server/claims/claims-ledgers.js';
import { decide, type RowEvidence, runDecisions } from '../../server/gates/decisions.js';

type V = GateResult['verdict'];
const gate = (id: string, verdict: V): GateResult => ({
  id,
  claim: 'performanceCompliance',
  metric: 'test.metric',
  value: null,
  comparison: '<=',
  threshold: { value: 16.7, unit: 'ms', label: 'Authored', source: 'test' },
  verdict,
  reason: `${id} ${verdict}`,
});
const run = (workloadId: string, gates: Record<string, V>): RowEvidence => ({
  workloadId,
  bundleId: `${workloadId}-b1`,
  gates: Object.entries(gates).map(([id, v]) => gate(id, v)),
});

const ledgers = await loadLedgers();
const materials = ledgers.find((l) => l.skill === 'threejs-procedural-materials')!;
const claim = materials.claims.find((c) => c.id === 'tier-from-measured-evidence')!;
const table = (claim.status !== 'not-gated' && claim.decision) as Decision;

type Tier = 'full' | 'budgeted' | 'minimum';
/** The three tiers as a software adapter measures them: CPU p95 and live bytes decided, GPU p95 not. */
const software = (over: Partial<Record<Tier, Record<string, V>>> = {}): RowEvidence[] => {
  const budget = { 'cpu-frame-p95-within-budget': 'PASS', 'peak-live-bytes-within-budget': 'PASS' } as const;
  return [
    run('triplanar-frame-budget', { 'gpu-frame-p95-within-budget': 'INSUFFICIENT_EVIDENCE', ...budget, ...over.full }),
    run('triplanar-budgeted-tier', { 'gpu-frame-p95-within-budget': 'INSUFFICIENT_EVIDENCE', ...budget, ...over.budgeted }),
    run('triplanar-minimum-tier', { ...budget, ...over.minimum }),
  ];
};
const gpu = (v: V) => ({ 'gpu-frame-p95-within-budget': v });
const hardware = (full: V, budgeted: V, over: Partial<Record<Tier, Record<string, V>>> = {}) =>
  software({ ...over, full: { ...gpu(full), ...over.full }, budgeted: { ...gpu(budgeted), ...over.budgeted } });
const choose = (evidence: RowEvidence[]) => decide(claim.id, materials.skill, table, evidence);

describe('material tiers: Full, Budgeted, Minimum chosen from Measured evidence', () => {
  it('the table names the three tiers in the seed order, each on its own workload', () => {
    expect(claim.status).toBe('hardware-only');
    expect(table.rows.map((r) => [r.id, r.workload])).toEqual([
      ['full', 'triplanar-frame-budget'],
      ['budgeted', 'triplanar-budgeted-tier'],
      ['minimum', 'triplanar-minimum-tier'],
    ]);
  });

  it('on a software adapter the Full tier is undecided (its GPU p95 is a timing), so no tier is chosen', () => {
    const d = choose(software());
    expect(d).toMatchObject({ verdict: 'INSUFFICIENT_EVIDENCE', selectedRow: null });
    expect(d.reason).toBe(
      'row 1 (full) is undecided (undecided: gpu-frame-p95-within-budget INSUFFICIENT_EVIDENCE), so no later row may be chosen',
    );
  });

  it('off hardware a Full tier over its CPU p95 is inadmissible, and Budgeted is then undecided: still no tier', () => {
    const d = choose(software({ full: { 'cpu-frame-p95-within-budget': 'FAIL' } }));
    expect(d.rows.map((r) => r.verdict)).toEqual(['FAIL', 'INSUFFICIENT_EVIDENCE', 'PASS']);
    expect(d).toMatchObject({ verdict: 'INSUFFICIENT_EVIDENCE', selectedRow: null });
  });

  it('on hardware the Full tier inside its budget is chosen', () => {
    expect(choose(hardware('PASS', 'PASS'))).toMatchObject({ verdict: 'PASS', selectedRow: 'full' });
  });

  it('a Full tier that misses its frame gate moves the choice to Budgeted', () => {
    const d = choose(hardware('FAIL', 'PASS'));
    expect(d).toMatchObject({ verdict: 'PASS', selectedRow: 'budgeted' });
    expect(d.rows[0]!.reason).toBe('inadmissible: gpu-frame-p95-within-budget FAIL');
  });

  it('a Full tier over its live-byte limit also moves the choice to Budgeted, whatever its GPU p95', () => {
    expect(choose(hardware('PASS', 'PASS', { full: { 'peak-live-bytes-within-budget': 'FAIL' } })).selectedRow).toBe('budgeted');
  });

  it('Budgeted still missing its target moves the choice to Minimum', () => {
    expect(choose(hardware('FAIL', 'FAIL'))).toMatchObject({ verdict: 'PASS', selectedRow: 'minimum' });
  });

  it('no tier within its limits is a FAIL', () => {
    const d = choose(hardware('FAIL', 'FAIL', { minimum: { 'peak-live-bytes-within-budget': 'FAIL' } }));
    expect(d).toMatchObject({ verdict: 'FAIL', selectedRow: null });
    expect(d.reason).toBe(`no admissible row for ${table.route}`);
  });

  it('a folder run of the three tier workloads computes the choice; a run of only some does not', () => {
    const all = software();
    const ids = all.map((e) => e.workloadId);
    expect(runDecisions(ledgers, all, ids).map((d) => d.claim)).toContain('tier-from-measured-evidence');
    expect(runDecisions(ledgers, all.slice(1), ids.slice(1)).map((d) => d.claim)).not.toContain('tier-from-measured-evidence');
  });
});
