import { describe, expect, it } from 'vitest';
import type { GateResult } from '../../schemas/bundle-files.js';
import { ClaimsLedger } from '../../schemas/claims-ledger.js';
import type { ClaimVerdicts } from '../../schemas/evidence-manifest.js';
import { type BaselineComparison, RunResults } from '../../schemas/run-results.js';
import { annotations } from '../../server/cli/github-actions.js';
import { junitXml, runResults, summaryMarkdown, type WorkloadOutcome } from '../../server/cli/reports.js';

function g(id: string, verdict: GateResult['verdict'], reason = `${id} reason`): GateResult {
  return {
    id,
    claim: 'mechanismCorrectness',
    metric: 'test.metric',
    value: null,
    comparison: '<=',
    threshold: { value: 1, unit: 'ms', label: 'Gated', source: 'test' },
    verdict,
    reason,
  };
}
const verdicts: ClaimVerdicts = {
  visualCorrectness: 'PASS',
  mechanismCorrectness: 'FAIL',
  performanceCompliance: 'NOT_CLAIMED',
  gpuAttribution: 'NOT_CLAIMED',
  lifecycleStability: 'NOT_CLAIMED',
};
const bundle = (workloadId: string, gates: GateResult[], baseline: BaselineComparison = { status: 'not-compared' }): WorkloadOutcome => ({
  kind: 'bundle',
  file: `${workloadId}.json`,
  workloadId,
  skill: 'threejs-ambient-contact-shading',
  bundleId: `${workloadId}-b1`,
  dir: `/out/${workloadId}-b1`,
  seconds: 1.5,
  gates,
  verdicts,
  baseline,
});
const error: WorkloadOutcome = {
  kind: 'error',
  file: 'aurora-slab.json',
  workloadId: 'aurora-slab',
  seconds: 0.5,
  reason: 'no WebGPU adapter | fallback refused',
};

const outcomes = [
  bundle('gtao', [g('taps', 'PASS'), g('budget', 'FAIL'), g('attributed', 'INSUFFICIENT_EVIDENCE')]),
  bundle('plate', [g('f0', 'PASS')]),
  error,
];
const count = (s: string, re: RegExp) => s.match(re)?.length ?? 0;

describe('junitXml', () => {
  it('has one testcase per workload x gate, plus one per errored workload', () => {
    const x = junitXml(outcomes, false);
    // 3 + 1 gates + 1 error case = 5
    expect(count(x, /<testcase /g)).toBe(5);
    expect(count(x, /<testsuite /g)).toBe(3);
    expect(x).toContain('<testcase classname="gtao" name="taps"></testcase>');
    expect(x.startsWith('<?xml version="1.0" encoding="UTF-8"?>\n<testsuites name="render-evidence">\n')).toBe(true);
  });

  it('FAIL -> <failure>; INSUFFICIENT_EVIDENCE -> <skipped> unless strict, then <failure>', () => {
    const x = junitXml(outcomes, false);
    expect(x).toContain('<testcase classname="gtao" name="budget"><failure message="FAIL: budget reason"/></testcase>');
    expect(x).toContain(
      '<testcase classname="gtao" name="attributed"><skipped message="INSUFFICIENT_EVIDENCE: attributed reason"/></testcase>',
    );
    expect(x).toContain('<testsuite name="gtao" tests="3" failures="1" errors="0" skipped="1" time="1.500">');

    const s = junitXml(outcomes, true);
    expect(s).toContain(
      '<testcase classname="gtao" name="attributed"><failure message="INSUFFICIENT_EVIDENCE: attributed reason"/></testcase>',
    );
    expect(count(s, /<skipped /g)).toBe(0);
    expect(s).toContain('<testsuite name="gtao" tests="3" failures="2" errors="0" skipped="0" time="1.500">');
  });

  it('an errored workload is one <error> case', () => {
    const x = junitXml([error], true);
    expect(count(x, /<error /g)).toBe(1);
    expect(count(x, /<testcase /g)).toBe(1);
    expect(x).toContain('<testsuite name="aurora-slab" tests="1" failures="0" errors="1" skipped="0" time="0.500">');
    expect(x).toContain(
      '<testcase classname="aurora-slab" name="measure" time="0.500"><error message="no WebGPU adapter | fallback refused"/></testcase>',
    );
  });

  it('escapes XML special characters in names and messages', () => {
    const x = junitXml([bundle('w', [g('g', 'FAIL', `2.5 ms > 2 ms & "budget" isn't <met>`)])], false);
    expect(x).toContain('<failure message="FAIL: 2.5 ms &gt; 2 ms &amp; &quot;budget&quot; isn&apos;t &lt;met&gt;"/>');
    const e = junitXml([{ ...error, workloadId: 'a<b>&"c"', reason: '&lt; already escaped' }], false);
    expect(e).toContain('<testsuite name="a&lt;b&gt;&amp;&quot;c&quot;"');
    // escaping is one pass: an existing entity's & is escaped once, not twice
    expect(e).toContain('message="&amp;lt; already escaped"');
  });
});

