import { mkdtemp } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import pino from 'pino';
import type { FastifyInstance } from 'fastify';
import { buildApp } from '../../server/http/app.js';
import { JobQueue, queueOptionsFrom } from '../../server/queue/job-queue.js';
import { RenderRuntime, runtimeOptionsFrom } from '../../server/run/render-runtime.js';
import { Store } from '../../server/store/store.js';
import { configFromEnv, type ServiceConfig } from '../../server/config.js';

export interface TestService {
  base: string;
  app: FastifyInstance;
  store: Store;
  queue: JobQueue;
  runtime: RenderRuntime;
  dataDir: string;
  /** Stop the service; the running job gets `graceMs` to finish (default: as long as it takes). */
  close(graceMs?: number): Promise<void>;
}

export interface ServiceOptions extends Partial<ServiceConfig> {
  /** False: the queue accepts jobs but runs none (API-only tests). */
  autostart?: boolean;
}

/** The real service on 127.0.0.1 with a fresh (or the given) data folder and real Chromium. */
export async function startService(opts: ServiceOptions = {}): Promise<TestService> {
  const { autostart = true, ...overrides } = opts;
  const dataDir = overrides.dataDir ?? (await mkdtemp(path.join(os.tmpdir(), 're-data-')));
  const config = configFromEnv({ hardwareGpu: false, extraChromeFlags: [], ...overrides, dataDir });
  const logger = pino({ level: 'warn' });
  const store = new Store(dataDir);
  const runtime = new RenderRuntime(runtimeOptionsFrom(config));
  const queue = new JobQueue(store, runtime, logger, queueOptionsFrom(config, autostart));
  const app = await buildApp({ store, queue, runtime, logger, http: config });
  await app.listen({ host: '127.0.0.1', port: 0 });
  const address = app.server.address();
  const port = typeof address === 'object' && address ? address.port : 0;
  queue.start();
  return {
    base: `http://127.0.0.1:${port}`,
    app,
    store,
    queue,
    runtime,
    dataDir,
    async close(graceMs) {
      await app.close();
      await queue.stop(graceMs);
      await runtime.close();
      store.close();
    },
  };
}

const FINISHED = new Set(['succeeded', 'failed', 'cancelled']);

/** Poll a job until it is finished (or the deadline passes). */
export async function waitForJob(base: string, location: string, timeoutMs = 120_000, headers: Record<string, string> = {}): Promise<Record<string, unknown>> {
  const deadline = Date.now() + timeoutMs;
  for (;;) {
    const job = (await (await fetch(`${base}${location}`, { headers })).json()) as Record<string, unknown>;
    if (FINISHED.has(job.state as string) || Date.now() > deadline) return job;
    await new Promise((r) => setTimeout(r, 200));
  }
}
