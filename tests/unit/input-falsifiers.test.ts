import { describe, expect, it } from 'vitest';
import { evaluateGate } from '../../server/gates/evaluate-gates.js';
import { INPUT_FALSIFIERS } from '../falsifiers/input-perturbations.js';
import { falsifiabilityListing } from '../falsifiers/listing.js';

/**
 * Every shipped gate that is a pure function of a measured input (a readback's health, a node count,
 * a timestamp delta, a sweep error, a fact read from the built objects) FAILs when the real metric
 * code runs on that input perturbed. Decided as on a hardware adapter, so timing gates are decided.
 */
describe('perturbed measured inputs make their gates FAIL', () => {
  const rows = falsifiabilityListing().flatMap((r) =>
    INPUT_FALSIFIERS.filter((f) => f.applies(r.gate, r.manifest)).map((f) => ({ ...r, f })),
  );
  it('covers the readback, graph, timing, sweep and built-object gates of the shipped workloads', () => {
    expect(new Set(rows.map((r) => r.f.id))).toEqual(new Set(INPUT_FALSIFIERS.map((f) => f.id)));
  });
  for (const r of rows) {
    it(`${r.workload}/${r.gate.id} (${r.gate.metric}): ${r.f.id}`, () => {
      const set = r.f.metrics(r.gate, r.manifest);
      const result = evaluateGate(r.gate, set.metrics[r.gate.metric], { adapterClass: 'hardware', unavailable: set.unavailable });
      expect(result.verdict, result.reason).toBe('FAIL');
    });
  }
});
