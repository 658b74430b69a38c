import type { WorkloadManifest } from '../../schemas/manifest.js';
import type { Measurement } from '../../server/measurement.js';
import { PhaseClock } from '../../server/run/job-phases.js';
import { measure } from '../../server/run/measure.js';
import type { RenderRuntime } from '../../server/run/render-runtime.js';

/**
 * Measure a manifest as the service runs a job: on the page the last render left warm when it drew
 * the same graph kind (its renderer and the pipelines both graphs share are reused), else a fresh one.
 */
export async function measureOnWarmPage(runtime: RenderRuntime, manifest: WorkloadManifest): Promise<Measurement> {
  const { harness, driver } = await runtime.acquire();
  const { session } = await runtime.page(driver, harness, manifest.graph.kind);
  let succeeded = false;
  try {
    const measurement = await measure(session, harness, manifest, () => undefined, new PhaseClock());
    succeeded = true;
    return measurement;
  } finally {
    await runtime.release(session, manifest.graph.kind, driver, succeeded);
  }
}
