import { gtaoTapsPerPixel } from '../derived/formulas.js';
import { primaryFacts, type MetricInputs, type MetricSet } from './metric-set.js';

export function gtaoMetrics(inputs: MetricInputs, out: MetricSet): void {
  const samples = primaryFacts(inputs)['built.gtao-samples'];
  if (samples === undefined) out.missing('derived.gtao-taps-per-pixel', `arm ${inputs.primary} built no GTAONode`);
  else out.put('derived.gtao-taps-per-pixel', gtaoTapsPerPixel(samples), 'depth taps / AO pixel', 'Derived', `2 * D * S, D = samples < 30 ? 3 : 5, S = floor((samples + D - 1) / D), with the built GTAONode's samples uniform ${samples}`);
}
