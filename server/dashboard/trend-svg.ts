import type { GatePoint } from '../../schemas/api.js';
import { html, type Raw } from './html.js';

export interface TrendPoint {
  value: number | null;
  low?: number | undefined;
  high?: number | undefined;
  verdict?: GatePoint['verdict'] | undefined;
}

/**
 * An inline SVG trend, oldest left: the value line, its CI band, and a marker wherever the
 * verdict differs from the point before (a gate flipped). Points without a value leave a gap.
 */
export function trendSvg(points: TrendPoint[], opts: { width: number; height: number; label: string }): Raw {
  const { width: w, height: h } = opts;
  const ys = points.flatMap((p) => [p.value, p.low, p.high]).filter((v): v is number => typeof v === 'number' && Number.isFinite(v));
  if (ys.length === 0)
    return html`<svg role="img" aria-label="${opts.label}: no measured values" width="${w}" height="${h}" class="trend"></svg>`;
  let lo = Math.min(...ys);
  let hi = Math.max(...ys);
  if (hi === lo) {
    lo -= Math.abs(lo) * 0.1 || 1;
    hi += Math.abs(hi) * 0.1 || 1;
  }
  const pad = 3;
  const x = (i: number) => (points.length === 1 ? w / 2 : pad + (i * (w - 2 * pad)) / (points.length - 1));
  const y = (v: number) => h - pad - ((v - lo) * (h - 2 * pad)) / (hi - lo);
  const f = (n: number) => n.toFixed(1);
  const withBand = points.map((p, i) => ({ p, i })).filter(({ p }) => typeof p.low === 'number' && typeof p.high === 'number');
  const band =
    withBand.length > 1
      ? [
          ...withBand.map(({ p, i }) => `${f(x(i))},${f(y(p.high!))}`),
          ...withBand.reverse().map(({ p, i }) => `${f(x(i))},${f(y(p.low!))}`),
        ].join(' ')
      : '';
  const segments: string[] = [];
  let current: string[] = [];
  points.forEach((p, i) => {
    if (p.value === null || !Number.isFinite(p.value)) {
      if (current.length) segments.push(current.join(' '));
      current = [];
    } else current.push(`${f(x(i))},${f(y(p.value))}`);
  });
  if (current.length) segments.push(current.join(' '));
  const flips = points
    .map((p, i) => ({ p, i }))
    .filter(({ p, i }) => i > 0 && p.verdict !== undefined && points[i - 1]!.verdict !== undefined && p.verdict !== points[i - 1]!.verdict);
  const last = [...points].reverse().find((p) => p.value !== null);
  return html`<svg role="img" aria-label="${opts.label}: ${points.length} runs, latest ${last?.value ?? 'none'}${flips.length ? `, verdict changed ${flips.length} time(s)` : ''}" width="${w}" height="${h}" viewBox="0 0 ${w} ${h}" class="trend">
    ${band ? html`<polygon points="${band}" class="band"></polygon>` : ''}
    ${segments.map((s) => html`<polyline points="${s}" class="line"></polyline>`)}
    ${points.map((p, i) => (p.value === null ? '' : html`<circle cx="${f(x(i))}" cy="${f(y(p.value))}" r="2" class="dot ${p.verdict ?? ''}"></circle>`))}
    ${flips.map(({ i }) => html`<line x1="${f(x(i))}" x2="${f(x(i))}" y1="0" y2="${h}" class="flip"></line>`)}
  </svg>`;
}

/** The gate a workload is trended by: the first one whose metric carries a CI in its history, else the first with a value. */
export function keyGate(history: { gatePoints: GatePoint[] }[]): string | undefined {
  const all = history.flatMap((b) => b.gatePoints);
  return (
    all.find((g) => g.low !== undefined && g.value !== null)?.id ??
    all.find((g) => g.value !== null && g.label === 'Measured')?.id ??
    all.find((g) => g.value !== null)?.id
  );
}

/** One gate's points over a history given newest first, returned oldest first. */
export function seriesOf(history: { gatePoints: GatePoint[] }[], gateId: string): TrendPoint[] {
  return [...history].reverse().map((b) => {
    const g = b.gatePoints.find((x) => x.id === gateId);
    return g ? { value: g.value, low: g.low, high: g.high, verdict: g.verdict } : { value: null };
  });
}
