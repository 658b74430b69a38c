import { html, type Raw } from './html.js';

/** Per-arm histograms of raw GPU frame times on shared bins, as one inline SVG with a legend in its label. */
export function histogramSvg(byArm: Map<string, number[]>, opts: { width: number; height: number; bins: number }): Raw {
  const all = [...byArm.values()].flat().filter(Number.isFinite);
  if (all.length === 0) return html`<p>No timed frames.</p>`;
  const lo = Math.min(...all);
  const hi = Math.max(...all);
  const span = hi > lo ? hi - lo : 1;
  const bin = (v: number) => Math.min(opts.bins - 1, Math.floor(((v - lo) / span) * opts.bins));
  const counts = [...byArm].map(([arm, xs]) => {
    const c = new Array<number>(opts.bins).fill(0);
    for (const x of xs) if (Number.isFinite(x)) c[bin(x)]!++;
    return { arm, c };
  });
  const top = Math.max(1, ...counts.flatMap((a) => a.c));
  const barW = opts.width / opts.bins / counts.length;
  const bars = counts.flatMap(({ c }, a) =>
    c.map((n, b) => {
      const h = (n / top) * (opts.height - 14);
      return html`<rect x="${(b * counts.length + a) * barW}" y="${opts.height - 14 - h}" width="${Math.max(barW - 1, 1)}" height="${h}" class="arm${a % 4}"><title>${counts[a]!.arm}: ${n} frame(s)</title></rect>`;
    }),
  );
  const label = `GPU frame time per arm, ${lo.toPrecision(3)} to ${hi.toPrecision(3)} ms in ${opts.bins} bins: ${counts.map(({ arm, c }) => `${arm} ${c.reduce((s, n) => s + n, 0)} frames`).join(', ')}`;
  return html`<figure><svg role="img" aria-label="${label}" width="${opts.width}" height="${opts.height}" viewBox="0 0 ${opts.width} ${opts.height}" class="histogram">${bars}
    <text x="0" y="${opts.height - 2}">${lo.toPrecision(3)} ms</text><text x="${opts.width}" y="${opts.height - 2}" text-anchor="end">${hi.toPrecision(3)} ms</text></svg>
    <figcaption>${counts.map(({ arm }, a) => html`<span class="swatch arm${a % 4}"></span> ${arm} `)}</figcaption></figure>`;
}
