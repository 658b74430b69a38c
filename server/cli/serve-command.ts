import pino from 'pino';
import { buildApp } from '../http/app.js';
import { JobQueue } from '../queue/job-queue.js';
import { RenderRuntime } from '../run/render-runtime.js';
import { Store } from '../store/store.js';
import type { ServiceConfig } from '../config.js';

/** Start the HTTP service with the embedded store and one render worker; stop cleanly on a signal. */
export async function serveCommand(config: ServiceConfig): Promise<void> {
  const logger = pino({ level: process.env.LOG_LEVEL ?? 'info' });
  const store = new Store(config.dataDir);
  const runtime = new RenderRuntime({ chromePath: config.chromePath, hardwareGpu: config.hardwareGpu, extraFlags: config.extraChromeFlags, pageCallTimeoutMs: config.pageCallTimeoutMs });
  const queue = new JobQueue(store, runtime, logger);
  const app = await buildApp({ store, queue, runtime, logger, ...(config.token ? { token: config.token } : {}) });
  await app.listen({ host: config.host, port: config.port });
  queue.start();
  let closing = false;
  const shutdown = async (signal: string) => {
    if (closing) return;
    closing = true;
    logger.info({ signal }, 'shutting down: finishing the running job');
    await app.close();
    await queue.stop();
    await runtime.close();
    store.close();
  };
  process.once('SIGINT', () => void shutdown('SIGINT'));
  process.once('SIGTERM', () => void shutdown('SIGTERM'));
}
