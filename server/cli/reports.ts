import path from 'node:path';
import type { GateResult } from '../../schemas/bundle-files.js';
import type { ClaimsLedger } from '../../schemas/claims-ledger.js';
import type { DecisionResult } from '../../schemas/decision.js';
import type { ClaimVerdicts } from '../../schemas/evidence-manifest.js';
import type { BaselineComparison, RunResults } from '../../schemas/run-results.js';
import { claimsAnsweredBy, coverageLine } from '../claims/claims-ledgers.js';

export type WorkloadOutcome =
  | {
      kind: 'bundle';
      file: string;
      workloadId: string;
      skill: string;
      bundleId: string;
      dir: string;
      seconds: number;
      gates: GateResult[];
      verdicts: ClaimVerdicts;
      baseline: BaselineComparison;
    }
  | { kind: 'error'; file: string; workloadId: string; seconds: number; reason: string };

/** Each gate of a measured workload that regressed against its baseline. */
export function regressionsOf(
  outcomes: WorkloadOutcome[],
): { workloadId: string; file: string; baselineBundleId: string; gate: string; reason: string }[] {
  return outcomes.flatMap((o) =>
    o.kind === 'bundle' && o.baseline.status === 'compared'
      ? o.baseline.regressions.map((r) => ({
          workloadId: o.workloadId,
          file: o.file,
          baselineBundleId: (o.baseline as { baselineBundleId: string }).baselineBundleId,
          ...r,
        }))
      : [],
  );
}

