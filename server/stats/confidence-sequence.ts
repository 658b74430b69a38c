/**
 * Time-uniform confidence sequences for a median, and the power they have.
 *
 * A confidence interval re-checked after every round and acted on the first time it clears a
 * threshold does not keep its stated coverage: the chance that some look excludes the truth grows
 * with the number of looks. A confidence sequence holds at every sample size at once,
 * P(for all n: median in CS_n) >= confidence, so sampling may stop at any look, after one round or
 * a block of many, and the interval at the stop is as valid as at a fixed n.
 *
 * Construction (Howard & Ramdas, "Sequential estimation of quantiles with applications to
 * A/B-testing and best-arm identification", Bernoulli 28(3), 2022, section 2): for the true median
 * m, S_n = #{X_i <= m} - n/2 is a sum of centred indicators, each in an interval of width 1 and so
 * sub-Gaussian with variance proxy 1/4 (Hoeffding's lemma), variance process V_n = n / 4. The
 * two-sided normal-mixture boundary (Howard, Ramdas, McAuliffe & Sekhon, "Time-uniform,
 * nonparametric, nonasymptotic confidence sequences", Annals of Statistics 49(2), 2021, eq. (14);
 * Robbins' mixture: Ville's inequality on the martingale sqrt(rho / (V + rho)) exp(S^2 / 2(V + rho)))
 *   u(V) = sqrt((V + rho) * log((V + rho) / (rho * alpha^2)))
 * bounds |S_n| < u(V_n) for all n with probability >= 1 - alpha. Inverting at the order statistics
 * gives the interval [X_(kLow), X_(kHigh)], kLow = floor(n/2 - u) + 1, kHigh = ceil(n/2 + u); a rank
 * outside 1..n leaves that side unbounded. No assumption about the distribution beyond i.i.d. units
 * (a continuous one; with ties each side still holds at level alpha), so heavy tails cost nothing.
 */

import type { MedianSequenceInterval } from '../measurement.js';
import { median, mulberry32, quantile } from './statistics.js';

export interface SequenceOptions {
  confidence: number;
  /** The declared largest number of units (the frame cap): the mixture is tuned to be tightest there. */
  horizon: number;
}

/** Robbins' two-sided normal-mixture boundary for a sub-Gaussian sum with variance process v (Howard et al. 2021, eq. 14). */
export function normalMixtureBoundary(v: number, rho: number, alpha: number): number {
  return Math.sqrt((v + rho) * Math.log((v + rho) / (rho * alpha * alpha)));
}

/**
 * The mixture precision rho that minimises the boundary at intrinsic time v (golden-section search
 * over log rho; the boundary is unimodal in rho). Fixed before sampling from the declared horizon,
 * never from the data, so the sequence stays valid.
 */
export function tunedRho(v: number, alpha: number): number {
  const key = `${v}:${alpha}`;
  const known = rhoCache.get(key);
  if (known !== undefined) return known;
  const f = (logRho: number) => normalMixtureBoundary(v, Math.exp(logRho), alpha);
  let a = Math.log(v) - 12;
  let b = Math.log(v) + 12;
  const g = (Math.sqrt(5) - 1) / 2;
  for (let i = 0; i < 80; i++) {
    const c = b - g * (b - a);
    const d = a + g * (b - a);
    if (f(c) < f(d)) b = d;
    else a = c;
  }
  const rho = Math.exp((a + b) / 2);
  rhoCache.set(key, rho);
  return rho;
}
/** tunedRho is a pure function of (v, alpha), asked again at every look: remembered. */
const rhoCache = new Map<string, number>();

function checkOptions(opts: SequenceOptions): number {
  if (!(opts.confidence > 0 && opts.confidence < 1)) throw new RangeError(`confidence must be in (0, 1), got ${opts.confidence}`);
  if (!(Number.isInteger(opts.horizon) && opts.horizon >= 1)) throw new RangeError(`horizon must be an integer >= 1, got ${opts.horizon}`);
  return 1 - opts.confidence;
}

/** Ranks bounding the median at n units: floor(n/2 - u) + 1 and ceil(n/2 + u). */
export function medianSequenceRanks(n: number, opts: SequenceOptions): { lowRank: number; highRank: number } {
  const alpha = checkOptions(opts);
  const u = normalMixtureBoundary(n / 4, tunedRho(opts.horizon / 4, alpha), alpha);
  return { lowRank: Math.floor(n / 2 - u) + 1, highRank: Math.ceil(n / 2 + u) };
}

const sortedFinite = (values: readonly number[]) => {
  values.forEach((v, i) => {
    if (!Number.isFinite(v)) throw new RangeError(`values[${i}] is not finite: ${v}`);
  });
  return [...values].sort((a, b) => a - b);
};

