import { mkdtemp } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import pino from 'pino';
import type { FastifyInstance } from 'fastify';
import { buildApp } from '../../server/http/app.js';
import { JobQueue } from '../../server/queue/job-queue.js';
import { RenderRuntime } from '../../server/run/render-runtime.js';
import { Store } from '../../server/store/store.js';
import { configFromEnv } from '../../server/config.js';

export interface TestService {
  base: string;
  app: FastifyInstance;
  store: Store;
  queue: JobQueue;
  runtime: RenderRuntime;
  dataDir: string;
  close(): Promise<void>;
}

/** The real service on 127.0.0.1 with a fresh data folder and real Chromium. */
export async function startService(opts: { token?: string } = {}): Promise<TestService> {
  const dataDir = await mkdtemp(path.join(os.tmpdir(), 're-data-'));
  const config = configFromEnv({ dataDir });
  const logger = pino({ level: 'warn' });
  const store = new Store(dataDir);
  const runtime = new RenderRuntime({ chromePath: config.chromePath, hardwareGpu: false, extraFlags: [], pageCallTimeoutMs: config.pageCallTimeoutMs });
  const queue = new JobQueue(store, runtime, logger);
  const app = await buildApp({ store, queue, runtime, logger, ...(opts.token ? { token: opts.token } : {}) });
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
    async close() {
      await app.close();
      await queue.stop();
      await runtime.close();
      store.close();
    },
  };
}

/** Poll a job until it is finished (or the deadline passes). */
export async function waitForJob(base: string, location: string, timeoutMs = 120_000): Promise<Record<string, unknown>> {
  const deadline = Date.now() + timeoutMs;
  for (;;) {
    const job = (await (await fetch(`${base}${location}`)).json()) as Record<string, unknown>;
    if (job.state === 'succeeded' || job.state === 'failed' || Date.now() > deadline) return job;
    await new Promise((r) => setTimeout(r, 200));
  }
}
