import type { BundleSummary, WorkerInfo } from '../../schemas/api.js';
import { baselineRegressions } from '../gates/baseline-regressions.js';
import { html, page, type Raw, verdictBadge } from './html.js';
import { type PageLinks, SERVICE_LINKS } from './links.js';
import { keyGate, seriesOf, trendSvg } from './trend-svg.js';
import { workersSection } from './workers-section.js';

export const CLAIMS = [
  'visualCorrectness',
  'mechanismCorrectness',
  'performanceCompliance',
  'gpuAttribution',
  'lifecycleStability',
] as const;

export interface OverviewFilter {
  skill?: string | undefined;
  /** A claim verdict any claim of the latest bundle has, or FAIL for "a gate failed". */
  verdict?: string | undefined;
  adapter?: string | undefined;
}

/** Gates of a run that regressed against the approved baseline (the rule `run --baseline` applies). */
export function regressions(latest: BundleSummary, baseline: BundleSummary | undefined): string[] {
  if (!baseline || baseline.id === latest.id) return [];
  return baselineRegressions(baseline.gatePoints, latest.gatePoints).map((r) => r.gate);
}

function matches(latest: BundleSummary, f: OverviewFilter): boolean {
  if (f.skill && latest.skill !== f.skill) return false;
  if (f.adapter && latest.adapterClass !== f.adapter) return false;
  if (f.verdict === 'FAIL' && latest.gates.failed === 0 && !Object.values(latest.claimVerdicts).includes('FAIL')) return false;
  if (f.verdict && f.verdict !== 'FAIL' && !Object.values(latest.claimVerdicts).includes(f.verdict as never)) return false;
  return true;
}

const select = (name: string, label: string, options: string[], current: string | undefined) =>
  html`<label>${label} <select name="${name}"><option value="">any</option>${options.map((o) => html`<option value="${o}" ${o === current ? 'selected' : ''}>${o.replace('_', ' ')}</option>`)}</select></label>`;

/** A row per workload (histories newest first): its latest verdicts and gates, adapter, when, and the trend of its key metric. */
export function workloadRows(histories: BundleSummary[][], baselines: Map<string, BundleSummary>, links: PageLinks = SERVICE_LINKS): Raw[] {
  return histories.map((history) => {
    const b = history[0]!;
    const key = keyGate(history);
    const regressed = regressions(b, baselines.get(b.workloadId));
    return html`<tr>
      <td><a href="${links.workload(b.workloadId) ?? links.bundle(b.id)}">${b.workloadId}</a><br><small>${b.title}</small><br><small>${b.skill}</small></td>
      <td><a href="${links.bundle(b.id)}"><time datetime="${b.createdAt}">${b.createdAt.replace('T', ' ').replace(/\.\d+Z$/, 'Z')}</time></a><br><small>${history.length} run(s)</small>${b.workerId ? html`<br><small>by <code>${b.workerId}</code></small>` : ''}</td>
      <td>${b.adapterClass}<br><small>${b.adapter}</small></td>
      <td>${CLAIMS.map((c) => html`<div>${c}: ${verdictBadge(b.claimVerdicts[c])}</div>`)}</td>
      <td>${b.gates.passed} passed, ${b.gates.failed} failed, ${b.gates.insufficient} insufficient${regressed.length ? html`<br><strong class="regressed">${regressed.length} regressed vs baseline: ${regressed.join(', ')}</strong>` : ''}</td>
      <td>${key ? html`${trendSvg(seriesOf(history, key), { width: 140, height: 32, label: `trend of ${key}` })}<br><small>${key}</small>` : html`<small>no measured value</small>`}</td>
    </tr>`;
  });
}

/** The table workloadRows() fills. */
export function workloadTable(rows: Raw[], empty: string): Raw {
  return html`<div class="table-wrap"><table aria-label="Workloads">
    <thead><tr><th scope="col">Workload</th><th scope="col">Latest run</th><th scope="col">Adapter</th><th scope="col">Claims</th><th scope="col">Gates</th><th scope="col">Trend</th></tr></thead>
    <tbody>${rows.length ? rows : html`<tr><td colspan="6">${empty}</td></tr>`}</tbody>
  </table></div>`;
}

/** Every workload's latest run, filterable, with the live job list, the workers and the claims coverage. */
export function overviewPage(
  histories: BundleSummary[][],
  baselines: Map<string, BundleSummary>,
  filter: OverviewFilter,
  workers: WorkerInfo[],
  ledgerSkills: string[] = [],
): string {
  const all = histories.map((h) => h[0]!);
  const shown = histories.filter((h) => matches(h[0]!, filter));
  const rows = workloadRows(shown, baselines);
  const body = html`<header><h1>render-evidence</h1><p>${shown.length} of ${all.length} workload(s). Verdicts are computed from gates measured in each run.</p>
    ${ledgerSkills.length ? html`<nav aria-label="Claims coverage"><p>Claims coverage: ${ledgerSkills.map((s, i) => html`${i ? ', ' : ''}<a href="/coverage/${encodeURIComponent(s)}">${s}</a>`)}</p></nav>` : ''}</header>
  <form class="filters" method="get" action="/" aria-label="Filter workloads">
    ${select('skill', 'Skill', [...new Set(all.map((b) => b.skill))].sort(), filter.skill)}
    ${select('verdict', 'Verdict', ['PASS', 'FAIL', 'INSUFFICIENT_EVIDENCE', 'NOT_CLAIMED'], filter.verdict)}
    ${select('adapter', 'Adapter', [...new Set(all.map((b) => b.adapterClass))].sort(), filter.adapter)}
    <button type="submit">Filter</button>
  </form>
  ${workersSection(workers)}
  <section aria-labelledby="live-title"><h2 id="live-title">Live</h2><ul id="live" aria-live="polite"><li>No running or queued jobs.</li></ul></section>
  <main id="workloads">${workloadTable(rows, all.length ? 'No workload matches the filter.' : 'No bundles yet: POST a manifest to /v1/workloads.')}</main>`;
  return page('render-evidence: workloads', body, { live: true });
}
