import { mkdtemp, readFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { GateResult } from '../../schemas/bundle-files.js';
import type { BrokenVariant } from '../../schemas/claims-ledger.js';
import { applyOverrides, WorkloadManifest } from '../../schemas/manifest.js';
import { loadLedgers } from '../../server/claims/claims-ledgers.js';
import { configFromEnv } from '../../server/config.js';
import { RenderRuntime, runtimeOptionsFrom } from '../../server/run/render-runtime.js';
import { runWorkload } from '../../server/run/run-workload.js';

/** Broken variants tests/e2e/broken-variants.test.ts already builds: not run twice. */
const BUILT_ELSEWHERE = new Set([
  'gtao-direct-only {"aoComposition":"final-multiply"} ao-leaves-direct-light',
  'gtao-wall-receiver {"aoSampling":"mesh-uv"} scrambled-uvs-leave-ao-unchanged',
  'gtao-tier-full {"denoisePlacement":"inline"} denoise-materialised-once',
  'gtao-ao-off {"aoBypass":"zero-strength"} no-unneeded-attachments',
]);
const variantOf = (b: BrokenVariant) => `${b.workload} ${JSON.stringify(b.graph)}${b.features ? ` [${b.features.join(',')}]` : ''}`;
const keyOf = (b: BrokenVariant) => `${variantOf(b)} ${b.gate}`;

const ao = (await loadLedgers()).find((l) => l.skill === 'threejs-ambient-contact-shading')!;
const variants = [
  ...new Map(
    ao.claims.flatMap((c) =>
      c.status === 'gated' && c.brokenVariant ? [[keyOf(c.brokenVariant), { claim: c.id, ...c.brokenVariant }] as const] : [],
    ),
  ).values(),
].filter((b) => !BUILT_ELSEWHERE.has(keyOf(b)));

async function manifestOf(workload: string, b?: BrokenVariant): Promise<WorkloadManifest> {
  const m = WorkloadManifest.parse(JSON.parse(await readFile(`workloads/ao/${workload}.json`, 'utf8')));
  if (!b) return m;
  const { graph, features } = applyOverrides(m.graph, m.features, b.graph);
  return WorkloadManifest.parse({ ...m, graph, features: b.features ?? features });
}

/**
 * Every named mistake of the ambient-contact-shading claims ledger, built on purpose: the gate the
 * ledger names passes on the workload as shipped and fails on the broken variant.
 */
describe('AO claims ledger: each broken variant fails the gate that answers its claim (real Chromium)', () => {
  let runtime: RenderRuntime;
  let out: string;
  const shipped = new Map<string, Promise<GateResult[]>>();
  // One render per broken manifest, however many claims name its gates.
  const broken = new Map<string, Promise<GateResult[]>>();
  const gatesOf = async (m: WorkloadManifest) => (await runWorkload(runtime, m, out)).gates;
  const verdict = (gates: GateResult[], id: string) => {
    const g = gates.find((x) => x.id === id);
    expect(g, `gate ${id}`).toBeDefined();
    return `${g!.verdict}: ${g!.reason}`;
  };

  beforeAll(async () => {
    runtime = new RenderRuntime(runtimeOptionsFrom(configFromEnv()));
    out = await mkdtemp(path.join(os.tmpdir(), 're-ao-claims-'));
  });
  afterAll(async () => {
    await runtime?.close();
  });

  it('the ledger names broken variants beyond those built elsewhere', () => {
    expect(variants.length).toBeGreaterThan(0);
  });

  for (const b of variants) {
    it(`${b.claim}: ${b.workload} ${JSON.stringify(b.graph)}${b.features ? ` features [${b.features.join(', ')}]` : ''} fails ${b.gate}`, async () => {
      if (!shipped.has(b.workload)) shipped.set(b.workload, manifestOf(b.workload).then(gatesOf));
      expect(verdict(await shipped.get(b.workload)!, b.gate)).toMatch(/^PASS/);
      const change = variantOf(b);
      if (!broken.has(change)) broken.set(change, manifestOf(b.workload, b).then(gatesOf));
      expect(verdict(await broken.get(change)!, b.gate)).toMatch(/^FAIL/);
    }, 120_000);
  }
});
