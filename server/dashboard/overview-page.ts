import type { BundleSummary } from '../../schemas/api.js';
import { html, page, verdictBadge } from './html.js';

const CLAIMS = ['visualCorrectness', 'mechanismCorrectness', 'performanceCompliance', 'gpuAttribution', 'lifecycleStability'] as const;

/** Every bundle, newest first: workload, time, adapter class, claim verdicts, gate counts. */
export function overviewPage(bundles: BundleSummary[]): string {
  const rows = bundles.map(
    (b) => html`<tr>
      <td><a href="/bundles/${encodeURIComponent(b.id)}">${b.workloadId}</a><br><small>${b.title}</small></td>
      <td><time datetime="${b.createdAt}">${b.createdAt.replace('T', ' ').replace(/\.\d+Z$/, 'Z')}</time></td>
      <td>${b.adapterClass}<br><small>${b.adapter}</small></td>
      <td>${CLAIMS.map((c) => html`<div>${c}: ${verdictBadge(b.claimVerdicts[c])}</div>`)}</td>
      <td>${b.gates.passed} passed, ${b.gates.failed} failed, ${b.gates.insufficient} insufficient</td>
    </tr>`,
  );
  const body = html`<header><h1>render-evidence</h1><p>${bundles.length} bundle(s). Verdicts are computed from gates measured in each run.</p></header>
  <main><div class="table-wrap"><table aria-label="Evidence bundles">
    <thead><tr><th scope="col">Workload</th><th scope="col">When</th><th scope="col">Adapter</th><th scope="col">Claims</th><th scope="col">Gates</th></tr></thead>
    <tbody>${rows.length ? rows : html`<tr><td colspan="5">No bundles yet: POST a manifest to /v1/workloads.</td></tr>`}</tbody>
  </table></div></main>`;
  return page('render-evidence: bundles', body);
}
