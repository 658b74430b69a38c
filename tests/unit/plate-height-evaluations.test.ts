import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { MATERIAL_PLATE_FACTS } from '../../mechanisms/material-plate/facts.js';
import { materialPlateMetrics } from '../../mechanisms/material-plate/metrics.js';
import { MetricSet } from '../../mechanisms/shared/metric-set.js';
import { primaryArmName } from '../../schemas/arm-plan.js';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { evaluateGate } from '../../server/gates/evaluate-gates.js';

const manifest = WorkloadManifest.parse(
  JSON.parse(readFileSync(new URL('../../workloads/materials/gold-walnut-plate.json', import.meta.url), 'utf8')),
);
const KEY = 'materials.wgsl.height-evaluations-per-band';
const gate = manifest.gates.find((g) => g.metric === KEY)!;
const graph = manifest.graph.kind === 'material-plate' ? manifest.graph : undefined;
const primary = primaryArmName(manifest);

/** The plate metrics over these page facts alone (no readbacks), and the shipped gate's verdict. */
function evaluate(facts: Record<string, number>) {
  const out = new MetricSet();
  materialPlateMetrics(
    {
      manifest,
      build: { arms: [{ name: primary, features: [], passes: [], nodeCounts: {}, facts, views: [], compileMs: 0 }], compileMs: 0 },
      targets: new Map(),
      adapter: 'test',
      primary,
    },
    out,
  );
  const verdict = evaluateGate(gate, out.metrics[KEY], { adapterClass: 'software', unavailable: out.unavailable }).verdict;
  return { value: out.metrics[KEY]?.value, reason: out.unavailable.find((u) => u.metric === KEY)?.reason, verdict };
}
const noise = (evaluations: number, unbounded = 0) => ({
  [MATERIAL_PLATE_FACTS.wgslFragmentNoiseCalls]: evaluations,
  [MATERIAL_PLATE_FACTS.wgslFragmentNoiseCallsUnbounded]: unbounded,
});

describe('height evaluations per band (gold-walnut-plate: antique-gold and walnut, two structural fields)', () => {
  const bands = graph!.detailBands;

  it('passes on one evaluation per band beside the tarnish and grain fields', () => {
    expect(evaluate(noise(2 + bands))).toMatchObject({ value: 1, verdict: 'PASS' });
  });

  it('fails on a forward-difference normal: each band evaluated three times (a looped band counted per trip)', () => {
    expect(evaluate(noise(2 + 3 * bands))).toMatchObject({ value: 3, verdict: 'FAIL' });
  });

  it('refuses a count through a loop the WGSL does not bound, naming why', () => {
    const r = evaluate(noise(2 + bands, 1));
    expect(r.value).toBeUndefined();
    expect(r.reason).toMatch(/loop whose trip count the fragment WGSL does not fix/);
    expect(r.verdict).toBe('INSUFFICIENT_EVIDENCE');
  });
});
