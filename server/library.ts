/**
 * The package's library entry (`import { runManifest, readBundle } from 'render-evidence'`): run a
 * workload manifest the way `render-evidence run` does, and read a bundle back with its integrity.
 */
import { WorkloadManifest } from '../schemas/manifest.js';
import { configFromEnv, type ServiceConfig } from './config.js';
import type { RunResult } from './measurement.js';
import { RenderRuntime, runtimeOptionsFrom } from './run/render-runtime.js';
import { runWorkload } from './run/run-workload.js';

export { EvidenceManifest } from '../schemas/evidence-manifest.js';
export { WorkloadManifest } from '../schemas/manifest.js';
export { RunResults } from '../schemas/run-results.js';
export { type BundleContents, readBundle } from './bundle/read-bundle.js';
export { type Verification, verifyBundle } from './bundle/verify-bundle.js';
export { configFromEnv, type ServiceConfig } from './config.js';
export type { RunResult } from './measurement.js';
export { RenderRuntime, runtimeOptionsFrom } from './run/render-runtime.js';
export { runWorkload } from './run/run-workload.js';

/**
 * Validate `manifest` and measure it in a Chromium of its own, writing the bundle under `outDir`.
 * Throws a ZodError naming the field for an invalid manifest. For many workloads, share one
 * RenderRuntime and call runWorkload instead.
 */
export async function runManifest(manifest: unknown, outDir: string, config: Partial<ServiceConfig> = {}): Promise<RunResult> {
  const parsed = WorkloadManifest.parse(manifest);
  const runtime = new RenderRuntime(runtimeOptionsFrom(configFromEnv(config)));
  try {
    return await runWorkload(runtime, parsed, outDir, undefined, { jobMayFollow: false });
  } finally {
    await runtime.close();
  }
}
