import type { GateResult } from '../../schemas/bundle-files.js';
import type { ClaimsLedger } from '../../schemas/claims-ledger.js';
import type { Decision, DecisionResult, DecisionRow, DecisionRowResult } from '../../schemas/decision.js';

/** What one measured workload of this run contributes to a decision. */
export interface RowEvidence {
  workloadId: string;
  bundleId: string;
  gates: GateResult[];
}

type RowVerdict = DecisionRowResult['verdict'];

/**
 * A row is admissible when all its acceptance gates PASS and no disqualifier PASSes; it is
 * inadmissible when an acceptance gate FAILs or a disqualifier PASSes; anything else (a gate not
 * run, not decided on this adapter) leaves it undecided.
 */
function judgeRow(row: DecisionRow, evidence: RowEvidence | undefined): DecisionRowResult {
  if (!evidence)
    return {
      id: row.id,
      workload: row.workload,
      bundleId: null,
      verdict: 'INSUFFICIENT_EVIDENCE',
      gates: [],
      reason: `workload ${row.workload} was not measured in this run`,
    };
  const verdictOf = (gate: string) => evidence.gates.find((g) => g.id === gate)?.verdict ?? 'INSUFFICIENT_EVIDENCE';
  const gates = [
    ...row.gates.map((gate) => ({ gate, role: 'acceptance' as const, verdict: verdictOf(gate) })),
    ...(row.disqualifiedBy ?? []).map((gate) => ({ gate, role: 'disqualifier' as const, verdict: verdictOf(gate) })),
  ];
  const failed = gates.filter((g) => (g.role === 'acceptance' ? g.verdict === 'FAIL' : g.verdict === 'PASS'));
  const open = gates.filter((g) => g.verdict !== 'PASS' && g.verdict !== 'FAIL');
  const verdict: RowVerdict = failed.length ? 'FAIL' : open.length ? 'INSUFFICIENT_EVIDENCE' : 'PASS';
  const names = (gs: typeof gates) => gs.map((g) => `${g.gate} ${g.verdict}`).join(', ');
  const reason =
    verdict === 'FAIL'
      ? `inadmissible: ${failed.map((g) => (g.role === 'acceptance' ? `${g.gate} FAIL` : `disqualifier ${g.gate} PASS`)).join(', ')}`
      : verdict === 'PASS'
        ? `admissible: ${names(gates)}`
        : `undecided: ${names(open)}`;
  return { id: row.id, workload: row.workload, bundleId: evidence.bundleId, verdict, gates, reason };
}

/**
 * The seed's "use the first row whose gate passes", computed: rows are judged in order; the first
 * admissible one is selected (PASS); an undecided row before it leaves the choice undecided
 * (INSUFFICIENT_EVIDENCE: a later row may not be chosen over a row that might pass); no admissible
 * row at all is a FAIL. Every row's verdict is kept as the evidence of the choice.
 */
export function decide(claim: string, skill: string, decision: Decision, evidence: RowEvidence[]): DecisionResult {
  const rows = decision.rows.map((row) =>
    judgeRow(
      row,
      evidence.find((e) => e.workloadId === row.workload),
    ),
  );
  const first = rows.findIndex((r) => r.verdict !== 'FAIL');
  const base = { claim, skill, rows };
  if (first === -1) return { ...base, verdict: 'FAIL', selectedRow: null, reason: `no admissible row for ${decision.route}` };
  const row = rows[first]!;
  if (row.verdict === 'PASS')
    return {
      ...base,
      verdict: 'PASS',
      selectedRow: row.id,
      reason: `row ${first + 1} (${row.id}) is the first admissible row for ${decision.route}${first ? `; rows before it are inadmissible` : ''}`,
    };
  return {
    ...base,
    verdict: 'INSUFFICIENT_EVIDENCE',
    selectedRow: null,
    reason: `row ${first + 1} (${row.id}) is undecided (${row.reason}), so no later row may be chosen`,
  };
}

/**
 * Every decision the ledgers hold whose row workloads this run all set out to measure (`attempted`:
 * measured or failed); a run of only some of them is not the decision's run.
 */
export function runDecisions(ledgers: ClaimsLedger[], evidence: RowEvidence[], attempted: string[]): DecisionResult[] {
  return ledgers.flatMap((ledger) =>
    ledger.claims.flatMap((c) =>
      c.status !== 'not-gated' && c.decision && c.decision.rows.every((r) => attempted.includes(r.workload))
        ? [decide(c.id, ledger.skill, c.decision, evidence)]
        : [],
    ),
  );
}
