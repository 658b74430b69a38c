import type { GateSpec, WorkloadManifest } from '../../schemas/manifest.js';

/**
 * The manifest's gates plus those its declarations imply: every declared extreme gates its
 * readbacks at zero NaN/Inf and zero half-float overflow.
 */
export function effectiveGates(m: WorkloadManifest): GateSpec[] {
  const zero = (id: string, metric: string, what: string): GateSpec => ({
    id,
    claim: 'visualCorrectness',
    metric,
    comparison: '==',
    threshold: { value: 0, unit: 'values', label: 'Gated', source: `declared extreme: ${what}` },
    tolerance: 0,
  });
  const implied = (m.extremes ?? []).flatMap((e) => [
    zero(`extreme-${e.id}-finite`, `extremes.${e.id}.non-finite-values`, 'every readback NaN/Inf free'),
    zero(`extreme-${e.id}-no-overflow`, `extremes.${e.id}.half-overflow`, 'no value beyond half-float range (65504)'),
  ]);
  return [...m.gates, ...implied];
}
