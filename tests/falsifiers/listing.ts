/**
 * The falsifiability listing: every gate of every shipped workload (workloads/**, the manifest's
 * gates plus those its extremes imply) with the tests that make it FAIL: a broken variant run in
 * Chromium, or a perturbed measured input run through the real metric code. A gate with none is
 * listed with 0. Configuration checks are not gates and are not listed.
 */
import { readdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { type GateSpec, WorkloadManifest } from '../../schemas/manifest.js';
import { effectiveGates } from '../../server/gates/effective-gates.js';
import { BROKEN, BROKEN_VARIANTS_TEST } from './broken-variants.js';
import { INPUT_FALSIFIERS, INPUT_FALSIFIERS_TEST } from './input-perturbations.js';
import { READBACK_PERTURBATIONS } from './readback-perturbations.js';

export interface Falsifier {
  test: string;
  name: string;
}

export interface ListedGate {
  workload: string;
  gate: GateSpec;
  manifest: WorkloadManifest;
  falsifiers: Falsifier[];
}

/** Shipped workloads by their path under workloads/ without `.json`. */
export function shippedWorkloads(root = 'workloads'): { workload: string; manifest: WorkloadManifest }[] {
  const walk = (dir: string): string[] =>
    readdirSync(dir, { withFileTypes: true }).flatMap((d) =>
      d.isDirectory() ? walk(path.join(dir, d.name)) : d.name.endsWith('.json') ? [path.join(dir, d.name)] : [],
    );
  return walk(root)
    .sort()
    .map((file) => ({
      workload: path
        .relative(root, file)
        .replace(/\.json$/, '')
        .split(path.sep)
        .join('/'),
      manifest: WorkloadManifest.parse(JSON.parse(readFileSync(file, 'utf8'))),
    }));
}

export function falsifiabilityListing(root = 'workloads'): ListedGate[] {
  return shippedWorkloads(root).flatMap(({ workload, manifest }) =>
    effectiveGates(manifest).map((gate) => ({
      workload,
      gate,
      manifest,
      falsifiers: [
        ...BROKEN.filter((b) => b.workload === workload && b.gates.includes(gate.id)).map((b) => ({
          test: BROKEN_VARIANTS_TEST,
          name: b.mistake,
        })),
        ...READBACK_PERTURBATIONS.filter((p) => p.workload === workload && p.gates.includes(gate.id)).map((p) => ({
          test: BROKEN_VARIANTS_TEST,
          name: `readback ${p.view}: ${p.change}`,
        })),
        ...INPUT_FALSIFIERS.filter((f) => f.applies(gate, manifest)).map((f) => ({ test: INPUT_FALSIFIERS_TEST, name: f.id })),
      ],
    })),
  );
}

/** One line per gate and a count of gates without a falsifying test. */
export function formatListing(rows: ListedGate[]): string[] {
  const lines = rows.map(
    (r) =>
      `${`${r.workload}/${r.gate.id}`.padEnd(72)} ${r.falsifiers.length ? r.falsifiers.map((f) => `${path.basename(f.test)}: ${f.name}`).join('; ') : '0 (no falsifying test)'}`,
  );
  const none = rows.filter((r) => r.falsifiers.length === 0).length;
  return [
    ...lines,
    `${rows.length} gates in ${new Set(rows.map((r) => r.workload)).size} shipped workloads; gates without a falsifying test: ${none}`,
  ];
}
