import { readFile } from 'node:fs/promises';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { configFromEnv } from '../../server/config.js';
import { RenderRuntime, runtimeOptionsFrom } from '../../server/run/render-runtime.js';
import { evaluateMeasurement } from '../../server/run/run-workload.js';
import { FEWEST_FRAMES } from '../helpers/cheap-workload.js';
import { measureOnWarmPage } from '../helpers/warm-measure.js';

/**
 * A claim about a mechanism means the same at any resolution: a shipped GTAO, material and VFX
 * workload, extremes included, at its own resolution and at a second one of another aspect, gives
 * the same verdict on every gate that is not a timing (timings are not resolution claims and are
 * left out). Small second resolutions keep it cheap; no gate reads a timing, so few frames.
 */
const SECOND: { workload: string; width: number; height: number }[] = [
  { workload: 'ao/gtao-wall-receiver', width: 144, height: 96 }, // 4:3 -> 3:2; its portrait extreme follows (96x144)
  { workload: 'materials/fresnel-furnace-probes', width: 96, height: 64 }, // 1:1 -> 3:2
  { workload: 'vfx/aurora-slab', width: 96, height: 72 }, // 16:9 -> 4:3
];

describe('verdicts do not depend on the resolution (real Chromium)', () => {
  let runtime: RenderRuntime;
  // The second resolution renders on the page the first left warm, as a job of the same graph kind would.
  const verdicts = async (m: WorkloadManifest) => {
    const { gates } = evaluateMeasurement(await measureOnWarmPage(runtime, m), m);
    return Object.fromEntries(gates.filter((g) => !g.metric.startsWith('timing.')).map((g) => [g.id, g.verdict]));
  };

  beforeAll(() => {
    runtime = new RenderRuntime(runtimeOptionsFrom(configFromEnv()));
  });
  afterAll(async () => {
    await runtime?.close();
  });

  for (const s of SECOND) {
    it(`${s.workload}: the same verdicts at ${s.width}x${s.height} as at its own resolution`, async () => {
      const raw = JSON.parse(await readFile(`workloads/${s.workload}.json`, 'utf8')) as Record<string, unknown> & {
        resolution: Record<string, number>;
      };
      const { sweep: _sweep, ...rest } = raw;
      const at = (width: number, height: number) =>
        WorkloadManifest.parse({ ...rest, resolution: { ...raw.resolution, width, height }, framePolicy: FEWEST_FRAMES });
      const own = await verdicts(at(raw.resolution.width!, raw.resolution.height!));
      const second = await verdicts(at(s.width, s.height));
      expect(Object.keys(own).length).toBeGreaterThan(0);
      expect(second).toEqual(own);
    }, 240_000);
  }
});
