import { existsSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { effectiveGates } from '../../server/gates/effective-gates.js';
import { BROKEN, BROKEN_VARIANTS_TEST } from '../falsifiers/broken-variants.js';
import { INPUT_FALSIFIERS_TEST } from '../falsifiers/input-perturbations.js';
import { falsifiabilityListing, formatListing, shippedWorkloads } from '../falsifiers/listing.js';
import { READBACK_PERTURBATIONS } from '../falsifiers/readback-perturbations.js';

describe('falsifiability: every gate of every shipped workload has a test that makes it FAIL', () => {
  const rows = falsifiabilityListing();
  const shipped = new Map(shippedWorkloads().map((w) => [w.workload, new Set(effectiveGates(w.manifest).map((g) => g.id))]));

  it('lists every gate with its falsifiers; none has 0', () => {
    const lines = formatListing(rows);
    expect(lines.at(-1)).toMatch(/gates without a falsifying test: 0$/);
    expect(rows.filter((r) => r.falsifiers.length === 0).map((r) => `${r.workload}/${r.gate.id}`)).toEqual([]);
  });

  it('names only shipped workloads and their gates', () => {
    for (const entry of [...BROKEN, ...READBACK_PERTURBATIONS]) {
      expect(shipped.has(entry.workload), entry.workload).toBe(true);
      for (const g of entry.gates) expect(shipped.get(entry.workload)!.has(g), `${entry.workload}/${g}`).toBe(true);
    }
  });

  it('names test files that exist and are driven by these tables', () => {
    const driven: [string, string[]][] = [
      [BROKEN_VARIANTS_TEST, ['BROKEN', 'READBACK_PERTURBATIONS', "'FAIL'"]],
      [INPUT_FALSIFIERS_TEST, ['INPUT_FALSIFIERS', "'FAIL'"]],
    ];
    for (const [file, uses] of driven) {
      expect(existsSync(file), file).toBe(true);
      const text = readFileSync(file, 'utf8');
      for (const u of uses) expect(text, `${file} uses ${u}`).toContain(u);
    }
    for (const r of rows) for (const f of r.falsifiers) expect([BROKEN_VARIANTS_TEST, INPUT_FALSIFIERS_TEST]).toContain(f.test);
  });
});
