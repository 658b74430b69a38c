/**
 * How fast a read-back field changes along the wake and over time, from samples (t, value): pure
 * statistics for the diagnostics that compare two layers' noise, with no knowledge of the noise.
 */

/** Samples of a field along the wake's normalised length t. */
export interface Along {
  t: number[];
  v: number[];
}

/**
 * Total variation of v along t over [from, to] per unit t: the sum of |v(k+1) - v(k)| over the
 * samples sorted by t, divided by the span. For v a function of t alone this tends to the mean
 * |dv/dt| as samples densify (Jordan's total variation), so for one waveform at spatial frequency
 * f it is proportional to f; NaN with fewer than two samples in range or a zero span.
 */
export function variationRate(s: Along, from: number, to: number): number {
  const order = s.t
    .map((t, i) => [t, s.v[i]!] as const)
    .filter(([t]) => t >= from && t <= to)
    .sort((a, b) => a[0] - b[0]);
  if (order.length < 2 || !(to > from)) return NaN;
  let tv = 0;
  for (let k = 1; k < order.length; k++) tv += Math.abs(order[k]![1] - order[k - 1]![1]);
  return tv / (to - from);
}

/** Mean |b - a| over paired samples (the same pixels at two times); NaN when there are none. */
export function meanAbsChange(a: number[], b: number[]): number {
  if (!a.length || a.length !== b.length) return NaN;
  return a.reduce((s, x, i) => s + Math.abs(b[i]! - x), 0) / a.length;
}

/** |ln(a / b)|: how far a ratio of two positive rates is from 1, symmetric in a and b; NaN otherwise. */
export const logSeparation = (a: number, b: number) => (a > 0 && b > 0 ? Math.abs(Math.log(a / b)) : NaN);

/**
 * Sum of the steps against a monotone direction along t: with `rising`, the total of the drops
 * between samples sorted by t (0 for a non-decreasing field), else the total of the rises.
 */
export function monotoneBreaks(s: Along, rising: boolean): number {
  const order = s.t.map((t, i) => [t, s.v[i]!] as const).sort((a, b) => a[0] - b[0]);
  let bad = 0;
  for (let k = 1; k < order.length; k++) {
    const d = order[k]![1] - order[k - 1]![1];
    bad += Math.max(0, rising ? -d : d);
  }
  return bad;
}