describe('summaryMarkdown', () => {
  it('tabulates each workload and lists failed and insufficient gates', () => {
    const md = summaryMarkdown(outcomes, 1);
    expect(md).toContain('Exit code 1.');
    expect(md).toContain(
      '| gtao | `gtao-b1` | 1 pass, 1 fail, 1 insufficient | visualCorrectness PASS, mechanismCorrectness FAIL, performanceCompliance NOT_CLAIMED, gpuAttribution NOT_CLAIMED, lifecycleStability NOT_CLAIMED | 1.5 |',
    );
    // pipes in an error reason are escaped so the table keeps its columns
    expect(md).toContain('| aurora-slab | not measured: no WebGPU adapter \\| fallback refused | | | 0.5 |');
    expect(md).toContain('## Failed gates\n\n- gtao / budget: budget reason');
    expect(md).toContain('## Insufficient evidence (fails the job only with --strict)\n\n- gtao / attributed: attributed reason');
    expect(md.endsWith('\n')).toBe(true);
  });

  it('has no gate sections when everything passed', () => {
    const md = summaryMarkdown([bundle('plate', [g('f0', 'PASS')])], 0);
    expect(md).not.toContain('## Failed gates');
    expect(md).not.toContain('## Insufficient evidence');
  });
});

describe('report escaping of hostile reasons', () => {
  it('drops control characters from XML and keeps a markdown row on one line', () => {
    const o = { kind: 'error' as const, file: 'f.json', workloadId: 'w', seconds: 1, reason: 'boom\u001b[31m red\nsecond | line' };
    const xmlOut = junitXml([o], false);
    expect(xmlOut).not.toContain('\u001b');
    const row = summaryMarkdown([o], 2)
      .split('\n')
      .find((l) => l.startsWith('| w |'))!;
    expect(row).toContain('boom[31m red second \\| line');
  });
});