// Control characters (ANSI colours from a browser error, say) are not allowed in XML 1.0.
// biome-ignore lint/suspicious/noControlCharactersInRegex: matching control characters is this pattern's purpose
const CONTROL = /[\u0000-\u0008\u000b\u000c\u000e-\u001f\u007f]/g;
const xml = (s: string) =>
  s.replace(CONTROL, '').replace(/[<>&"']/g, (c) => ({ '<': '&lt;', '>': '&gt;', '&': '&amp;', '"': '&quot;', "'": '&apos;' })[c]!);
/** One table cell or list line of markdown: no pipes, no line breaks. */
const md = (s: string) =>
  s
    .replace(CONTROL, '')
    .replace(/\s*\n\s*/g, ' ')
    .replace(/\|/g, '\\|');

/** One test case per workload x gate and per decision; a workload that could not be measured is one errored case. */
export function junitXml(outcomes: WorkloadOutcome[], strict: boolean, decisions: DecisionResult[] = []): string {
  const suites = outcomes.map((o) => {
    if (o.kind === 'error') {
      return `  <testsuite name="${xml(o.workloadId)}" tests="1" failures="0" errors="1" skipped="0" time="${o.seconds.toFixed(3)}">\n    <testcase classname="${xml(o.workloadId)}" name="measure" time="${o.seconds.toFixed(3)}"><error message="${xml(o.reason)}"/></testcase>\n  </testsuite>`;
    }
    const cases = o.gates.map((g) => {
      const body =
        g.verdict === 'FAIL' || (strict && g.verdict === 'INSUFFICIENT_EVIDENCE')
          ? `<failure message="${xml(`${g.verdict}: ${g.reason}`)}"/>`
          : g.verdict === 'INSUFFICIENT_EVIDENCE'
            ? `<skipped message="${xml(`INSUFFICIENT_EVIDENCE: ${g.reason}`)}"/>`
            : '';
      return `    <testcase classname="${xml(o.workloadId)}" name="${xml(g.id)}">${body}</testcase>`;
    });
    const failures = o.gates.filter((g) => g.verdict === 'FAIL' || (strict && g.verdict === 'INSUFFICIENT_EVIDENCE')).length;
    const skipped = strict ? 0 : o.gates.filter((g) => g.verdict === 'INSUFFICIENT_EVIDENCE').length;
    return `  <testsuite name="${xml(o.workloadId)}" tests="${o.gates.length}" failures="${failures}" errors="0" skipped="${skipped}" time="${o.seconds.toFixed(3)}">\n${cases.join('\n')}\n  </testsuite>`;
  });
  if (decisions.length) {
    const failing = (v: string) => v === 'FAIL' || (strict && v === 'INSUFFICIENT_EVIDENCE');
    const cases = decisions.map((d) => {
      const body = failing(d.verdict)
        ? `<failure message="${xml(`${d.verdict}: ${d.reason}`)}"/>`
        : d.verdict === 'INSUFFICIENT_EVIDENCE'
          ? `<skipped message="${xml(`INSUFFICIENT_EVIDENCE: ${d.reason}`)}"/>`
          : '';
      return `    <testcase classname="decisions" name="${xml(`${d.skill}/${d.claim}`)}">${body}</testcase>`;
    });
    const failures = decisions.filter((d) => failing(d.verdict)).length;
    const skipped = strict ? 0 : decisions.filter((d) => d.verdict === 'INSUFFICIENT_EVIDENCE').length;
    suites.push(
      `  <testsuite name="decisions" tests="${decisions.length}" failures="${failures}" errors="0" skipped="${skipped}" time="0">\n${cases.join('\n')}\n  </testsuite>`,
    );
  }
  return `<?xml version="1.0" encoding="UTF-8"?>\n<testsuites name="render-evidence">\n${suites.join('\n')}\n</testsuites>\n`;
}

/**
 * Per bundle, the seed claims its gates answer (from the skill's claims ledger) with each answering
 * gate's verdict in this run; then each skill's ledger coverage.
 */
function claimsSection(outcomes: WorkloadOutcome[], ledgers: ClaimsLedger[]): string[] {
  const bundles = outcomes.filter((o): o is Extract<WorkloadOutcome, { kind: 'bundle' }> => o.kind === 'bundle');
  const skills = [...new Set(bundles.map((o) => o.skill))];
  const lines: string[] = [];
  for (const o of bundles) {
    const ledger = ledgers.find((l) => l.skill === o.skill);
    const answered = ledger ? claimsAnsweredBy(ledger, o.workloadId) : [];
    if (answered.length === 0) continue;
    const verdict = (id: string) => o.gates.find((g) => g.id === id)?.verdict ?? 'not run';
    lines.push(
      `- ${o.workloadId}: ${answered.map(({ claim, gates }) => `${claim.id} (${claim.status}; ${gates.map((g) => `${g} ${verdict(g)}`).join(', ')})`).join('; ')}`,
    );
  }
  const coverage = skills.flatMap((skill) => {
    const ledger = ledgers.find((l) => l.skill === skill);
    return ledger ? [`- ${skill}: ${coverageLine(ledger)}`] : [];
  });
  return [
    ...(coverage.length ? ['', '## Claims ledger coverage', '', ...coverage] : []),
    ...(lines.length ? ['', '## Seed claims each bundle answers', '', ...lines] : []),
  ];
}

/** Each computed decision: the row chosen (or why none), then every row's verdict as its evidence. */
function decisionsSection(decisions: DecisionResult[]): string[] {
  if (decisions.length === 0) return [];
  return [
    '',
    '## Decisions',
    '',
    ...decisions.flatMap((d) => [
      `- ${d.skill} / ${d.claim}: ${d.verdict}${d.selectedRow ? `, row ${d.selectedRow} selected` : ''}: ${md(d.reason)}`,
      ...d.rows.map(
        (r, i) => `  ${i + 1}. ${r.id} (${r.workload}${r.bundleId ? `, \`${r.bundleId}\`` : ''}): ${r.verdict}, ${md(r.reason)}`,
      ),
    ]),
  ];
}

export function summaryMarkdown(
  outcomes: WorkloadOutcome[],
  exitCode: number,
  ledgers: ClaimsLedger[] = [],
  decisions: DecisionResult[] = [],
): string {
  const lines = [
    '# render-evidence run',
    '',
    `Exit code ${exitCode}.`,
    '',
    '| workload | bundle | gates | verdicts | seconds |',
    '|---|---|---|---|---|',
  ];
  for (const o of outcomes) {
    if (o.kind === 'error') lines.push(`| ${o.workloadId} | not measured: ${md(o.reason)} | | | ${o.seconds.toFixed(1)} |`);
    else {
      const c = (v: string) => o.gates.filter((g) => g.verdict === v).length;
      const verdicts = Object.entries(o.verdicts)
        .map(([k, v]) => `${k} ${v}`)
        .join(', ');
      lines.push(
        `| ${o.workloadId} | \`${o.bundleId}\` | ${c('PASS')} pass, ${c('FAIL')} fail, ${c('INSUFFICIENT_EVIDENCE')} insufficient | ${verdicts} | ${o.seconds.toFixed(1)} |`,
      );
    }
  }
  const failed = outcomes.flatMap((o) =>
    o.kind === 'bundle' ? o.gates.filter((g) => g.verdict === 'FAIL').map((g) => `- ${o.workloadId} / ${g.id}: ${md(g.reason)}`) : [],
  );
  const insufficient = outcomes.flatMap((o) =>
    o.kind === 'bundle'
      ? o.gates.filter((g) => g.verdict === 'INSUFFICIENT_EVIDENCE').map((g) => `- ${o.workloadId} / ${g.id}: ${md(g.reason)}`)
      : [],
  );
  const regressed = regressionsOf(outcomes).map((r) => `- ${r.workloadId} / ${r.gate} against \`${r.baselineBundleId}\`: ${md(r.reason)}`);
  if (failed.length) lines.push('', '## Failed gates', '', ...failed);
  if (regressed.length) lines.push('', '## Regressed against the baseline', '', ...regressed);
  if (insufficient.length) lines.push('', '## Insufficient evidence (fails the job only with --strict)', '', ...insufficient);
  lines.push(...decisionsSection(decisions));
  lines.push(...claimsSection(outcomes, ledgers));
  return `${lines.join('\n')}\n`;
}

/** results.json: the run as data, every workload with its gates (verdict, labelled value and CI) and its baseline comparison. */
export function runResults(
  outcomes: WorkloadOutcome[],
  run: {
    outDir: string;
    version: string;
    startedAt: string;
    finishedAt: string;
    exitCode: 0 | 1 | 2 | 3;
    strict: boolean;
    baseline: string | undefined;
    decisions?: DecisionResult[];
  },
): RunResults {
  const gates = outcomes.flatMap((o) => (o.kind === 'bundle' ? o.gates : []));
  const count = (v: string) => gates.filter((g) => g.verdict === v).length;
  return {
    resultsVersion: 1,
    tool: { name: 'render-evidence', version: run.version },
    startedAt: run.startedAt,
    finishedAt: run.finishedAt,
    exitCode: run.exitCode,
    strict: run.strict,
    baseline: run.baseline ?? null,
    totals: {
      workloads: outcomes.length,
      measured: outcomes.filter((o) => o.kind === 'bundle').length,
      notMeasured: outcomes.filter((o) => o.kind === 'error').length,
      gatesPassed: count('PASS'),
      gatesFailed: count('FAIL'),
      gatesInsufficient: count('INSUFFICIENT_EVIDENCE'),
      regressions: regressionsOf(outcomes).length,
    },
    workloads: outcomes.map((o) =>
      o.kind === 'bundle'
        ? {
            status: 'measured',
            workloadId: o.workloadId,
            file: o.file,
            bundleId: o.bundleId,
            bundlePath: path.relative(run.outDir, o.dir) || '.',
            seconds: o.seconds,
            claimVerdicts: o.verdicts,
            gates: o.gates,
            baseline: o.baseline,
          }
        : { status: 'not-measured', workloadId: o.workloadId, file: o.file, seconds: o.seconds, reason: o.reason },
    ),
    decisions: run.decisions ?? [],
  };
}
