import { binomialCdf } from './confidence-sequence.js';
import { quantile } from './statistics.js';

/**
 * Distribution-free confidence interval of the q-quantile from order statistics (Conover,
 * "Practical Nonparametric Statistics", 3rd ed. 1999, sec. 3.2): with B ~ Binomial(n, q), the
 * ranks l < u with P(B < l) <= alpha/2 and P(B >= u) <= alpha/2 give P(X_(l) <= x_q <= X_(u)) >=
 * 1 - alpha. A side with too few frames to reach alpha/2 is unbounded (-Infinity / +Infinity).
 */
export function quantileInterval(
  values: readonly number[],
  q: number,
  confidence: number,
): { estimate: number; low: number; high: number; n: number } {
  if (!(q > 0 && q < 1)) throw new RangeError(`q must be in (0, 1), got ${q}`);
  if (!(confidence > 0 && confidence < 1)) throw new RangeError(`confidence must be in (0, 1), got ${confidence}`);
  const n = values.length;
  const estimate = quantile(values, q);
  const sorted = [...values].sort((a, b) => a - b);
  const tail = (1 - confidence) / 2;
  // Lower rank: the largest l >= 1 with P(B <= l - 1) <= tail; upper: the smallest u <= n with P(B <= u - 1) >= 1 - tail.
  let low = -Infinity;
  for (let l = n; l >= 1; l--) {
    if (binomialCdf(l - 1, n, q) <= tail) {
      low = sorted[l - 1]!;
      break;
    }
  }
  let high = Infinity;
  for (let u = 1; u <= n; u++) {
    if (binomialCdf(u - 1, n, q) >= 1 - tail) {
      high = sorted[u - 1]!;
      break;
    }
  }
  return { estimate, low, high, n };
}
