import path from 'node:path';
import pino from 'pino';
import { configFromEnv, type ServiceConfig } from '../config.js';
import { defineSubcommand, UsageError } from './subcommand.js';

// The service is loaded when a command starts it: help and the other subcommands need none of it.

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
  if (config.testFault)
    log.warn({ fault: config.testFault }, 'RENDER_EVIDENCE_TEST_FAULT is set: faults will be injected into jobs (test only)');
  const { startService } = await import('../service.js');
  const service = await startService(config, log);
  log.info({ url: service.url, queue: service.queue.backend, worker: service.worker?.id ?? null, bundles: config.bundlesDir }, 'serving');
  onSignal(log, config.shutdownGraceMs, (g) => service.close(g));
}

/** A render worker without HTTP: claims jobs from the configured queue and writes bundles to the bundle path. */
export async function workerCommand(config: ServiceConfig): Promise<void> {
  const log = logger();
  if (config.testFault)
    log.warn({ fault: config.testFault }, 'RENDER_EVIDENCE_TEST_FAULT is set: faults will be injected into jobs (test only)');
  const { startWorker } = await import('../service.js');
  const { worker, close } = await startWorker(config, log);
  log.info({ worker: worker.id, queue: config.queueUrl ? 'redis' : 'sqlite', bundles: config.bundlesDir }, 'worker started');
  onSignal(log, config.shutdownGraceMs, close);
}

const DATA = {
  type: 'string',
  value: '<dir>',
  description: 'the data folder: SQLite store and queue, bundles under bundles/ (default ./data, or RENDER_EVIDENCE_DATA)',
} as const;
const HARDWARE_GPU = {
  type: 'boolean',
  description: 'use the real GPU adapter instead of SwiftShader (or RENDER_EVIDENCE_GPU=hardware)',
} as const;
const QUEUE_NOTE = [
  'queue: RENDER_EVIDENCE_QUEUE=redis://host:6379 puts jobs on BullMQ (API tier and workers on many hosts);',
  '       unset, the embedded SQLite queue in --data. RENDER_EVIDENCE_BUNDLES: the bundle path workers share.',
];

export const serveSubcommand = defineSubcommand({
  name: 'serve',
  summary: 'the HTTP service: workload API, bundle index and dashboard, with one render worker unless --no-worker',
  flags: {
    port: { type: 'string', value: '<port>', description: 'TCP port, 0 for any free one (default 8080, or PORT)' },
    host: { type: 'string', value: '<address>', description: 'address to listen on (default 127.0.0.1, or HOST)' },
    data: DATA,
    'no-worker': { type: 'boolean', description: 'an API tier that renders nothing; workers run elsewhere' },
    'hardware-gpu': HARDWARE_GPU,
  },
  notes: [
    ...QUEUE_NOTE,
    'RENDER_EVIDENCE_TOKEN: the bearer token writes (POST, DELETE) need; RENDER_EVIDENCE_READ_TOKEN: the one reads need.',
  ],
  async run({ flags }) {
    const port = flags.port === undefined ? undefined : Number(flags.port);
    if (port !== undefined && (!Number.isInteger(port) || port < 0 || port > 65535))
      throw new UsageError(`serve: --port must be an integer 0-65535, got ${flags.port}`);
    await serveCommand(
      configFromEnv({
        ...(port !== undefined ? { port } : {}),
        ...(flags.host ? { host: flags.host } : {}),
        ...(flags.data ? { dataDir: path.resolve(flags.data) } : {}),
        ...(flags['hardware-gpu'] ? { hardwareGpu: true } : {}),
        ...(flags['no-worker'] ? { worker: false } : {}),
      }),
    );
    return 0;
  },
});

export const workerSubcommand = defineSubcommand({
  name: 'worker',
  summary: 'a render worker without HTTP: takes jobs from the queue and writes bundles to the bundle path',
  flags: { data: DATA, 'hardware-gpu': HARDWARE_GPU },
  notes: QUEUE_NOTE,
  async run({ flags }) {
    await workerCommand(
      configFromEnv({
        ...(flags.data ? { dataDir: path.resolve(flags.data) } : {}),
        ...(flags['hardware-gpu'] ? { hardwareGpu: true } : {}),
      }),
    );
    return 0;
  },
});
