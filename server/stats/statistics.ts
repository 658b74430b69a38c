/**
 * Descriptive statistics and bootstrap confidence intervals for timing samples.
 * All functions are pure; randomness comes only from an explicit seed so that
 * evidence bundles are reproducible.
 */

/** Throw a RangeError naming the first non-finite value, so bad samples are never averaged silently. */
function assertFinite(values: readonly number[]): void {
  values.forEach((v, i) => {
    if (!Number.isFinite(v)) throw new RangeError(`values[${i}] is not finite: ${v}`);
  });
}

/** Quantile by linear interpolation between order statistics (R type 7, numpy default). */
export function quantile(values: readonly number[], q: number): number {
  if (!(q >= 0 && q <= 1)) throw new RangeError(`quantile q must be in [0, 1], got ${q}`);
  assertFinite(values);
  if (values.length === 0) return NaN;
  const sorted = [...values].sort((a, b) => a - b);
  const h = (sorted.length - 1) * q;
  const lo = Math.floor(h);
  const a = sorted[lo] as number;
  const b = sorted[Math.ceil(h)] as number;
  const t = h - lo;
  const d = b - a;
  // The two-product form avoids Infinity when b - a overflows (values near ±MAX_VALUE).
  const v = Number.isFinite(d) ? a + t * d : a * (1 - t) + b * t;
  // Rounding can push v just past an endpoint; clamping keeps quantile monotone in q and inside [min, max].
  return Math.min(Math.max(v, a), b);
}

/** Median (quantile 0.5). */
export function median(values: readonly number[]): number {
  return quantile(values, 0.5);
}

/** Arithmetic mean; NaN when empty. */
export function mean(values: readonly number[]): number {
  assertFinite(values);
  if (values.length === 0) return NaN;
  // Incremental update, dividing before subtracting: exact for identical samples, and unlike a
  // running sum (or v - m) it cannot overflow for huge values of either sign.
  let m = 0;
  values.forEach((v, i) => {
    m += v / (i + 1) - m / (i + 1);
  });
  return m;
}

/** Sample standard deviation (n - 1 denominator); NaN for fewer than two samples, since the spread is unknown. */
export function sampleStdDev(values: readonly number[]): number {
  const m = mean(values);
  if (values.length < 2) return NaN;
  const deviations = values.map((v) => v - m);
  // Scale by the largest deviation (as hypot does) so squaring 1e300-sized deviations cannot overflow.
  const scale = deviations.reduce((s, d) => Math.max(s, Math.abs(d)), 0);
  if (scale === 0) return 0;
  const sumSq = deviations.reduce((s, d) => s + (d / scale) ** 2, 0);
  return scale * Math.sqrt(sumSq / (values.length - 1));
}

/** Coefficient of variation stdDev / |mean|; NaN when the mean is 0 (relative spread undefined), 0 for zero variance. */
export function coefficientOfVariation(values: readonly number[]): number {
  const m = mean(values);
  const sd = sampleStdDev(values);
  if (m === 0) return NaN;
  return sd === 0 ? 0 : sd / Math.abs(m);
}

