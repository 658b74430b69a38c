import type { BundleSummary } from '../../schemas/api.js';
import { type ClaimsLedger, gatesOf } from '../../schemas/claims-ledger.js';
import { coverageLine } from '../claims/claims-ledgers.js';
import { html, page, verdictBadge } from './html.js';

/**
 * One skill's claims ledger: every claim of its seed, its status, and the latest verdict of each
 * gate that answers it (from the newest bundle of that gate's workload, if it has run).
 */
export function coveragePage(ledger: ClaimsLedger, latest: Map<string, BundleSummary>): string {
  const rows = ledger.claims.map((c) => {
    const gates = gatesOf(c).map((ref) => {
      const b = latest.get(ref.workload);
      const point = b?.gatePoints.find((g) => g.id === ref.gate);
      const verdict = point
        ? html` ${verdictBadge(point.verdict)} <a href="/bundles/${encodeURIComponent(b!.id)}"><small>${b!.createdAt.replace('T', ' ').replace(/\.\d+Z$/, 'Z')}</small></a>`
        : html` <small>not run yet</small>`;
      return html`<li><a href="/workloads/${encodeURIComponent(ref.workload)}">${ref.workload}</a> / <code>${ref.gate}</code>${verdict}</li>`;
    });
    const evidence =
      c.status === 'not-gated'
        ? html`<small>${c.reason}</small>`
        : html`<ul>${gates}</ul>${c.status === 'gated' && c.brokenVariant ? html`<small>broken variant: ${c.brokenVariant.workload} with ${JSON.stringify(c.brokenVariant.graph)}${c.brokenVariant.features ? ` features [${c.brokenVariant.features.join(', ')}]` : ''} fails ${c.brokenVariant.gate}</small>` : ''}${c.status === 'gated' ? (c.refusals ?? []).map((r) => html`<div><small>refused with “${r.error}” (${r.test})</small></div>`) : ''}`;
    return html`<tr id="${c.id}" class="claim-${c.status}">
      <td><code>${c.id}</code><br><small>${c.section}</small></td>
      <td>${c.quote}${c.note ? html`<br><small>${c.note}</small>` : ''}</td>
      <td>${c.kind}</td>
      <td><strong>${c.status}</strong></td>
      <td>${evidence}</td>
    </tr>`;
  });
  const body = html`<header><p><a href="/">All workloads</a></p><h1>Claims of ${ledger.skill}</h1>
    <p>${coverageLine(ledger)}. Seed: <code>${ledger.seed}</code>. Verdicts are the latest run of each answering gate's workload.</p></header>
  <main><div class="table-wrap"><table aria-label="Claims of ${ledger.skill}">
    <thead><tr><th scope="col">Claim</th><th scope="col">Seed's words</th><th scope="col">Kind</th><th scope="col">Status</th><th scope="col">Answering gates (latest verdict) or reason</th></tr></thead>
    <tbody>${rows.length ? rows : html`<tr><td colspan="5">No claims listed yet: this ledger is ${ledger.coverage}.</td></tr>`}</tbody>
  </table></div></main>`;
  return page(`render-evidence: claims of ${ledger.skill}`, body);
}
