import type { DecodedTarget } from '../../mechanisms/shared/decoded-target.js';
import type { MetricSet } from '../../mechanisms/shared/metric-set.js';
import { variantName } from '../../schemas/arm-plan.js';
import type { MetricValue } from '../../schemas/bundle-files.js';
import { type Sweep, sweepGrid, type WorkloadManifest } from '../../schemas/manifest.js';
import { boxDownsample } from '../image/downsample.js';
import { type PixelErrorMap, relativeSquaredErrorMap, squaredErrorMap, tileBootstrap } from '../image/error-metrics.js';
import { hdrFlip, ldrFlip } from '../image/flip.js';
import type { FloatImage } from '../image/image.js';
import type { Measurement } from '../measurement.js';
import { type ParetoSplit, paretoSplit, type Recommendation, recommend, type TradePoint } from '../stats/pareto.js';

export interface SweepOutcome {
  sweep: Sweep;
  /** Each variant's cost and error, and its per-pixel error map against the reference (the metric's own map). */
  variants: {
    name: string;
    params: Record<string, string | number | boolean>;
    cost?: MetricValue;
    error?: MetricValue;
    errorMap?: FloatImage;
  }[];
  split: ParetoSplit;
  recommendation: Recommendation;
  reference: { key: string; hit: boolean };
}

/** Each error metric as a per-pixel map (test, reference) whose image mean is the metric (rmse: the root of it). */
const MAPS: Record<Sweep['error']['metric'], { map: PixelErrorMap; finish: (mean: number) => number; unit: string; describe: string }> = {
  rmse: { map: squaredErrorMap, finish: Math.sqrt, unit: 'linear RGB', describe: 'RMSE in linear light' },
  'relative-mse': {
    map: relativeSquaredErrorMap,
    finish: (x) => x,
    unit: 'relative',
    describe: 'relative MSE (squared error / (reference^2 + 0.01))',
  },
  'flip-ldr': { map: (test, ref) => ldrFlip(ref, test).errorMap, finish: (x) => x, unit: 'FLIP', describe: 'mean LDR-FLIP' },
  'flip-hdr': { map: (test, ref) => hdrFlip(ref, test).errorMap, finish: (x) => x, unit: 'FLIP', describe: 'mean HDR-FLIP' },
};

/** Error of every sweep variant against the box-filtered supersampled reference, then the trade-off. */
export function sweepMetrics(
  m: Measurement,
  manifest: WorkloadManifest,
  targets: Map<string, DecodedTarget>,
  set: MetricSet,
  adapter: string,
): SweepOutcome | null {
  const sweep = manifest.sweep;
  if (!sweep || !m.reference) return null;
  const { view, metric, tilePixels } = sweep.error;
  const refTarget = targets.get(`reference.${view}`);
  const reference: FloatImage | undefined = refTarget && boxDownsample(refTarget, sweep.reference.supersample);
  const how = MAPS[metric];
  const variants = sweepGrid(sweep.parameters).map((params, i) => {
    const name = variantName(i);
    let errorMap: FloatImage | undefined;
    const key = `sweep.${name}.error`;
    const test = targets.get(`${name}.${view}`);
    if (!reference || !test) set.missing(key, `readback ${reference ? `${name}.${view}` : `reference.${view}`} missing`);
    else if (test.width !== reference.width || test.height !== reference.height)
      set.missing(key, `variant ${name} is ${test.width}x${test.height}, the reference ${reference.width}x${reference.height}`);
    else {
      try {
        const ci = tileBootstrap(test, reference, how.map, { tile: tilePixels, seed: manifest.seed, confidence: 0.95 });
        const src = `${how.describe} of ${name}.${view} against the ${sweep.reference.supersample}x supersampled reference (box-filtered in linear light), bootstrap over ${ci.tiles} tiles of ${tilePixels}px, ${ci.excludedNonFinite} non-finite pixels excluded, ${adapter}`;
        const bound = (v: number) => ({ value: how.finish(v), unit: how.unit, label: 'Measured' as const, source: src });
        set.put(key, how.finish(ci.estimate), how.unit, 'Measured', src, {
          low: bound(ci.low),
          high: bound(ci.high),
          confidence: { value: ci.confidence, unit: 'probability', label: 'Authored', source: 'error CI confidence' },
        });
        errorMap = how.map(test, reference);
      } catch (err) {
        set.missing(key, `error metric failed: ${(err as Error).message}`);
      }
    }
    return { name, params, cost: set.metrics[`timing.sweep.${name}`], error: set.metrics[key], ...(errorMap ? { errorMap } : {}) };
  });
  const points: TradePoint[] = variants.map((v) => ({
    name: v.name,
    cost: v.cost?.value ?? NaN,
    costHigh: v.cost?.ci?.high.value ?? v.cost?.value ?? NaN,
    error: v.error?.value ?? NaN,
    errorHigh: v.error?.ci?.high.value ?? v.error?.value ?? NaN,
  }));
  const recommendation = recommend(points, {
    ...(sweep.budget?.maxError !== undefined ? { maxError: sweep.budget.maxError } : {}),
    ...(sweep.budget?.maxCostMs !== undefined ? { maxCost: sweep.budget.maxCostMs } : {}),
  });
  return { sweep, variants, split: paretoSplit(points), recommendation, reference: m.reference };
}
