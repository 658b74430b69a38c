import pino from 'pino';
import { buildApp } from '../http/app.js';
import { JobQueue, queueOptionsFrom } from '../queue/job-queue.js';
import { RenderRuntime, runtimeOptionsFrom } from '../run/render-runtime.js';
import { Store } from '../store/store.js';
import type { ServiceConfig } from '../config.js';

/** Start the HTTP service with the embedded store and one render worker; stop cleanly on a signal. */
export async function serveCommand(config: ServiceConfig): Promise<void> {
  const logger = pino({ level: process.env.LOG_LEVEL ?? 'info' });
  if (config.testFault) logger.warn({ fault: config.testFault }, 'RENDER_EVIDENCE_TEST_FAULT is set: faults will be injected into jobs (test only)');
  const store = new Store(config.dataDir);
  const runtime = new RenderRuntime(runtimeOptionsFrom(config));
  const queue = new JobQueue(store, runtime, logger, queueOptionsFrom(config));
  const app = await buildApp({ store, queue, runtime, logger, http: config });
  await app.listen({ host: config.host, port: config.port });
  queue.start();
  let closing = false;
  // Stop accepting, give the running job the grace period (then requeue it), close Chromium and the store.
  const shutdown = async (signal: string) => {
    if (closing) return;
    closing = true;
    logger.info({ signal, graceMs: config.shutdownGraceMs }, 'shutting down: no new requests, finishing the running job');
    const closed = app.close();
    await queue.stop(config.shutdownGraceMs);
    await closed;
    await runtime.close();
    store.close();
    logger.info('shut down');
  };
  process.once('SIGINT', () => void shutdown('SIGINT'));
  process.once('SIGTERM', () => void shutdown('SIGTERM'));
}
