import { mkdtemp, readFile, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { FEWEST_FRAMES } from '../helpers/cheap-workload.js';
import { runCli } from '../helpers/cli.js';
import { startService, type TestService, waitForJob } from '../helpers/service.js';

const WORKLOAD = 'workloads/materials/fresnel-furnace-probes.json';
const tmp = (name: string) => mkdtemp(path.join(os.tmpdir(), `re-${name}-`));

/**
 * The shipped probe workload, or its known mistake (Fresnel multiplied into colorNode) under the same
 * id. Every run here (the server's baseline too) takes the same copy: without the extremes' renders
 * and at the fewest frames, as no gate of it reads a timing and the gate the mistake regresses reads
 * the main arm's readback, so each run compares the same gates.
 */
async function manifestFile(broken: boolean): Promise<string> {
  const { extremes: _extremes, ...m } = JSON.parse(await readFile(WORKLOAD, 'utf8')) as {
    graph: Record<string, unknown>;
    extremes?: unknown;
  };
  Object.assign(m, { framePolicy: FEWEST_FRAMES });
  if (broken) m.graph.colorFresnel = 'multiplied';
  const file = path.join(await tmp('manifest'), 'fresnel-furnace-probes.json');
  await writeFile(file, JSON.stringify(m));
  return file;
}

describe('render-evidence run --baseline (real Chromium)', () => {
  let baselineDir: string;
  let svc: TestService;
  beforeAll(async () => {
    baselineDir = await tmp('baseline');
    expect((await runCli(['run', await manifestFile(false), '--out', baselineDir])).code).toBe(0);
    svc = await startService();
    const res = await fetch(`${svc.base}/v1/workloads`, {
      method: 'POST',
      body: await readFile(await manifestFile(false), 'utf8'),
      headers: { 'content-type': 'application/json' },
    });
    const job = await waitForJob(svc.base, ((await res.json()) as { location: string }).location);
    await fetch(`${svc.base}/v1/workloads/fresnel-furnace-probes/baseline`, {
      method: 'POST',
      body: JSON.stringify({ bundleId: job.bundleId }),
      headers: { 'content-type': 'application/json' },
    });
  }, 180_000);
  afterAll(async () => {
    await svc?.close();
  });

  it('passes a rerun of the same workload against a baseline folder', async () => {
    const r = await runCli(['run', await manifestFile(false), '--out', await tmp('rerun'), '--baseline', baselineDir]);
    expect(r.stderr).toMatch(/fresnel-furnace-probes: no gate regressed against fresnel-furnace-probes\./);
    expect(r.code).toBe(0);
  }, 120_000);

  it("fails the job and names each gate that regressed against the server's approved baseline", async () => {
    const r = await runCli(['run', await manifestFile(true), '--out', await tmp('broken'), '--baseline', svc.base]);
    expect(r.stderr).toMatch(
      /furnace-never-exceeds-incident regressed against fresnel-furnace-probes\.\S+: PASS in the baseline, FAIL now/,
    );
    expect(r.code).toBe(1);
  }, 120_000);
});
