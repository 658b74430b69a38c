import sharp from 'sharp';
import type { SweepOutcome } from '../metrics/sweep-metrics.js';

const W = 640;
const H = 420;
const PAD = { left: 70, right: 20, top: 30, bottom: 55 };
const esc = (s: string) => s.replace(/[<>&"]/g, (c) => ({ '<': '&lt;', '>': '&gt;', '&': '&amp;', '"': '&quot;' })[c]!);

/** Cost (paired GPU delta) against error, with both CIs as whiskers; the Pareto front joined. */
export function paretoSvg(outcome: SweepOutcome): string {
  const pts = outcome.variants.filter((v) => v.cost && v.error);
  const xs = pts.flatMap((v) => [v.cost!.ci?.low.value ?? v.cost!.value, v.cost!.ci?.high.value ?? v.cost!.value]);
  const ys = pts.flatMap((v) => [v.error!.ci?.low.value ?? v.error!.value, v.error!.ci?.high.value ?? v.error!.value]);
  const [x0, x1] = [Math.min(0, ...xs), Math.max(...xs, 1e-9)];
  const [y0, y1] = [0, Math.max(...ys, 1e-9)];
  const sx = (x: number) => PAD.left + ((x - x0) / (x1 - x0 || 1)) * (W - PAD.left - PAD.right);
  const sy = (y: number) => H - PAD.bottom - ((y - y0) / (y1 - y0 || 1)) * (H - PAD.top - PAD.bottom);
  const optimal = new Set(outcome.split.optimal);
  const front = pts.filter((v) => optimal.has(v.name)).sort((a, b) => a.cost!.value - b.cost!.value);
  const marks = pts.map((v) => {
    const c = v.cost!;
    const e = v.error!;
    const [cx, cy] = [sx(c.value), sy(e.value)];
    const best = v.name === outcome.recommendation.variant;
    const colour = best ? '#cf222e' : optimal.has(v.name) ? '#0969da' : '#8c959f';
    return `<g><title>${esc(`${v.name} ${JSON.stringify(v.params)}`)}</title>
<line x1="${sx(c.ci?.low.value ?? c.value)}" y1="${cy}" x2="${sx(c.ci?.high.value ?? c.value)}" y2="${cy}" stroke="${colour}"/>
<line x1="${cx}" y1="${sy(e.ci?.low.value ?? e.value)}" x2="${cx}" y2="${sy(e.ci?.high.value ?? e.value)}" stroke="${colour}"/>
<circle cx="${cx}" cy="${cy}" r="${best ? 6 : 4}" fill="${colour}"/>
<text x="${cx + 6}" y="${cy - 6}" font-size="11" fill="#24292f">${esc(v.name)}</text></g>`;
  });
  const unit = pts[0]?.error?.unit ?? '';
  return `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" font-family="DejaVu Sans, sans-serif">
<rect width="${W}" height="${H}" fill="#ffffff"/>
<line x1="${PAD.left}" y1="${H - PAD.bottom}" x2="${W - PAD.right}" y2="${H - PAD.bottom}" stroke="#24292f"/>
<line x1="${PAD.left}" y1="${PAD.top}" x2="${PAD.left}" y2="${H - PAD.bottom}" stroke="#24292f"/>
<text x="${(W + PAD.left) / 2}" y="${H - 15}" text-anchor="middle" font-size="13">paired GPU cost vs ${esc(outcome.sweep.baseline.name)} (ms), 95% CI</text>
<text x="18" y="${(H - PAD.bottom + PAD.top) / 2}" text-anchor="middle" font-size="13" transform="rotate(-90 18 ${(H - PAD.bottom + PAD.top) / 2})">${esc(outcome.sweep.error.metric)} vs reference (${esc(unit)})</text>
<text x="${PAD.left}" y="${H - PAD.bottom + 16}" font-size="11">${x0.toPrecision(3)}</text><text x="${W - PAD.right}" y="${H - PAD.bottom + 16}" font-size="11" text-anchor="end">${x1.toPrecision(3)}</text>
<text x="${PAD.left - 6}" y="${PAD.top + 4}" font-size="11" text-anchor="end">${y1.toPrecision(3)}</text><text x="${PAD.left - 6}" y="${H - PAD.bottom}" font-size="11" text-anchor="end">0</text>
<polyline fill="none" stroke="#0969da" stroke-dasharray="4 3" points="${front.map((v) => `${sx(v.cost!.value)},${sy(v.error!.value)}`).join(' ')}"/>
${marks.join('\n')}
<text x="${W - PAD.right}" y="18" font-size="12" text-anchor="end">blue: Pareto-optimal, red: recommended, grey: dominated</text>
</svg>
`;
}

export async function paretoPng(svg: string): Promise<Buffer> {
  return sharp(Buffer.from(svg)).png().toBuffer();
}
