import { rm } from 'node:fs/promises';
import os from 'node:os';
import type { WorkerCapabilities } from '../../schemas/api.js';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { PageRendererInfo } from '../../schemas/page-protocol.js';
import { adapterLabel, classifyAdapter } from '../bundle/adapter-class.js';
import { adapterIdentityDocument } from '../bundle/build-bundle.js';
import { summarizeBundle } from '../bundle/bundle-summary.js';
import { digestOf } from '../bundle/digest.js';
import type { JobFailure } from '../queue/job-queue.js';
import { failureOf, leavesBrowserInDoubt } from '../run/failure.js';
import type { RenderRuntime } from '../run/render-runtime.js';
import { runWorkload } from '../run/run-workload.js';
import { JobNotOurs, type JobProcessor } from './worker-loop.js';

/** Renders a job's manifest in this worker's Chromium and writes the bundle into `bundlesDir` (local or shared). */
export function renderProcessor(runtime: RenderRuntime, bundlesDir: string): JobProcessor {
  return {
    async process(lease, { signal, workerId }) {
      const manifest = WorkloadManifest.parse(lease.manifest);
      const run = await runWorkload(
        runtime,
        manifest,
        bundlesDir,
        (fraction, message) => void lease.progress(fraction, message).catch(() => undefined),
        {
          signal,
          producer: { workerId, host: os.hostname(), lane: lease.job.lane },
          beforeWrite: async (bundleId) => {
            if (!(await lease.markWriting(bundleId)))
              throw new JobNotOurs('the job was cancelled or taken over while its bundle was built');
          },
        },
      );
      return { summary: summarizeBundle(run, manifest, lease.job.id, workerId), dir: run.dir };
    },
    async classify(err) {
      const storage = storageFailureOf(err);
      if (storage) return { failure: storage, retryable: false };
      const failure = failureOf(err);
      if (leavesBrowserInDoubt(failure.kind)) await runtime.restartBrowser();
      // A crashed browser is the machine's fault, not the manifest's: the job gets another start.
      return { failure, retryable: failure.kind === 'browser-gone' };
    },
    async discard(dir) {
      await rm(dir, { recursive: true, force: true });
    },
  };
}

/**
 * The bundle path could not take the bundle: a full disk (or quota) is the machine's state, not the
 * manifest's fault, and another start on the same path would fail the same way, so the job fails now
 * with the reason named (the partial bundle is already removed).
 */
function storageFailureOf(err: unknown): JobFailure | undefined {
  const code = (err as NodeJS.ErrnoException | undefined)?.code;
  if (code !== 'ENOSPC' && code !== 'EDQUOT') return undefined;
  const what = code === 'ENOSPC' ? 'no space left on the bundle path' : 'disk quota exceeded on the bundle path';
  return { kind: 'no-space', reason: `${what}: ${(err as Error).message}` };
}

/**
 * Ask this worker's browser what adapter it renders on: the capabilities jobs are routed by. The
 * page it asked stays open for the worker's first job.
 */
export async function probeCapabilities(runtime: RenderRuntime): Promise<WorkerCapabilities> {
  const { harness, driver } = await runtime.acquire('probe');
  const session = await driver.openSession(harness);
  let info: PageRendererInfo;
  try {
    info = await session.call('init', [], PageRendererInfo);
  } catch (err) {
    await session.close();
    throw err;
  }
  await runtime.keepAsSpare(session, driver);
  return {
    adapterClass: classifyAdapter(info),
    adapterIdentity: digestOf(adapterIdentityDocument(info)),
    adapter: adapterLabel(info),
    browser: driver.version,
    maxTextureDimension2D: info.limits.maxTextureDimension2D ?? 8192,
  };
}
