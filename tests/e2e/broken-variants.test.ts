import { mkdtemp, readFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { configFromEnv } from '../../server/config.js';
import { RenderRuntime, runtimeOptionsFrom } from '../../server/run/render-runtime.js';
import { runWorkload } from '../../server/run/run-workload.js';

/**
 * Every known mistake the seeds name, built on purpose from a shipped workload, must be caught by
 * the gate the seed names for it; the same gate must pass on the workload as shipped. Extremes are
 * kept only where the catching gate is an extreme's, so each run stays a few seconds.
 */
const BROKEN: { mistake: string; workload: string; graph: Record<string, unknown>; gate: string }[] = [
  { mistake: 'AO multiplied into the final colour', workload: 'ao/gtao-direct-only', graph: { aoComposition: 'final-multiply' }, gate: 'ao-leaves-direct-light' },
  { mistake: 'AO sampled with mesh uv()', workload: 'ao/gtao-wall-receiver', graph: { aoSampling: 'mesh-uv' }, gate: 'scrambled-uvs-leave-ao-unchanged' },
  { mistake: 'denoise embedded in builtinAOContext', workload: 'ao/gtao-tier-full', graph: { denoisePlacement: 'inline' }, gate: 'denoise-materialised-once' },
  { mistake: "AO 'off' by zero strength", workload: 'ao/gtao-ao-off', graph: { aoBypass: 'zero-strength' }, gate: 'no-unneeded-attachments' },
  { mistake: 'fractional metalness 0.78 for gold', workload: 'materials/gold-walnut-plate', graph: { goldMetalness: 0.78 }, gate: 'metalness-endpoints' },
  { mistake: 'Fresnel multiplied into colorNode', workload: 'materials/fresnel-furnace-probes', graph: { colorFresnel: 'multiplied' }, gate: 'furnace-never-exceeds-incident' },
  { mistake: 'a cloned material per instance', workload: 'materials/instanced-dissolve', graph: { perInstanceState: 'cloned-material' }, gate: 'one-material' },
  { mistake: 'specular AA adding the geometric term again', workload: 'materials/gold-walnut-plate', graph: { specularAA: 'geometric-again' }, gate: 'aa-no-geometric-double-count' },
  { mistake: 'a colour texture sampled as NoColorSpace', workload: 'materials/colour-management', graph: { colorTextureColorSpace: 'none' }, gate: 'colour-texture-decoded' },
  { mistake: 'an atlas without mip gutters', workload: 'materials/atlas-mip-gutters', graph: { gutterTexels: 0 }, gate: 'no-atlas-bleed' },
  { mistake: 'aurora accumulation without step length', workload: 'vfx/aurora-slab', graph: { accumulation: 'unweighted' }, gate: 'mean-radiance-step-independent' },
  { mistake: 'a normalised zero optical-axis vector', workload: 'vfx/lens-flare', graph: { axisDirection: 'normalize-zero' }, gate: 'extreme-source-on-axis-finite' },
  { mistake: 'screen-radius deformation instead of field angle', workload: 'vfx/lens-flare', graph: { deformation: 'screen-radius' }, gate: 'pupil-deformed-by-field-angle' },
  { mistake: 'scanlines faded to zero', workload: 'vfx/hologram', graph: { scanlineFade: 'zero' }, gate: 'far-scanlines-fade-to-band-mean' },
  { mistake: 'per-shape sweep ranges', workload: 'vfx/hologram', graph: { sweepRange: 'per-shape' }, gate: 'sweep-line-continuous' },
  { mistake: 'a dense swap that updates only mesh.count', workload: 'vfx/spark-pool', graph: { swap: 'count-only' }, gate: 'dense-swap-invariant' },
  { mistake: 'an odd Jacobi count (projection reads stale pressure A)', workload: 'vfx/fluid-fire', graph: { jacobiIterations: 3 }, gate: 'no-stale-pressure' },
  { mistake: 'velocity advected without world-size conversion on a non-cubic box', workload: 'vfx/fluid-advection', graph: { velocityConversion: 'none' }, gate: 'dye-moves-by-velocity' },
  { mistake: 'Math.random seeding', workload: 'vfx/spark-pool', graph: { random: 'math-random' }, gate: 'seeded-rerun-identical' },
];

async function variant(workload: string, graph: Record<string, unknown>, gate: string): Promise<WorkloadManifest> {
  const m = JSON.parse(await readFile(`workloads/${workload}.json`, 'utf8')) as Record<string, unknown> & { graph: Record<string, unknown> };
  const { extremes, sweep: _sweep, ...rest } = m;
  return WorkloadManifest.parse({ ...rest, graph: { ...m.graph, ...graph }, ...(gate.startsWith('extreme-') ? { extremes } : {}) });
}

describe('known mistakes are caught by the gate the seed names (real Chromium)', () => {
  let runtime: RenderRuntime;
  let out: string;
  const verdict = async (m: WorkloadManifest, gate: string) => {
    const run = await runWorkload(runtime, m, out);
    const g = run.gates.find((x) => x.id === gate);
    expect(g, `gate ${gate} in ${m.id}`).toBeDefined();
    return g!.verdict;
  };

  beforeAll(async () => {
    runtime = new RenderRuntime(runtimeOptionsFrom(configFromEnv()));
    out = await mkdtemp(path.join(os.tmpdir(), 're-broken-'));
  });
  afterAll(async () => {
    await runtime?.close();
  });

  for (const b of BROKEN) {
    it(`${b.mistake}: ${b.gate} passes as shipped, fails when broken`, async () => {
      expect(await verdict(await variant(b.workload, {}, b.gate), b.gate)).toBe('PASS');
      expect(await verdict(await variant(b.workload, b.graph, b.gate), b.gate)).toBe('FAIL');
    }, 120_000);
  }
});