/** Mulberry32 seeded PRNG returning floats in [0, 1). */
export function mulberry32(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

export interface BootstrapOptions {
  iterations?: number;
  confidence?: number;
  seed: number;
}

export interface BootstrapCi {
  estimate: number;
  low: number;
  high: number;
  confidence: number;
  iterations: number;
  n: number;
}

/** Percentile bootstrap CI of `statistic`, resampling with mulberry32(seed); deterministic per seed. */
export function bootstrapCi(values: readonly number[], statistic: (xs: readonly number[]) => number, opts: BootstrapOptions): BootstrapCi {
  const iterations = opts.iterations ?? 2000;
  const confidence = opts.confidence ?? 0.95;
  if (!Number.isInteger(iterations) || iterations < 1) {
    throw new RangeError(`iterations must be an integer >= 1, got ${iterations}`);
  }
  if (!(confidence > 0 && confidence < 1)) {
    throw new RangeError(`confidence must be in (0, 1), got ${confidence}`);
  }
  assertFinite(values);
  const n = values.length;
  const base = { confidence, iterations, n };
  if (n === 0) return { ...base, estimate: NaN, low: NaN, high: NaN };
  const estimate = statistic(values);
  // One sample or identical samples: every resample equals the data, so there is no spread to
  // resample and the interval collapses to the estimate (callers judge such a CI by n).
  if (values.every((v) => v === values[0])) return { ...base, estimate, low: estimate, high: estimate };
  const rand = mulberry32(opts.seed);
  const replicates = new Array<number>(iterations);
  const resample = new Array<number>(n);
  for (let r = 0; r < iterations; r++) {
    for (let i = 0; i < n; i++) resample[i] = values[Math.floor(rand() * n)] as number;
    replicates[r] = statistic(resample);
  }
  const alpha = (1 - confidence) / 2;
  return { ...base, estimate, low: quantile(replicates, alpha), high: quantile(replicates, 1 - alpha) };
}

/**
 * CI of median(candidate) - median(baseline) resampling each arm independently: what an unpaired
 * comparison of two separately measured distributions can claim (benchmarks set it beside the
 * paired CI to show what interleaving buys).
 */
export function unpairedMedianDifferenceCi(baseline: readonly number[], candidate: readonly number[], opts: BootstrapOptions): BootstrapCi {
  const iterations = opts.iterations ?? 2000;
  const confidence = opts.confidence ?? 0.95;
  assertFinite(baseline);
  assertFinite(candidate);
  const n = Math.min(baseline.length, candidate.length);
  const base = { confidence, iterations, n };
  if (baseline.length === 0 || candidate.length === 0) return { ...base, estimate: NaN, low: NaN, high: NaN };
  const rand = mulberry32(opts.seed);
  const draw = (xs: readonly number[]) => median(Array.from(xs, () => xs[Math.floor(rand() * xs.length)] as number));
  const replicates = Array.from({ length: iterations }, () => draw(candidate) - draw(baseline));
  const alpha = (1 - confidence) / 2;
  return {
    ...base,
    estimate: median(candidate) - median(baseline),
    low: quantile(replicates, alpha),
    high: quantile(replicates, 1 - alpha),
  };
}

/** Element-wise candidate[i] - baseline[i] for paired runs; lengths must match. */
export function pairDeltas(baseline: readonly number[], candidate: readonly number[]): number[] {
  if (baseline.length !== candidate.length) {
    throw new RangeError(`paired samples differ in length: baseline ${baseline.length}, candidate ${candidate.length}`);
  }
  return candidate.map((c, i) => c - (baseline[i] as number));
}

/** Relative half-width (high - low) / 2 / |estimate|; for estimate 0: 0 if the interval is a point, else Infinity. */
export function relativeHalfWidth(ci: { low: number; high: number; estimate: number }): number {
  const half = (ci.high - ci.low) / 2;
  if (ci.estimate === 0) return half === 0 ? 0 : Infinity;
  return half / Math.abs(ci.estimate);
}

/** True when the CI half-width meets the absolute target or its relative half-width meets the relative target. */
export function precisionReached(
  ci: { low: number; high: number; estimate: number },
  target: { relative?: number; absolute?: number },
): boolean {
  if (![ci.low, ci.high, ci.estimate].every(Number.isFinite)) return false;
  const half = (ci.high - ci.low) / 2;
  const absoluteOk = target.absolute !== undefined && half <= target.absolute;
  const relativeOk = target.relative !== undefined && relativeHalfWidth(ci) <= target.relative;
  return absoluteOk || relativeOk;
}

/**
 * Bounds of x / y for x in [x.low, x.high] and y in [y.low, y.high] with y.low > 0 (interval
 * arithmetic: the extremes sit at the corners). Null when y may be 0 or negative: no ratio is bounded.
 */
export function ratioBounds(x: { low: number; high: number }, y: { low: number; high: number }): { low: number; high: number } | null {
  if (!(y.low > 0) || !(y.high >= y.low) || !(x.high >= x.low)) return null;
  return { low: x.low / (x.low < 0 ? y.low : y.high), high: x.high / (x.high > 0 ? y.low : y.high) };
}

/** Pearson's correlation coefficient of paired samples; NaN when either has zero variance or there are fewer than two. */
export function correlation(x: number[], y: number[]): number {
  const n = x.length;
  if (n < 2 || y.length !== n) return NaN;
  const mx = x.reduce((s, v) => s + v, 0) / n;
  const my = y.reduce((s, v) => s + v, 0) / n;
  let sxy = 0;
  let sxx = 0;
  let syy = 0;
  for (let i = 0; i < n; i++) {
    sxy += (x[i]! - mx) * (y[i]! - my);
    sxx += (x[i]! - mx) ** 2;
    syy += (y[i]! - my) ** 2;
  }
  return sxx > 0 && syy > 0 ? sxy / Math.sqrt(sxx * syy) : NaN;
}
