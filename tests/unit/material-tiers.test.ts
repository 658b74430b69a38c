import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import type { MetricValue } from '../../schemas/bundle-files.js';
import type { Decision } from '../../schemas/decision.js';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { loadLedgers } from '../../server/claims/claims-ledgers.js';
import { decide, type RowEvidence, runDecisions } from '../../server/gates/decisions.js';
import { evaluateGate, type GateContext } from '../../server/gates/evaluate-gates.js';

const ledgers = await loadLedgers();
const materials = ledgers.find((l) => l.skill === 'threejs-procedural-materials')!;
const claim = materials.claims.find((c) => c.id === 'tier-from-measured-evidence')!;
const table = (claim.status !== 'not-gated' && claim.decision) as Decision;
const manifest = (id: string) =>
  WorkloadManifest.parse(JSON.parse(readFileSync(new URL(`../../workloads/materials/${id}.json`, import.meta.url), 'utf8')));

/** What a tier's run measured: whole-frame GPU and CPU p95 (ms) and peak live bytes. */
interface Measured {
  gpuP95?: number;
  cpuP95?: number;
  liveBytes?: number;
}
const value = (v: number, unit: string): MetricValue => ({ value: v, unit, label: 'Measured', source: 'test input' });
const metricOf = (m: Measured): Record<string, MetricValue | undefined> => ({
  'timing.main.p95': m.gpuP95 === undefined ? undefined : value(m.gpuP95, 'ms'),
  'cpu.main.p95': m.cpuP95 === undefined ? undefined : value(m.cpuP95, 'ms'),
  'materials.memory.peak-live-bytes': m.liveBytes === undefined ? undefined : value(m.liveBytes, 'bytes'),
});

/** A tier workload's shipped gates evaluated on these values: the evidence its decision row reads. */
function tier(id: string, m: Measured, adapterClass: GateContext['adapterClass']): RowEvidence {
  const metrics = metricOf(m);
  return {
    workloadId: id,
    bundleId: `${id}-b1`,
    gates: manifest(id).gates.map((g) => evaluateGate(g, metrics[g.metric], { adapterClass, unavailable: [] })),
  };
}

// Inside the tiers' Authored limits (16.7 ms, 4 MiB), in the range the software adapter measured.
const within: Measured = { gpuP95: 5, cpuP95: 3, liveBytes: 460_000 };
const overFrame: Measured = { ...within, gpuP95: 20 };
const run = (full: Measured, budgeted: Measured, minimum: Measured, adapterClass: GateContext['adapterClass'] = 'hardware') => [
  tier('triplanar-frame-budget', full, adapterClass),
  tier('triplanar-budgeted-tier', budgeted, adapterClass),
  tier('triplanar-minimum-tier', minimum, adapterClass),
];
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
    const d = choose(run(within, within, within, 'software'));
    expect(d).toMatchObject({ verdict: 'INSUFFICIENT_EVIDENCE', selectedRow: null });
    expect(d.reason).toBe(
      'row 1 (full) is undecided (undecided: gpu-frame-p95-within-budget INSUFFICIENT_EVIDENCE), so no later row may be chosen',
    );
    expect(d.rows.map((r) => r.verdict)).toEqual(['INSUFFICIENT_EVIDENCE', 'INSUFFICIENT_EVIDENCE', 'PASS']);
  });

  it('off hardware a Full tier over its CPU p95 is inadmissible, and Budgeted is then undecided: still no tier', () => {
    const d = choose(run({ ...within, cpuP95: 17 }, within, within, 'software'));
    expect(d.rows.map((r) => r.verdict)).toEqual(['FAIL', 'INSUFFICIENT_EVIDENCE', 'PASS']);
    expect(d.rows[0]!.reason).toBe('inadmissible: cpu-frame-p95-within-budget FAIL');
    expect(d).toMatchObject({ verdict: 'INSUFFICIENT_EVIDENCE', selectedRow: null });
  });

  it('on hardware the Full tier inside its whole-frame limits is chosen', () => {
    expect(choose(run(within, within, within))).toMatchObject({ verdict: 'PASS', selectedRow: 'full' });
  });

  it('a Full tier that misses its frame gate moves the choice to Budgeted', () => {
    const d = choose(run(overFrame, within, within));
    expect(d).toMatchObject({ verdict: 'PASS', selectedRow: 'budgeted' });
    expect(d.rows[0]!.reason).toBe('inadmissible: gpu-frame-p95-within-budget FAIL');
  });

  it('a Full tier over its live-byte limit moves the choice to Budgeted, whatever its GPU p95', () => {
    expect(choose(run({ ...within, liveBytes: 5 * 2 ** 20 }, within, within)).selectedRow).toBe('budgeted');
  });

  it('Budgeted still missing its target moves the choice to Minimum, which has no frame gate of its own', () => {
    expect(choose(run(overFrame, overFrame, overFrame))).toMatchObject({ verdict: 'PASS', selectedRow: 'minimum' });
  });

  it('a tier whose measurement is missing is undecided, not skipped', () => {
    const d = choose(run(overFrame, { cpuP95: 3, liveBytes: 460_000 }, within));
    expect(d).toMatchObject({ verdict: 'INSUFFICIENT_EVIDENCE', selectedRow: null });
    expect(d.reason).toMatch(/^row 2 \(budgeted\) is undecided/);
  });

  it('no tier within its limits is a FAIL', () => {
    const d = choose(run(overFrame, overFrame, { ...within, liveBytes: 5 * 2 ** 20 }));
    expect(d).toMatchObject({ verdict: 'FAIL', selectedRow: null });
    expect(d.reason).toBe(`no admissible row for ${table.route}`);
  });

  it('a folder run of the three tier workloads computes the choice; a run of only some does not', () => {
    const all = run(within, within, within, 'software');
    const ids = all.map((e) => e.workloadId);
    expect(runDecisions(ledgers, all, ids).map((d) => d.claim)).toContain('tier-from-measured-evidence');
    expect(runDecisions(ledgers, all.slice(1), ids.slice(1)).map((d) => d.claim)).not.toContain('tier-from-measured-evidence');
  });
});
