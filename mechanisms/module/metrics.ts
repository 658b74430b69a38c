import type { MechanismMetrics } from '../shared/metric-set.js';

/**
 * A user's module has no metrics of its own: the service knows nothing of what it draws, so its
 * gates read the generic metrics (view statistics, comparisons, golden images, facts, timings and
 * the pipeline ledger), which every graph has.
 */
export const moduleMetrics: MechanismMetrics = () => undefined;
