import { readFile } from 'node:fs/promises';
import { WorkloadManifest } from '../schemas/manifest.js';
import { calibrate, calibrationLines } from '../server/cli/calibrate-command.js';
import type { RenderRuntime } from '../server/run/render-runtime.js';

/** Real A/A comparisons on this machine's adapter through the real stop rule: decided count, position effect, MDE. */
export async function aaCalibration(runtime: RenderRuntime, out: string, runs = 20): Promise<void> {
  console.log(`\n## A/A self-check: ${runs} comparisons of identical GTAO arms (render-evidence calibrate)`);
  const manifest = WorkloadManifest.parse(JSON.parse(await readFile('workloads/ao/gtao-wall-receiver.json', 'utf8')));
  const t0 = performance.now();
  const { dir, report } = await calibrate(runtime, manifest, runs, out);
  for (const line of calibrationLines(report, dir)) console.log(line);
  console.log(`${((performance.now() - t0) / 1000).toFixed(1)} s for ${runs} runs`);
}
