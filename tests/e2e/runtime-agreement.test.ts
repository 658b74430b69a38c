import { mkdir, mkdtemp, readdir, readFile, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import type { RenderTargetRecord } from '../../schemas/bundle-files.js';
import { readStoredReadback } from '../../server/bundle/render-target-files.js';
import { cheapAurora } from '../helpers/cheap-workload.js';
import { type CliResult, runCli } from '../helpers/cli.js';

/**
 * Chromium and dawn.node are both Dawn, on the same SwiftShader library here (Chromium's ICD), so
 * one workload gives the same verdicts and, within a stated tolerance, the same readbacks. Where
 * they may differ: each runtime compiles the same generated WGSL with its own Dawn/Tint build
 * (Chromium 156's vs npm webgpu 0.6.2's), which may order or fuse float32 arithmetic differently;
 * such a difference (~1e-7 relative) can move a value across one float16 rounding step and no
 * further. Tolerance: 1 float16 ulp per value. Adapter info, features and limits are reported
 * differently (Chromium masks the adapter's device and description), and timings are per run.
 * Diagnostic views stored as float32 have no coarser rounding step to absorb that difference: a
 * fused multiply-add or a reordered sum among a value's last operations moves it a few float32
 * steps, so the allowance there is 4 float32 ulps (an allowance, not fitted: both runtimes agreed
 * bit for bit on every float32 view when this was written).
 */
const TOLERANCE_ULP = 1;
const FLOAT32_TOLERANCE_ULP = 4;

/** Distance in representable float16 steps between two bit patterns (sign-magnitude made monotonic). */
function halfUlpDistance(a: number, b: number): number {
  const ordered = (h: number) => (h & 0x8000 ? -(h & 0x7fff) : h);
  return Math.abs(ordered(a) - ordered(b));
}

/** Distance in representable float32 steps between two bit patterns. */
function floatUlpDistance(a: number, b: number): number {
  const ordered = (f: number) => (f < 0 ? -(f & 0x7fffffff) : f);
  return Math.abs(ordered(a) - ordered(b));
}

const STEP = {
  float16: {
    bytes: 2,
    tolerance: TOLERANCE_ULP,
    distance: (a: Buffer, b: Buffer, i: number) => halfUlpDistance(a.readUInt16LE(i), b.readUInt16LE(i)),
  },
  float32: {
    bytes: 4,
    tolerance: FLOAT32_TOLERANCE_ULP,
    distance: (a: Buffer, b: Buffer, i: number) => floatUlpDistance(a.readInt32LE(i), b.readInt32LE(i)),
  },
};

const readJson = async <T>(file: string) => JSON.parse(await readFile(file, 'utf8')) as T;

interface Bundle {
  dir: string;
  gates: { id: string; metric: string; verdict: string }[];
  claimVerdicts: Record<string, string>;
  targets: RenderTargetRecord[];
}

async function bundlesIn(out: string): Promise<Map<string, Bundle>> {
  const found = new Map<string, Bundle>();
  for (const d of await readdir(out, { withFileTypes: true })) {
    if (!d.isDirectory()) continue;
    const dir = path.join(out, d.name);
    const { gates } = await readJson<{ gates: Bundle['gates'] }>(path.join(dir, 'gates.json'));
    const { claimVerdicts } = await readJson<{ claimVerdicts: Bundle['claimVerdicts'] }>(path.join(dir, 'evidence-manifest.json'));
    const { targets } = await readJson<{ targets: Bundle['targets'] }>(path.join(dir, 'render-targets.json'));
    found.set(d.name.split('.')[0]!, { dir, gates, claimVerdicts, targets });
  }
  return found;
}

describe('chromium and dawn runtimes agree (SwiftShader)', () => {
  let runs: { chromium: CliResult; dawn: CliResult };
  let chromium: Map<string, Bundle>;
  let dawn: Map<string, Bundle>;

  beforeAll(async () => {
    const tmp = await mkdtemp(path.join(os.tmpdir(), 're-agreement-'));
    const workloads = path.join(tmp, 'workloads');
    await mkdir(workloads);
    // The cheapest aurora (readbacks, extremes) and the triplanar ledger at 48x48 (generated-WGSL inspection).
    await writeFile(path.join(workloads, 'aurora-slab.json'), JSON.stringify(cheapAurora()));
    const ledger = await readJson<Record<string, Record<string, unknown>>>('workloads/materials/triplanar-ledger.json');
    const small = {
      ...ledger,
      resolution: { width: 48, height: 48, dpr: 1 },
      framePolicy: { ...ledger.framePolicy, warmupFrames: 0, minSamples: 2, maxSamples: 4 },
    };
    await writeFile(path.join(workloads, 'triplanar-ledger.json'), JSON.stringify(small));
    runs = {
      chromium: await runCli(['run', workloads, '--out', path.join(tmp, 'chromium')]),
      dawn: await runCli(['run', workloads, '--out', path.join(tmp, 'dawn'), '--runtime', 'dawn']),
    };
    chromium = await bundlesIn(path.join(tmp, 'chromium'));
    dawn = await bundlesIn(path.join(tmp, 'dawn'));
  }, 600_000);

  it('measures every workload on both runtimes', () => {
    for (const run of Object.values(runs)) expect(run.stderr).not.toMatch(/not measured/);
    expect(runs.dawn.code).toBe(runs.chromium.code);
    expect([...dawn.keys()].sort()).toEqual(['aurora-slab', 'triplanar-ledger']);
    expect([...chromium.keys()].sort()).toEqual([...dawn.keys()].sort());
  });

  it('gives the same gate and claim verdicts', () => {
    for (const [id, d] of dawn) {
      const c = chromium.get(id)!;
      expect(
        d.gates.map((g) => [g.id, g.verdict]),
        id,
      ).toEqual(c.gates.map((g) => [g.id, g.verdict]));
      expect(d.claimVerdicts, id).toEqual(c.claimVerdicts);
    }
  });

  it(`reads back the same render targets, every value within ${TOLERANCE_ULP} float16 or ${FLOAT32_TOLERANCE_ULP} float32 ulp`, async () => {
    expect([halfUlpDistance(0x3c00, 0x3c01), halfUlpDistance(0x0000, 0x8000), halfUlpDistance(0x0001, 0x8001)]).toEqual([1, 0, 2]);
    let values = 0;
    for (const [id, d] of dawn) {
      const c = chromium.get(id)!;
      expect(
        d.targets.map((t) => [t.name, t.texelType]),
        id,
      ).toEqual(c.targets.map((t) => [t.name, t.texelType]));
      for (const t of d.targets) {
        const a = Buffer.from(await readStoredReadback(d.dir, t));
        const b = Buffer.from(await readStoredReadback(c.dir, c.targets.find((x) => x.name === t.name)!));
        expect(a.byteLength, `${id} ${t.name}`).toBe(b.byteLength);
        const step = STEP[t.texelType as keyof typeof STEP];
        expect(step, `${id} ${t.name}: ${t.texelType}`).toBeDefined();
        let worst = 0;
        for (let i = 0; i < a.byteLength; i += step.bytes) worst = Math.max(worst, step.distance(a, b, i));
        expect(worst, `${id} ${t.name}`).toBeLessThanOrEqual(step.tolerance);
        values += a.byteLength / step.bytes;
      }
    }
    expect(values).toBeGreaterThan(0);
  });

  it('records which runtime ran the page', async () => {
    for (const [bundles, runtime] of [
      [dawn, 'dawn-node'],
      [chromium, 'chromium'],
    ] as const) {
      for (const b of bundles.values())
        expect((await readJson<{ runtime: string }>(path.join(b.dir, 'renderer-info.json'))).runtime).toBe(runtime);
    }
  });
});
