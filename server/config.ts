import { existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { type FaultPlan, parseFaultPlan } from './fault-injection.js';

/** The project root, whether running from source (tests) or from dist/. */
export const PROJECT_ROOT = (() => {
  const here = path.dirname(fileURLToPath(import.meta.url));
  return here.includes(`${path.sep}dist${path.sep}`) ? path.resolve(here, '..', '..') : path.resolve(here, '..');
})();

export const RENDERER_PAGE_DIR = path.join(PROJECT_ROOT, 'renderer-page');
/** three's package folder: in our own node_modules (a checkout, the GPU kit), else wherever npm hoisted it in a user's project. */
export const THREE_DIR = existsSync(path.join(PROJECT_ROOT, 'node_modules', 'three', 'package.json'))
  ? path.join(PROJECT_ROOT, 'node_modules', 'three')
  : path.resolve(path.dirname(createRequire(import.meta.url).resolve('three')), '..');

export interface ServiceConfig {
  port: number;
  host: string;
  dataDir: string;
  /** Where bundles are written and served from: a local folder, or a filesystem path shared by every worker host. */
  bundlesDir: string;
  /** Unset: the embedded SQLite queue in dataDir. `redis://...`: BullMQ on that Redis. */
  queueUrl: string | undefined;
  /** Namespace of this service's keys in Redis. */
  queuePrefix: string;
  /** False for an API tier that accepts, lists and serves but renders nothing (serve --no-worker). */
  worker: boolean;
  chromePath: string;
  /** Extra Chromium flags, e.g. the hardware-GPU set. */
  extraChromeFlags: string[];
  /** Drop SwiftShader selection so a real adapter is used. */
  hardwareGpu: boolean;
  /** SwiftShader's Vulkan ICD, for the dawn runtime on a software adapter (Debian chromium ships one). */
  swiftshaderIcd: string;
  pageCallTimeoutMs: number;
  /** Accept workloads that bring their own code (a module graph, as a .tar.gz): RENDER_EVIDENCE_ALLOW_MODULES=1. */
  allowModules: boolean;
  /** Bearer token for write routes (POST, DELETE); unset leaves them open. */
  token: string | undefined;
  /** Bearer token for read routes; unset leaves them open. The write token reads too. */
  readToken: string | undefined;
  /** Queued plus running jobs past which a POST is answered 429. */
  queueCap: number;
  /** Starts a job gets before an interruption (browser crash, expired lease) fails it. */
  maxAttempts: number;
  /** First retry delay after an interruption that was not the job's fault; doubles each retry. */
  retryBackoffMs: number;
  /** How long a running job's lease lasts without a heartbeat before it counts as stalled. */
  leaseMs: number;
  /** A fresh Chromium after this many jobs, so slow leaks in the browser cannot pile up. */
  browserRecycleJobs: number;
  /** Requests per minute per bearer token (or per client address without one); 0 turns it off. */
  rateLimitPerMinute: number;
  /** Event-loop delay past which the service answers 503; 0 turns the check off. */
  maxEventLoopDelayMs: number;
  /** Service RSS past which it answers 503 (Chromium is a separate process); 0 turns it off. */
  maxRssBytes: number;
  /** A request whose headers and body have not all arrived after this long is answered 408 and closed. */
  requestTimeoutMs: number;
  /** On SIGTERM, how long the running job may take to finish before it is requeued. */
  shutdownGraceMs: number;
  /** Test only: a fault to inject into page sessions (see fault-injection.ts). */
  testFault: FaultPlan | undefined;
}

export function configFromEnv(overrides: Partial<ServiceConfig> = {}): ServiceConfig {
  const env = process.env;
  const dataDir = overrides.dataDir ?? path.resolve(env.RENDER_EVIDENCE_DATA ?? 'data');
  const queueUrl = env.RENDER_EVIDENCE_QUEUE || undefined;
  if (queueUrl !== undefined && !/^rediss?:\/\//.test(queueUrl))
    throw new Error(
      `RENDER_EVIDENCE_QUEUE must be a redis:// or rediss:// URL (or unset for the embedded queue), got ${JSON.stringify(queueUrl)}`,
    );
  return {
    port: Number(env.PORT ?? 8080),
    host: env.HOST ?? '127.0.0.1',
    dataDir,
    bundlesDir: env.RENDER_EVIDENCE_BUNDLES ? path.resolve(env.RENDER_EVIDENCE_BUNDLES) : path.join(dataDir, 'bundles'),
    queueUrl,
    queuePrefix: env.RENDER_EVIDENCE_QUEUE_PREFIX || 'render-evidence',
    worker: true,
    chromePath: env.CHROME_PATH ?? '/usr/bin/chromium',
    extraChromeFlags: (env.RENDER_EVIDENCE_CHROME_FLAGS ?? '').split(/\s+/).filter(Boolean),
    hardwareGpu: env.RENDER_EVIDENCE_GPU === 'hardware',
    swiftshaderIcd: env.RENDER_EVIDENCE_SWIFTSHADER_ICD ?? '/usr/lib/chromium/vk_swiftshader_icd.json',
    pageCallTimeoutMs: intFromEnv('RENDER_EVIDENCE_PAGE_TIMEOUT_MS', 120_000, 1),
    allowModules: env.RENDER_EVIDENCE_ALLOW_MODULES === '1',
    token: env.RENDER_EVIDENCE_TOKEN || undefined,
    readToken: env.RENDER_EVIDENCE_READ_TOKEN || undefined,
    queueCap: intFromEnv('RENDER_EVIDENCE_QUEUE_CAP', 100, 1),
    maxAttempts: intFromEnv('RENDER_EVIDENCE_MAX_ATTEMPTS', 2, 1),
    leaseMs: intFromEnv('RENDER_EVIDENCE_LEASE_MS', 30_000, 100),
    retryBackoffMs: intFromEnv('RENDER_EVIDENCE_RETRY_BACKOFF_MS', 1000, 0),
    browserRecycleJobs: intFromEnv('RENDER_EVIDENCE_BROWSER_RECYCLE_JOBS', 50, 1),
    rateLimitPerMinute: intFromEnv('RENDER_EVIDENCE_RATE_LIMIT', 1200, 0),
    maxEventLoopDelayMs: intFromEnv('RENDER_EVIDENCE_MAX_EVENT_LOOP_DELAY_MS', 1000, 0),
    maxRssBytes: intFromEnv('RENDER_EVIDENCE_MAX_RSS_MB', 2048, 0) * 1024 * 1024,
    requestTimeoutMs: intFromEnv('RENDER_EVIDENCE_REQUEST_TIMEOUT_MS', 30_000, 100),
    shutdownGraceMs: intFromEnv('RENDER_EVIDENCE_SHUTDOWN_GRACE_MS', 60_000, 0),
    testFault: env.RENDER_EVIDENCE_TEST_FAULT ? parseFaultPlan(env.RENDER_EVIDENCE_TEST_FAULT, 'RENDER_EVIDENCE_TEST_FAULT') : undefined,
    ...overrides,
  };
}

/** A misspelt limit must stop the service with the variable's name, not run with NaN. */
function intFromEnv(name: string, fallback: number, min: number): number {
  const raw = process.env[name];
  if (raw === undefined || raw === '') return fallback;
  const n = Number(raw);
  if (!Number.isInteger(n) || n < min) throw new Error(`${name} must be an integer >= ${min}, got ${JSON.stringify(raw)}`);
  return n;
}
