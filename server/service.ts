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
  /** Where it listens, e.g. http://127.0.0.1:8080 (the port the OS gave when asked for 0). */
  url: string;
  store: Store;
  queue: JobQueue;
  runtime: RenderRuntime;
  /** This process's render worker; none for an API tier (serve --no-worker). */
  worker: WorkerLoop | undefined;
  /** Stop accepting, give the running job `graceMs` (then requeue it), close Chromium, the queue and the store. */
  close(graceMs?: number): Promise<void>;
}

/** A render worker in this process: its own Chromium, bundles written into `bundlesDir`. */
function renderWorker(queue: JobQueue, runtime: RenderRuntime, bundlesDir: string, logger: Logger): WorkerLoop {
  return new WorkerLoop(queue, renderProcessor(runtime, bundlesDir), () => probeCapabilities(runtime), logger);
}

/** The HTTP service: store (bundle index), queue, and unless turned off one render worker. */
export async function startService(config: ServiceConfig, logger: Logger): Promise<Service> {
  const store = new Store(config.dataDir, config.bundlesDir);
  const runtime = new RenderRuntime(runtimeOptionsFrom(config));
  const queue = await openQueue(config, logger, store);
  const worker = config.worker ? renderWorker(queue, runtime, store.index.bundlesDir, logger) : undefined;
  const app = await buildApp({ index: store.index, queue, runtime, worker, logger, http: config });
  const url = await app.listen({ host: config.host, port: config.port });
  await queue.start();
  worker?.start();
  return {
    app,
    url,
    store,
    queue,
    runtime,
    worker,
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
export async function startWorker(
  config: ServiceConfig,
  logger: Logger,
): Promise<{ worker: WorkerLoop; close(graceMs?: number): Promise<void> }> {
  // On SQLite the queue lives in the data folder, shared with the service on this host.
  const store = config.queueUrl ? undefined : new Store(config.dataDir, config.bundlesDir);
  const runtime = new RenderRuntime(runtimeOptionsFrom(config));
  const queue = await openQueue(config, logger, store);
  const worker = renderWorker(queue, runtime, config.bundlesDir, logger);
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