/** The confidence sequence for the median, evaluated at the units seen so far. */
export function medianConfidenceSequence(values: readonly number[], opts: SequenceOptions): MedianSequenceInterval {
  const sorted = sortedFinite(values);
  const n = sorted.length;
  const { lowRank, highRank } = medianSequenceRanks(n, opts);
  return {
    estimate: median(sorted),
    low: lowRank >= 1 && lowRank <= n ? sorted[lowRank - 1]! : -Infinity,
    high: highRank >= 1 && highRank <= n ? sorted[highRank - 1]! : Infinity,
    confidence: opts.confidence,
    n,
    lowRank,
    highRank,
  };
}

/** P(Binomial(n, p) <= k), summed in log space so large n does not underflow. */
export function binomialCdf(k: number, n: number, p: number): number {
  if (k < 0) return 0;
  if (k >= n) return 1;
  if (p <= 0) return 1;
  if (p >= 1) return 0;
  let logTerm = n * Math.log(1 - p); // P(X = 0)
  let sum = Math.exp(logTerm);
  for (let i = 1; i <= k; i++) {
    logTerm += Math.log((n - i + 1) / i) + Math.log(p / (1 - p));
    sum += Math.exp(logTerm);
  }
  return Math.min(1, sum);
}

/**
 * Exact (Clopper-Pearson 1934) interval for a binomial proportion with k successes in n trials,
 * by bisection on the binomial CDF: conservative, so a calibration's false-decision rate is not
 * reported tighter than its run count allows.
 */
export function clopperPearson(k: number, n: number, confidence: number): { low: number; high: number } {
  if (!(Number.isInteger(n) && n >= 1 && Number.isInteger(k) && k >= 0 && k <= n))
    throw new RangeError(`need integers 0 <= k <= n, n >= 1; got k ${k}, n ${n}`);
  const tail = (1 - confidence) / 2;
  /** The p where an increasing g(p) reaches target. */
  const solve = (g: (p: number) => number, target: number) => {
    let lo = 0;
    let hi = 1;
    for (let i = 0; i < 60; i++) {
      const mid = (lo + hi) / 2;
      if (g(mid) < target) lo = mid;
      else hi = mid;
    }
    return (lo + hi) / 2;
  };
  return {
    // P(X >= k; p) = tail, and P(X <= k; p) = tail
    low: k === 0 ? 0 : solve((p) => 1 - binomialCdf(k - 1, n, p), tail),
    high: k === n ? 1 : solve((p) => 1 - binomialCdf(k, n, p), 1 - tail),
  };
}

/**
 * Minimum detectable effect of the median sequence at n units: the smallest shift of the unit
 * distribution that the interval at n excludes 0 with probability `power`.
 *
 * Shifted by d > 0, the interval's low end X_(kLow) is above 0 exactly when at most kLow - 1 units
 * fall at or below 0, a Binomial(n, G(-d)) event with G the unshifted distribution. The largest
 * probability pi with P(Binomial(n, pi) <= kLow - 1) >= power fixes the quantile G(-d) must reach,
 * so d = -Q(pi) of the centred distribution; the upside is symmetric with Q(1 - pi), and the larger
 * of the two is reported. G is the empirical distribution of the measured units about their median
 * (a plug-in, as the unit distribution is not assumed). Decisions at earlier looks only add power,
 * so this is the effect decided with at least that power by the last look. Infinity when the
 * interval at n cannot be bounded at all, or the quantile lies beyond the data.
 */
export function minimumDetectableEffect(units: readonly number[], n: number, opts: SequenceOptions & { power: number }): number {
  if (!(opts.power > 0 && opts.power < 1)) throw new RangeError(`power must be in (0, 1), got ${opts.power}`);
  const sorted = sortedFinite(units);
  if (sorted.length < 2 || n < 1) return Infinity;
  const { lowRank } = medianSequenceRanks(n, opts);
  if (lowRank < 1) return Infinity;
  // Bisection: binomialCdf(lowRank - 1, n, p) falls as p grows.
  let lo = 0;
  let hi = 0.5;
  for (let i = 0; i < 60; i++) {
    const mid = (lo + hi) / 2;
    if (binomialCdf(lowRank - 1, n, mid) >= opts.power) lo = mid;
    else hi = mid;
  }
  const pi = lo;
  const m = median(sorted);
  // Beyond the data below its smallest unit; inside it, quantiles interpolated between order statistics.
  if (pi * sorted.length < 1) return Infinity;
  return Math.max(m - quantile(sorted, pi), quantile(sorted, 1 - pi) - m);
}

/** A stable uint32 from (seed, a, b): seeds a per-round draw independent of how rounds are batched into looks. */
export function mixSeed(seed: number, a: number, b: number): number {
  let h = (seed >>> 0) ^ Math.imul(a + 1, 0x9e3779b1) ^ Math.imul(b + 1, 0x85ebca6b);
  h = Math.imul(h ^ (h >>> 16), 0x7feb352d);
  h = Math.imul(h ^ (h >>> 15), 0x846ca68b);
  return (h ^ (h >>> 16)) >>> 0;
}

/** A fair coin for (seed, a, b). */
export const seededCoin = (seed: number, a: number, b: number): boolean => mulberry32(mixSeed(seed, a, b))() < 0.5;
