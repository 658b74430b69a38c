import { executedSites, executedTotal } from '../shared/wgsl-executed.js';

/**
 * Evaluations of three's MaterialX Perlin noise (`mx_perlin_noise_float_0/1`, the functions
 * `mx_noise_float` emits) per invocation of a generated WGSL stage: each call site times its
 * enclosing constant loops and the calls of the `fn` it sits in (its own definitions not
 * counted), with the call sites under a loop whose trip count the text does not fix. Pure, so
 * the page can count what three generated and tests can check it.
 */
export function noiseEvaluations(code: string): { evaluations: number; unboundedSites: number } {
  const t = executedTotal(executedSites(code, /\bmx_perlin_noise_float_[01]\s*\(/g));
  return { evaluations: t.executions, unboundedSites: t.unbounded };
}
