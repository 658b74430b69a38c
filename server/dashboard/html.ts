/** Escaped HTML templating: every interpolated value is escaped unless wrapped with raw(). */
export class Raw {
  constructor(readonly html: string) {}
}
export const raw = (html: string) => new Raw(html);

function escape(v: unknown): string {
  return String(v).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' })[c]!);
}

export function html(strings: TemplateStringsArray, ...values: unknown[]): Raw {
  let out = strings[0]!;
  values.forEach((v, i) => {
    const part = Array.isArray(v) ? v.map((x) => (x instanceof Raw ? x.html : escape(x))).join('') : v instanceof Raw ? v.html : v === undefined || v === null ? '' : escape(v);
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
`;

export function page(title: string, body: Raw): string {
  return `<!doctype html><html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1"><title>${escape(title)}</title><style>${CSS}</style></head><body>${body.html}</body></html>`;
}

export function verdictBadge(v: string): Raw {
  return html`<span class="verdict ${v}">${v.replace('_', ' ')}</span>`;
}
