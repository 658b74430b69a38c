/** Cost/error trade-offs of sweep variants: the Pareto front and a budgeted recommendation. */

export interface TradePoint {
  name: string;
  cost: number;
  costHigh: number;
  error: number;
  errorHigh: number;
}

/** a dominates b when it is no worse on both axes and better on one (point estimates). */
export function dominates(a: TradePoint, b: TradePoint): boolean {
  return a.cost <= b.cost && a.error <= b.error && (a.cost < b.cost || a.error < b.error);
}

export interface ParetoSplit {
  optimal: string[];
  dominated: { name: string; dominatedBy: string[] }[];
}

/** Points with a non-finite coordinate are left out of both sets (they were not measured). */
export function paretoSplit(points: readonly TradePoint[]): ParetoSplit {
  const valid = points.filter((p) => Number.isFinite(p.cost) && Number.isFinite(p.error));
  const optimal: string[] = [];
  const dominated: ParetoSplit['dominated'] = [];
  for (const p of valid) {
    const by = valid.filter((q) => q !== p && dominates(q, p)).map((q) => q.name);
    if (by.length === 0) optimal.push(p.name);
    else dominated.push({ name: p.name, dominatedBy: by });
  }
  return { optimal, dominated };
}

export type Recommendation = { variant: string; reason: string } | { variant: null; reason: string };

/**
 * With an error budget: the cheapest variant whose error CI lies wholly within it. With a cost
 * budget: the most accurate variant whose cost CI lies wholly within it. Both: both must hold.
 */
export function recommend(points: readonly TradePoint[], budget: { maxError?: number; maxCost?: number }): Recommendation {
  const { maxError, maxCost } = budget;
  if (maxError === undefined && maxCost === undefined) return { variant: null, reason: 'no budget declared' };
  const fits = points.filter(
    (p) => (maxError === undefined || p.errorHigh <= maxError) && (maxCost === undefined || p.costHigh <= maxCost),
  );
  if (fits.length === 0) return { variant: null, reason: 'no variant fits the budget with its whole confidence interval' };
  const best = [...fits].sort((a, b) =>
    maxError !== undefined ? a.cost - b.cost || a.error - b.error : a.error - b.error || a.cost - b.cost,
  )[0]!;
  const why =
    maxError !== undefined
      ? `cheapest variant whose error CI upper bound ${best.errorHigh.toPrecision(4)} <= ${maxError}`
      : `lowest-error variant whose cost CI upper bound ${best.costHigh.toPrecision(4)} <= ${maxCost}`;
  return {
    variant: best.name,
    reason: maxError !== undefined && maxCost !== undefined ? `${why} and cost CI upper bound <= ${maxCost}` : why,
  };
}
