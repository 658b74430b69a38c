import pino from 'pino';
import type { ServiceConfig } from '../config.js';
import { startService, startWorker } from '../service.js';

function logger() {
  return pino({ level: process.env.LOG_LEVEL ?? 'info' });
}

/** Stop cleanly on SIGINT or SIGTERM: the running job gets the grace period, then goes back to the queue. */
function onSignal(log: pino.Logger, graceMs: number, close: (graceMs: number) => Promise<void>): void {
  let closing = false;
  const shutdown = async (signal: string) => {
    if (closing) return;
    closing = true;
    log.info({ signal, graceMs }, 'shutting down: no new work, finishing the running job');
    await close(graceMs);
    log.info('shut down');
  };
  process.once('SIGINT', () => void shutdown('SIGINT'));
  process.once('SIGTERM', () => void shutdown('SIGTERM'));
}

/** The HTTP service: the embedded store and queue (or BullMQ), and one render worker unless --no-worker. */
export async function serveCommand(config: ServiceConfig): Promise<void> {
  const log = logger();
  if (config.testFault) log.warn({ fault: config.testFault }, 'RENDER_EVIDENCE_TEST_FAULT is set: faults will be injected into jobs (test only)');
  const service = await startService(config, log);
  log.info({ url: service.url, queue: service.queue.backend, worker: service.worker?.id ?? null, bundles: config.bundlesDir }, 'serving');
  onSignal(log, config.shutdownGraceMs, (g) => service.close(g));
}

/** A render worker without HTTP: claims jobs from the configured queue and writes bundles to the bundle path. */
export async function workerCommand(config: ServiceConfig): Promise<void> {
  const log = logger();
  if (config.testFault) log.warn({ fault: config.testFault }, 'RENDER_EVIDENCE_TEST_FAULT is set: faults will be injected into jobs (test only)');
  const { worker, close } = await startWorker(config, log);
  log.info({ worker: worker.id, queue: config.queueUrl ? 'redis' : 'sqlite', bundles: config.bundlesDir }, 'worker started');
  onSignal(log, config.shutdownGraceMs, close);
}
