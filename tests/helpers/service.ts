import { mkdtemp } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import pino from 'pino';
import { configFromEnv, type ServiceConfig } from '../../server/config.js';
import { type Service, startService as startServiceProcess } from '../../server/service.js';

export interface TestService extends Service {
  base: string;
  dataDir: string;
}

/** The real service on 127.0.0.1 with a fresh (or the given) data folder and real Chromium; `worker: false` is an API tier. */
export async function startService(overrides: Partial<ServiceConfig> = {}): Promise<TestService> {
  const dataDir = overrides.dataDir ?? (await mkdtemp(path.join(os.tmpdir(), 're-data-')));
  const config = configFromEnv({
    hardwareGpu: false,
    extraChromeFlags: [],
    ...overrides,
    host: '127.0.0.1',
    port: 0,
    dataDir,
    bundlesDir: overrides.bundlesDir ?? path.join(dataDir, 'bundles'),
  });
  const service = await startServiceProcess(config, pino({ level: 'warn' }));
  return { ...service, base: service.url, dataDir };
}

const FINISHED = new Set(['succeeded', 'failed', 'cancelled']);

/** Poll a job until it is finished (or the deadline passes). */
export async function waitForJob(
  base: string,
  location: string,
  timeoutMs = 120_000,
  headers: Record<string, string> = {},
): Promise<Record<string, unknown>> {
  const deadline = Date.now() + timeoutMs;
  for (;;) {
    const job = (await (await fetch(`${base}${location}`, { headers })).json()) as Record<string, unknown>;
    if (FINISHED.has(job.state as string) || Date.now() > deadline) return job;
    // A status read is one SQLite or Redis lookup: polling often costs nothing and ends the wait sooner.
    await new Promise((r) => setTimeout(r, 50));
  }
}
