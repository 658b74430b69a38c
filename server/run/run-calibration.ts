// Apart from calibration.ts, so that reading and summarising a calibration (verify) loads none of the run stack.
import type { AdapterClass } from '../../schemas/bundle-files.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import { type AaRun, aaManifest, readAaRun } from './calibration.js';
import type { Progress } from './measure.js';
import type { RenderRuntime } from './render-runtime.js';
import { runWorkload } from './run-workload.js';

/** Run the A/A manifest `runs` times on one runtime (one browser, one adapter), each a bundle under outDir. */
export async function runCalibration(
  runtime: RenderRuntime,
  manifest: WorkloadManifest,
  runs: number,
  outDir: string,
  progress: (run: number, message: string) => void = () => undefined,
): Promise<{ runs: AaRun[]; adapter: string; adapterClass: AdapterClass }> {
  const out: AaRun[] = [];
  let adapter = '';
  let adapterClass: AdapterClass = 'unknown';
  for (let i = 0; i < runs; i++) {
    const onProgress: Progress = (f, message) => progress(i, `${Math.round(f * 100)}% ${message}`);
    // Every run draws the same graph kind: the next one reuses this page, so none is opened ahead.
    const result = await runWorkload(runtime, aaManifest(manifest, i), outDir, onProgress, { jobMayFollow: false });
    adapter = result.adapter;
    adapterClass = result.envelope.captureSessions[0]?.adapterClass ?? 'unknown';
    out.push(await readAaRun(result.dir));
  }
  return { runs: out, adapter, adapterClass };
}
