import type { FastifyInstance } from 'fastify';
import type { Logger } from 'pino';
import type { ServiceConfig } from './config.js';
import { buildApp } from './http/app.js';
import type { JobQueue } from './queue/job-queue.js';
import { openQueue } from './queue/open-queue.js';
import { RenderRuntime, runtimeOptionsFrom } from './run/render-runtime.js';
import { Store } from './store/store.js';
import { probeCapabilities, renderProcessor } from './worker/render-processor.js';
import { WorkerLoop } from './worker/worker-loop.js';

export interface Service {
  app: FastifyInstance;
  store: Store;
  queue: JobQueue;
  runtime: RenderRuntime;
  /** This process's render worker; none for an API tier (serve --no-worker). */
  worker: WorkerLoop | undefined;
  /** Stop accepting, give the running job `graceMs` (then requeue it), close Chromium, the queue and the store. */
  close(graceMs?: number): Promise<void>;
}

/** The HTTP service: store (bundle index), queue, and unless turned off one render worker. */
export async function startService(config: ServiceConfig, logger: Logger): Promise<Service> {
  const store = new Store(config.dataDir, config.bundlesDir);
  const runtime = new RenderRuntime(runtimeOptionsFrom(config));
  const queue = openQueue(config, logger, store);
  const worker = config.worker ? new WorkerLoop(queue, renderProcessor(runtime, store.bundlesDir), () => probeCapabilities(runtime), logger) : undefined;
  const app = await buildApp({ store, queue, runtime, worker, logger, http: config });
  await app.listen({ host: config.host, port: config.port });
  await queue.start();
  worker?.start();
  return {
    app, store, queue, runtime, worker,
    async close(graceMs) {
      const closed = app.close();
      await worker?.stop(graceMs);
      await closed;
      await runtime.close();
      await queue.close();
      store.close();
    },
  };
}

/** A render worker alone (render-evidence worker): claims jobs, writes bundles to the shared bundle path. */
export async function startWorker(config: ServiceConfig, logger: Logger): Promise<{ worker: WorkerLoop; close(graceMs?: number): Promise<void> }> {
  // On SQLite the queue lives in the data folder, shared with the service on this host.
  const store = config.queueUrl ? undefined : new Store(config.dataDir, config.bundlesDir);
  const runtime = new RenderRuntime(runtimeOptionsFrom(config));
  const queue = openQueue(config, logger, store);
  const worker = new WorkerLoop(queue, renderProcessor(runtime, config.bundlesDir), () => probeCapabilities(runtime), logger);
  await queue.start();
  worker.start();
  return {
    worker,
    async close(graceMs) {
      await worker.stop(graceMs);
      await runtime.close();
      await queue.close();
      store?.close();
    },
  };
}
