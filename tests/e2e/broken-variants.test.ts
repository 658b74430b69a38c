import { mkdtemp, readFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { extremeArmName, primaryArmName } from '../../schemas/arm-plan.js';
import type { GateResult } from '../../schemas/bundle-files.js';
import type { ClaimsLedger } from '../../schemas/claims-ledger.js';
import type { EvidenceManifest } from '../../schemas/evidence-manifest.js';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { verifyBundle } from '../../server/bundle/verify-bundle.js';
import { brokenVariantOf, loadLedgers } from '../../server/claims/claims-ledgers.js';
import { collectManifestFiles } from '../../server/cli/manifest-files.js';
import { configFromEnv } from '../../server/config.js';
import { effectiveGates } from '../../server/gates/effective-gates.js';
import type { Measurement } from '../../server/measurement.js';
import { RenderRuntime, runtimeOptionsFrom } from '../../server/run/render-runtime.js';
import { evaluateMeasurement, runWorkload } from '../../server/run/run-workload.js';
import { BROKEN } from '../falsifiers/broken-variants.js';
import { perturbReadback, perturbSeedValue, READBACK_PERTURBATIONS } from '../falsifiers/readback-perturbations.js';
import { unlabelledNumbers, validateWithExportedSchema } from '../helpers/bundle-checks.js';
import { FEWEST_FRAMES } from '../helpers/cheap-workload.js';
import { measureOnWarmPage } from '../helpers/warm-measure.js';

/**
 * Falsifiers that need Chromium, one shipped render per workload: every known mistake the seeds
 * name (tests/falsifiers/broken-variants.ts, and every broken variant a claims ledger names, one
 * render per distinct change), built on purpose, must make the gates listed for it FAIL, and every readback perturbation
 * applied to the shipped run's own readbacks must make its gates FAIL; the same gates PASS on the
 * workload as shipped. Every shipped workload, listed here or not, is rendered as shipped (all its
 * extremes and sweep arms) and every one of its gates is computed: none FAILs. No gate on this
 * software adapter reads a timing (timing budgets are INSUFFICIENT_EVIDENCE here), so every render
 * samples the fewest frames the schema allows; a broken variant renders only the extremes its
 * gates read in the shipped run. A claim means the same at any resolution: the workloads of SECOND_RESOLUTION, extremes
 * included, rendered again at a resolution of another aspect give the verdicts of their shipped render
 * on every gate that is not a timing. The first workload of each graph kind runs as a job does
 * (runWorkload): every mechanism's bundle is written, verified, valid against the exported JSON
 * Schema, and labels every number.
 */

/** A GTAO, a material and a VFX workload at a second resolution of another aspect; small, to keep it cheap. */
const SECOND_RESOLUTION: Record<string, { width: number; height: number }> = {
  'ao/gtao-wall-receiver': { width: 144, height: 96 }, // 4:3 -> 3:2; its portrait extreme follows (96x144)
  'materials/fresnel-furnace-probes': { width: 96, height: 64 }, // 1:1 -> 3:2
  'vfx/aurora-slab': { width: 96, height: 72 }, // 16:9 -> 4:3
};

type Raw = Record<string, unknown> & {
  graph: Record<string, unknown>;
  features?: unknown;
  extremes?: { id: string }[];
};

/**
 * The extremes each gate of a shipped run reads: an extreme taken out of the run (its arm as planned
 * and as built, its readbacks, its declaration) changes the verdict or value of a gate that reads
 * it, or removes the gate (`extreme-<id>-...`). Derived from what the gates compute, not from their
 * names: a gate may read a metric an extreme feeds (a WGSL count against the reconstructed-normals arm).
 */
function extremesReadByGate(m: Measurement, manifest: WorkloadManifest, shipped: Map<string, GateResult>): Map<string, Set<string>> {
  const outcome = (g: GateResult) => `${g.verdict} ${g.value}`;
  const read = new Map([...shipped.keys()].map((id) => [id, new Set<string>()]));
  for (const e of manifest.extremes ?? []) {
    const arm = extremeArmName(e.id);
    const kept = (a: { name: string }) => a.name !== arm;
    const without = gatesOf(
      {
        ...m,
        plan: { ...m.plan, arms: m.plan.arms.filter(kept) },
        build: { ...m.build, arms: m.build.arms.filter(kept) },
        readbacks: m.readbacks.filter((r) => r.arm !== arm),
      },
      { ...manifest, extremes: manifest.extremes!.filter((x) => x !== e) },
    );
    for (const [id, g] of shipped) if (without.get(id) === undefined || outcome(without.get(id)!) !== outcome(g)) read.get(id)!.add(e.id);
  }
  return read;
}

const gatesOf = (m: Measurement, manifest: WorkloadManifest) =>
  new Map<string, GateResult>(evaluateMeasurement(m, manifest).gates.map((g) => [g.id, g]));

/** A known mistake built into a shipped workload: its graph (and features) changed, and the gates it must make FAIL. */
interface Variant {
  mistake: string;
  workload: string;
  gates: string[];
  change: (raw: Raw) => Pick<Raw, 'graph' | 'features'>;
}

/**
 * The fewest frames, and a warm-up frame only for a workload with a gate on the warm-up
 * (`sampling.warmup-frames-min`, e.g. ab-traces-warmed): no other gate reads a timing here, and the
 * build's first draw has already compiled every arm.
 */
function fewestFrames(raw: Raw) {
  const warmed = effectiveGates(WorkloadManifest.parse(raw)).some((g) => g.metric === 'sampling.warmup-frames-min');
  return { ...FEWEST_FRAMES, warmupFrames: warmed ? FEWEST_FRAMES.warmupFrames : 0 };
}

/** A broken variant: the graph changed, only the extremes its gates read (`read`), no sweep. */
function manifestOf(raw: Raw, v: Variant, read: Set<string>): WorkloadManifest {
  const { extremes, sweep: _sweep, ...rest } = raw;
  const kept = (extremes ?? []).filter((e) => read.has(e.id));
  return WorkloadManifest.parse({
    ...rest,
    ...v.change(raw),
    framePolicy: fewestFrames(raw),
    ...(kept.length ? { extremes: kept } : {}),
  });
}

/** The shipped workload as shipped: all its extremes and sweep arms, at the fewest frames. */
const asShipped = (raw: Raw): WorkloadManifest => WorkloadManifest.parse({ ...raw, framePolicy: fewestFrames(raw) });

const shippedWorkloads = (await collectManifestFiles(['workloads'])).map((f) => path.relative('workloads', f).replace(/\.json$/, ''));
const raws = new Map(
  await Promise.all(shippedWorkloads.map(async (w) => [w, JSON.parse(await readFile(`workloads/${w}.json`, 'utf8')) as Raw] as const)),
);
const kinds = new Map([...raws].map(([w, raw]) => [w, raw.graph.kind as string]));
const pathOfId = new Map([...raws].map(([w, raw]) => [raw.id as string, w]));

/**
 * The table's mistakes, then each ledger's broken variants it does not already build: one variant
 * per distinct change of a workload, failing every gate the table and the ledgers name for it.
 */
function allVariants(ledgers: ClaimsLedger[]): Variant[] {
  const table: Variant[] = BROKEN.map((b) => ({ ...b, change: (raw) => ({ graph: { ...raw.graph, ...b.graph } }) }));
  const fromLedgers: Variant[] = ledgers.flatMap((l) =>
    l.claims.flatMap((c) => {
      if (c.status !== 'gated' || !c.brokenVariant) return [];
      const b = c.brokenVariant;
      const change = (raw: Raw) => {
        const { graph, features } = brokenVariantOf(WorkloadManifest.parse(raw), b) as Pick<Raw, 'graph' | 'features'>;
        return { graph, features };
      };
      return [{ mistake: `claim ${c.id}`, workload: pathOfId.get(b.workload)!, gates: [b.gate], change }];
    }),
  );
  const byChange = new Map<string, Variant>();
  for (const v of [...table, ...fromLedgers]) {
    const raw = raws.get(v.workload)!;
    const { graph, features } = WorkloadManifest.parse({ ...raw, ...v.change(raw) });
    const key = `${v.workload} ${JSON.stringify(graph)} ${JSON.stringify(features)}`;
    const same = byChange.get(key);
    if (same) same.gates = [...new Set([...same.gates, ...v.gates])];
    else byChange.set(key, { ...v, gates: [...v.gates] });
  }
  return [...byChange.values()];
}
const VARIANTS = allVariants(await loadLedgers());

/**
 * Workloads with falsifiers first, in their tables' order, then every other shipped workload, grouped
 * by graph kind (stable): the runtime keeps one warm page, for the next render of the same kind.
 */
const listed = [...new Set([...[...VARIANTS, ...READBACK_PERTURBATIONS].map((e) => e.workload), ...shippedWorkloads])];
const kindOrder = [...new Set(listed.map((w) => kinds.get(w)))];
const workloads = listed
  .map((w, i) => ({ w, i }))
  .sort((a, b) => kindOrder.indexOf(kinds.get(a.w)) - kindOrder.indexOf(kinds.get(b.w)) || a.i - b.i)
  .map(({ w }) => w);

/** The first workload of each graph kind in that order: its shipped render is a job that writes a bundle. */
const bundled = new Set(kindOrder.map((k) => workloads.find((w) => kinds.get(w) === k)!));

const readJson = async <T>(file: string) => JSON.parse(await readFile(file, 'utf8')) as T;

/** A job's bundle as a CI keeps it: verified, valid against the exported JSON Schema, every number labelled, no performance PASS here. */
async function expectSoundBundle(dir: string): Promise<void> {
  expect((await verifyBundle(dir)).problems, dir).toEqual([]);
  const envelope = await readJson<EvidenceManifest>(path.join(dir, 'evidence-manifest.json'));
  expect(await validateWithExportedSchema(envelope), dir).toEqual([]);
  const normative = envelope.files.filter(
    (f) => f.status === 'captured' && ['normative-json', 'capture-session-document', 'capture-session-write-ledger'].includes(f.kind),
  );
  expect(normative.length, dir).toBeGreaterThanOrEqual(10);
  for (const f of normative) expect(unlabelledNumbers(await readJson(path.join(dir, f.path))), `${dir}/${f.path}`).toEqual([]);
  expect(envelope.captureSessions[0]!.adapterClass).toBe('software');
  expect(envelope.claimVerdicts.performanceCompliance).not.toBe('PASS');
}

describe('known mistakes and perturbed readbacks make their gates FAIL (real Chromium)', () => {
  let runtime: RenderRuntime;
  let bundlesDir: string;
  const render = (m: WorkloadManifest) => measureOnWarmPage(runtime, m);
  const expectVerdict = (gates: Map<string, GateResult>, ids: string[], verdict: 'PASS' | 'FAIL', what: string) => {
    for (const id of ids) {
      const g = gates.get(id);
      expect(g, `gate ${id} (${what})`).toBeDefined();
      expect(g!.verdict, `${id} (${what}): ${g!.reason}`).toBe(verdict);
    }
  };

  beforeAll(async () => {
    runtime = new RenderRuntime(runtimeOptionsFrom(configFromEnv()));
    bundlesDir = await mkdtemp(path.join(os.tmpdir(), 're-shipped-bundles-'));
  });
  /** The shipped render as a job: the measurement (for the perturbations) and the gates of the bundle it wrote. */
  const runAsJob = async (manifest: WorkloadManifest) => {
    let measurement: Measurement | undefined;
    const run = await runWorkload(runtime, manifest, bundlesDir, undefined, { onMeasured: (m) => (measurement = m) });
    await expectSoundBundle(run.dir);
    return { measurement: measurement!, gates: new Map(run.gates.map((g) => [g.id, g])) };
  };
  afterAll(async () => {
    await runtime?.close();
  });

  for (const workload of workloads) {
    const variants = VARIANTS.filter((b) => b.workload === workload);
    const perturbations = READBACK_PERTURBATIONS.filter((p) => p.workload === workload);
    const listed = [...new Set([...variants, ...perturbations].flatMap((e) => e.gates))];
    const raw = raws.get(workload)!;
    let shipped:
      | { manifest: WorkloadManifest; measurement: Measurement; gates: Map<string, GateResult>; extremesRead: Map<string, Set<string>> }
      | undefined;

    const job = bundled.has(workload);
    it(`${workload} as shipped: every gate computed, none FAIL${listed.length ? `; ${listed.join(', ')} PASS` : ''}${job ? '; its bundle sound' : ''}`, async () => {
      const manifest = asShipped(raw);
      const { measurement, gates } = job
        ? await runAsJob(manifest)
        : await render(manifest).then((m) => ({ measurement: m, gates: gatesOf(m, manifest) }));
      shipped = {
        manifest,
        measurement,
        gates,
        extremesRead: variants.length ? extremesReadByGate(measurement, manifest, gates) : new Map(),
      };
      const expected = effectiveGates(manifest).map((g) => g.id);
      expect([...gates.keys()].sort()).toEqual(expected.sort());
      for (const g of gates.values()) {
        expect(g.verdict, `${g.id} as shipped: ${g.reason}`).not.toBe('FAIL');
        if (g.verdict === 'PASS') expect(g.value, g.id).not.toBeNull();
      }
      expectVerdict(gates, listed, 'PASS', 'as shipped');
    }, 180_000);

    const second = SECOND_RESOLUTION[workload];
    if (second) {
      it(`${workload} at ${second.width}x${second.height}: the verdicts of its shipped render on every gate not a timing`, async () => {
        expect(shipped, 'the shipped run of this workload').toBeDefined();
        const manifest = WorkloadManifest.parse({
          ...raw,
          resolution: { ...(raw.resolution as object), ...second },
          framePolicy: fewestFrames(raw),
        });
        const verdicts = (gates: Map<string, GateResult>) =>
          Object.fromEntries([...gates.values()].filter((g) => !g.metric.startsWith('timing.')).map((g) => [g.id, g.verdict]));
        const own = verdicts(shipped!.gates);
        expect(Object.keys(own).length).toBeGreaterThan(0);
        expect(verdicts(gatesOf(await render(manifest), manifest))).toEqual(own);
      }, 240_000);
    }

    for (const p of perturbations) {
      it(`${workload}, readback ${p.view} (${p.change}): ${p.gates.join(', ')} FAIL`, () => {
        expect(shipped, 'the shipped run of this workload').toBeDefined();
        const perturbed = perturbReadback(shipped!.measurement, p, primaryArmName(shipped!.manifest));
        expectVerdict(gatesOf(perturbed, perturbSeedValue(shipped!.manifest, p)), p.gates, 'FAIL', p.change);
      });
    }

    for (const b of variants) {
      it(`${workload}, ${b.mistake}: ${b.gates.join(', ')} FAIL`, async () => {
        expect(shipped, 'the shipped run of this workload').toBeDefined();
        const read = new Set(b.gates.flatMap((id) => [...(shipped!.extremesRead.get(id) ?? [])]));
        const manifest = manifestOf(raw, b, read);
        expectVerdict(gatesOf(await render(manifest), manifest), b.gates, 'FAIL', b.mistake);
      }, 240_000);
    }
  }
});
