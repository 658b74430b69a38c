import type { BundleSummary } from '../../schemas/api.js';
import { html, page, verdictBadge } from './html.js';
import { CLAIMS, regressions } from './overview-page.js';
import { seriesOf, trendSvg } from './trend-svg.js';

/** One workload over time: every bundle, a trend per measured gate, compare and baseline controls. */
export function workloadPage(workloadId: string, history: BundleSummary[]): string {
  const baseline = history.find((b) => b.baseline);
  const gateIds = [...new Set(history.flatMap((b) => b.gatePoints.filter((g) => g.value !== null).map((g) => g.id)))];
  const trends = gateIds.map((id) => {
    const series = seriesOf(history, id);
    const unit = history.flatMap((b) => b.gatePoints).find((g) => g.id === id)?.unit ?? '';
    return html`<figure class="trend-figure">${trendSvg(series, { width: 320, height: 80, label: `${id} over ${history.length} runs` })}<figcaption>${id} <small>(${unit})</small></figcaption></figure>`;
  });
  const rows = history.map((b, i) => {
    const previous = history[i + 1];
    const flipped = previous
      ? b.gatePoints.filter((g) => previous.gatePoints.find((p) => p.id === g.id && p.verdict !== g.verdict)).map((g) => g.id)
      : [];
    const regressed = regressions(b, baseline);
    return html`<tr>
      <td><input type="radio" name="a" value="${b.id}" aria-label="compare ${b.id} as A" ${i === 1 ? 'checked' : ''}> <input type="radio" name="b" value="${b.id}" aria-label="compare ${b.id} as B" ${i === 0 ? 'checked' : ''}></td>
      <td><a href="/bundles/${encodeURIComponent(b.id)}"><time datetime="${b.createdAt}">${b.createdAt.replace('T', ' ').replace(/\.\d+Z$/, 'Z')}</time></a>${b.baseline ? html` <strong class="baseline">baseline</strong>` : ''}</td>
      <td>${b.adapterClass}<br><small>${b.adapter}</small></td>
      <td>${CLAIMS.map((c) => html`<div>${c}: ${verdictBadge(b.claimVerdicts[c])}</div>`)}</td>
      <td>${b.gates.passed} passed, ${b.gates.failed} failed, ${b.gates.insufficient} insufficient
        ${flipped.length ? html`<br><small class="flipped">changed since the run before: ${flipped.join(', ')}</small>` : ''}
        ${regressed.length ? html`<br><strong class="regressed">regressed vs baseline: ${regressed.join(', ')}</strong>` : ''}</td>
      <td>${b.baseline ? '' : html`<button type="button" class="approve" data-workload="${workloadId}" data-bundle="${b.id}">Approve as baseline</button>`}</td>
    </tr>`;
  });
  const body = html`<header><p><a href="/">All workloads</a></p><h1>${workloadId}</h1><p>${history.length} run(s)${baseline ? html`; baseline <a href="/bundles/${encodeURIComponent(baseline.id)}">${baseline.id}</a>` : '; no approved baseline'}.</p></header>
  <main>
    <h2 id="trends">Measured gates over time</h2><div class="trends" aria-labelledby="trends">${trends.length ? trends : html`<p>No gate carries a value yet.</p>`}</div>
    <h2 id="runs">Runs</h2>
    <form method="get" action="/compare" aria-labelledby="runs"><div class="table-wrap"><table aria-labelledby="runs">
      <thead><tr><th scope="col">A / B</th><th scope="col">When</th><th scope="col">Adapter</th><th scope="col">Claims</th><th scope="col">Gates</th><th scope="col">Baseline</th></tr></thead>
      <tbody>${rows}</tbody></table></div>
      <button type="submit">Compare A with B</button>
    </form>
    <p id="approve-status" role="status"></p>
  </main>`;
  return page(`render-evidence: ${workloadId}`, body, { approve: true });
}