describe('baseline regressions in the reports', () => {
  const regressed = bundle('plate', [g('f0', 'FAIL', 'f0 0.06 > 0.05')], {
    status: 'compared',
    baselineBundleId: 'plate-b0',
    regressions: [{ gate: 'f0', reason: 'PASS in the baseline, FAIL now' }],
  });

  it('summary.md lists each regressed gate with the baseline bundle', () => {
    const md = summaryMarkdown([regressed], 1);
    expect(md).toContain('## Regressed against the baseline\n\n- plate / f0 against `plate-b0`: PASS in the baseline, FAIL now');
    expect(
      summaryMarkdown([bundle('plate', [g('f0', 'PASS')], { status: 'compared', baselineBundleId: 'plate-b0', regressions: [] })], 0),
    ).not.toContain('Regressed');
  });

  it('results.json holds every workload, gate, verdict and comparison, and validates against its schema', () => {
    const r = runResults([...outcomes, regressed], {
      outDir: '/out',
      version: '0.1.0',
      startedAt: '2026-01-01T00:00:00.000Z',
      finishedAt: '2026-01-01T00:00:05.000Z',
      exitCode: 2,
      strict: false,
      baseline: 'http://server',
    });
    expect(RunResults.safeParse(r).error).toBeUndefined();
    expect(r.totals).toEqual({
      workloads: 4,
      measured: 3,
      notMeasured: 1,
      gatesPassed: 2,
      gatesFailed: 2,
      gatesInsufficient: 1,
      regressions: 1,
    });
    expect(r.workloads[0]).toMatchObject({ status: 'measured', bundlePath: 'gtao-b1', baseline: { status: 'not-compared' } });
    expect(r.workloads[0]!.status === 'measured' && r.workloads[0]!.gates.map((x) => x.verdict)).toEqual([
      'PASS',
      'FAIL',
      'INSUFFICIENT_EVIDENCE',
    ]);
    expect(r.workloads[2]).toMatchObject({ status: 'not-measured', reason: 'no WebGPU adapter | fallback refused' });
    // A verdict a gate did not compute cannot be written.
    expect(RunResults.safeParse({ ...r, exitCode: 4 }).success).toBe(false);
  });
});

describe('GitHub Actions annotations', () => {
  it('one ::error per failed gate, unmeasured workload and regression, escaped as the toolkit escapes', () => {
    const hostile = bundle('w', [g('g', 'FAIL', '50% over, see:\nline two'), g('ok', 'PASS')], {
      status: 'compared',
      baselineBundleId: 'w-b0',
      regressions: [{ gate: 'g', reason: 'PASS in the baseline, FAIL now' }],
    });
    const lines = annotations([hostile, error], false, '/repo');
    expect(lines).toEqual([
      '::error file=w.json,title=w / g%3A FAIL::50%25 over, see:%0Aline two',
      '::error file=aurora-slab.json,title=aurora-slab%3A not measured::no WebGPU adapter | fallback refused',
      '::error file=w.json,title=w / g%3A regressed::against w-b0: PASS in the baseline, FAIL now',
    ]);
    expect(annotations(outcomes, false, '/repo').filter((l) => l.includes('attributed'))).toEqual([]);
    expect(annotations(outcomes, true, '/repo').filter((l) => l.includes('attributed'))).toHaveLength(1);
  });
});

describe('summaryMarkdown: seed claims', () => {
  const ledger = ClaimsLedger.parse({
    ledgerVersion: 1,
    skill: 'threejs-ambient-contact-shading',
    seed: 'seed.txt',
    coverage: 'complete',
    claims: [
      {
        id: 'taps-formula',
        quote: '2 * D * S',
        section: 'Quality gates',
        kind: 'numeric-formula',
        status: 'gated',
        gates: [{ workload: 'gtao', gate: 'taps' }],
      },
      {
        id: 'budget',
        quote: 'deltaAO <= budget',
        section: 'Budget',
        kind: 'budget',
        status: 'hardware-only',
        gates: [{ workload: 'gtao', gate: 'budget' }],
      },
      {
        id: 'abi',
        quote: 'latch the snapshot',
        section: 'Physics',
        kind: 'identity-contract',
        status: 'not-gated',
        reason: 'no physics ABI in the harness',
      },
    ],
  });

  it('lists the claims each bundle answers with the verdicts of its gates, and the skill coverage', () => {
    const md = summaryMarkdown(outcomes, 1, [ledger]);
    expect(md).toContain('- threejs-ambient-contact-shading: gated 1 / hardware-only 1 / not-gated 1 of 3 (67% gated or hardware-only)');
    expect(md).toContain('- gtao: taps-formula (gated; taps PASS); budget (hardware-only; budget FAIL)');
    expect(md).not.toContain('- plate:');
  });
});
