/** Escaped HTML templating: every interpolated value is escaped unless wrapped with raw(). */
export class Raw {
  constructor(readonly html: string) {}
}
export const raw = (html: string) => new Raw(html);

function escapeHtml(v: unknown): string {
  return String(v).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' })[c]!);
}

export function html(strings: TemplateStringsArray, ...values: unknown[]): Raw {
  let out = strings[0]!;
  values.forEach((v, i) => {
    const part = Array.isArray(v)
      ? v.map((x) => (x instanceof Raw ? x.html : escapeHtml(x))).join('')
      : v instanceof Raw
        ? v.html
        : v === undefined || v === null
          ? ''
          : escapeHtml(v);
    out += part + strings[i + 1]!;
  });
  return raw(out);
}

const CSS = `
:root { color-scheme: light dark; --pass: #1a7f37; --fail: #cf222e; --insuf: #9a6700; --nc: #57606a; }
body { font: 15px/1.45 system-ui, sans-serif; margin: 0; padding: 1rem; max-width: 72rem; margin-inline: auto; }
a { color: #0969da; } a:focus-visible, button:focus-visible { outline: 3px solid #0969da; outline-offset: 2px; }
table { border-collapse: collapse; width: 100%; margin: .5rem 0 1.5rem; }
th, td { text-align: left; padding: .35rem .5rem; border-bottom: 1px solid #d0d7de; vertical-align: top; }
.verdict { font-weight: 600; padding: .05rem .4rem; border-radius: .3rem; color: #fff; white-space: nowrap; }
.PASS { background: var(--pass); } .FAIL { background: var(--fail); } .INSUFFICIENT_EVIDENCE { background: var(--insuf); } .NOT_CLAIMED { background: var(--nc); }
.images { display: flex; flex-wrap: wrap; gap: 1rem; } figure { margin: 0; } figure img { width: 256px; max-width: 100%; image-rendering: pixelated; border: 1px solid #d0d7de; }
figure img.plot { width: 640px; image-rendering: auto; } tr.recommended { background: #fff8c5; color: #24292f; }
.table-wrap { overflow-x: auto; }
svg.trend .line { fill: none; stroke: #0969da; stroke-width: 1.5; } svg.trend .band { fill: #0969da33; } svg.trend .flip { stroke: var(--fail); stroke-dasharray: 2 2; }
svg.trend .dot { fill: #0969da; } svg.trend .dot.FAIL { fill: var(--fail); } svg.trend .dot.INSUFFICIENT_EVIDENCE { fill: var(--insuf); }
.trends { display: flex; flex-wrap: wrap; gap: 1rem; } .filters { display: flex; flex-wrap: wrap; gap: .75rem; align-items: end; margin: .5rem 0 1rem; }
.regressed, .changed th { color: var(--fail); } .baseline { color: var(--pass); } button, select { font: inherit; padding: .2rem .5rem; }
tr.changed { background: #ffebe9; color: #24292f; }
svg.histogram text { font-size: 10px; fill: currentColor; } .arm0 { fill: #0969da; background: #0969da; } .arm1 { fill: #bf3989; background: #bf3989; } .arm2 { fill: #1a7f37; background: #1a7f37; } .arm3 { fill: #9a6700; background: #9a6700; }
.swatch { display: inline-block; width: .8em; height: .8em; } details { margin: .5rem 0; } summary { cursor: pointer; }
`;

/** The live overview: job events from /v1/events update the list and swap in the new table when a bundle lands. */
const LIVE_SCRIPT = `
const list = document.getElementById('live');
const jobs = new Map();
function show() {
  const items = [...jobs.values()].map((j) => {
    const li = document.createElement('li');
    li.textContent = j.workloadId + ': ' + j.state + ' ' + Math.round(j.progress * 100) + '%' + (j.message ? ' (' + j.message + ')' : '');
    return li;
  });
  if (!items.length) { const li = document.createElement('li'); li.textContent = 'No running or queued jobs.'; items.push(li); }
  list.replaceChildren(...items);
}
async function refresh() {
  const doc = new DOMParser().parseFromString(await (await fetch(location.href)).text(), 'text/html');
  document.getElementById('workloads').replaceWith(doc.getElementById('workloads'));
}
new EventSource('/v1/events').addEventListener('job', (e) => {
  const j = JSON.parse(e.data);
  if (j.state === 'queued' || j.state === 'running') jobs.set(j.id, j); else jobs.delete(j.id);
  show();
  if (j.state === 'succeeded') refresh();
});`;

/** Baseline buttons: POST the approval, then reload to show it. */
const APPROVE_SCRIPT = `
for (const b of document.querySelectorAll('button.approve')) b.addEventListener('click', async () => {
  const status = document.getElementById('approve-status');
  const r = await fetch('/v1/workloads/' + encodeURIComponent(b.dataset.workload) + '/baseline', { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify({ bundleId: b.dataset.bundle }) });
  status.textContent = r.ok ? 'Baseline approved.' : 'Not approved: ' + (await r.json()).error;
  if (r.ok) location.reload();
});`;

export function page(title: string, body: Raw, scripts: { live?: boolean; approve?: boolean } = {}): string {
  const js = [scripts.live ? LIVE_SCRIPT : '', scripts.approve ? APPROVE_SCRIPT : ''].join('');
  return `<!doctype html><html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1"><title>${escapeHtml(title)}</title><style>${CSS}</style></head><body>${body.html}${js ? `<script type="module">${js}</script>` : ''}</body></html>`;
}

export function verdictBadge(v: string): Raw {
  return html`<span class="verdict ${v}">${v.replace('_', ' ')}</span>`;
}
