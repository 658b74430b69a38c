import type { BundleSummary } from '../../schemas/api.js';
import { html, page, verdictBadge } from './html.js';

const fmt = (v: number | null | undefined) =>
  v === null || v === undefined ? '—' : Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(3) : v.toPrecision(4);

/** Two bundles side by side: every gate's value and verdict in each, the difference, what changed; their final images. */
export function comparePage(a: BundleSummary, b: BundleSummary, images: { a: string[]; b: string[] }): string {
  // Heat maps for the final views both bundles hold (images/<arm>.<view>.png <-> readback <arm>.<view>).
  const shared = images.a.filter((p) => images.b.includes(p)).map((p) => p.replace(/^images\/|\.png$/g, ''));
  const ids = [...new Set([...a.gatePoints, ...b.gatePoints].map((g) => g.id))];
  const rows = ids.map((id) => {
    const ga = a.gatePoints.find((g) => g.id === id);
    const gb = b.gatePoints.find((g) => g.id === id);
    const changed = ga?.verdict !== gb?.verdict;
    const delta =
      ga?.value !== null && ga?.value !== undefined && gb?.value !== null && gb?.value !== undefined ? gb.value - ga.value : null;
    const ci = (g: typeof ga) => (g?.low !== undefined ? html` <small>[${fmt(g.low)}, ${fmt(g.high)}]</small>` : '');
    return html`<tr class="${changed ? 'changed' : ''}">
      <th scope="row">${id}${changed ? html` <strong>(verdict changed)</strong>` : ''}</th>
      <td>${fmt(ga?.value)}${ci(ga)} ${ga ? verdictBadge(ga.verdict) : 'absent'}</td>
      <td>${fmt(gb?.value)}${ci(gb)} ${gb ? verdictBadge(gb.verdict) : 'absent'}</td>
      <td>${fmt(delta)} <small>${gb?.unit ?? ga?.unit ?? ''}</small></td>
    </tr>`;
  });
  const figures = (side: 'a' | 'b', s: BundleSummary) =>
    images[side].map(
      (src) =>
        html`<figure><img src="/v1/bundles/${encodeURIComponent(s.id)}/files/${src}" alt="${side.toUpperCase()}: ${src}"><figcaption>${side.toUpperCase()}: ${src}</figcaption></figure>`,
    );
  const body = html`<header><p><a href="/workloads/${encodeURIComponent(b.workloadId)}">${b.workloadId}</a></p><h1>Compare two runs</h1>
    <p>A: <a href="/bundles/${encodeURIComponent(a.id)}">${a.id}</a> (${a.adapterClass}, ${a.createdAt})<br>B: <a href="/bundles/${encodeURIComponent(b.id)}">${b.id}</a> (${b.adapterClass}, ${b.createdAt})</p></header>
  <main>
    <h2 id="gate-diff">Gates</h2>
    <div class="table-wrap"><table aria-labelledby="gate-diff"><thead><tr><th scope="col">Gate</th><th scope="col">A</th><th scope="col">B</th><th scope="col">B − A</th></tr></thead><tbody>${rows}</tbody></table></div>
    <h2 id="images">Final images</h2><div class="images" aria-labelledby="images">${figures('a', a)}${figures('b', b)}
      ${shared.map((view) => html`<figure><img src="/compare/heatmap.png?a=${encodeURIComponent(a.id)}&amp;b=${encodeURIComponent(b.id)}&amp;view=${encodeURIComponent(view)}" alt="|B − A| heat map of ${view}, scaled to its largest difference"><figcaption>|B − A| of ${view} (black: equal; white: the largest difference)</figcaption></figure>`)}</div>
  </main>`;
  return page(`render-evidence: compare ${a.id} and ${b.id}`, body);
}
