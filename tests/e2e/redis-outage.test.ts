import { randomUUID } from 'node:crypto';
import { mkdtemp } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { JobStatus } from '../../schemas/api.js';
import { cheapAuroraJob, longSamplingJob, postJson } from '../helpers/cheap-workload.js';
import { expectConsistent } from '../helpers/consistency.js';
import { type RedisServer, startRedis } from '../helpers/redis-server.js';
import { startService, type TestService } from '../helpers/service.js';
import { spawnWorker, type WorkerProcess } from '../helpers/worker-process.js';

/**
 * Redis dies mid-run (SIGKILL, append-only file fsynced on every write) and stays away for longer
 * than a job's lease, then comes back on the same port. The API tier and the worker process are
 * never restarted.
 */
const LEASE_MS = 2000;

let redis: RedisServer;
let api: TestService;
let worker: WorkerProcess;
let shared: string;

beforeAll(async () => {
  redis = await startRedis();
  shared = await mkdtemp(path.join(os.tmpdir(), 're-outage-bundles-'));
  const prefix = `re-outage-${randomUUID().slice(0, 8)}`;
  api = await startService({
    queueUrl: redis.url,
    queuePrefix: prefix,
    worker: false,
    bundlesDir: shared,
    leaseMs: LEASE_MS,
    rateLimitPerMinute: 0,
    maxEventLoopDelayMs: 0,
    maxAttempts: 5,
  });
  worker = spawnWorker({
    RENDER_EVIDENCE_QUEUE: redis.url,
    RENDER_EVIDENCE_QUEUE_PREFIX: prefix,
    RENDER_EVIDENCE_BUNDLES: shared,
    RENDER_EVIDENCE_LEASE_MS: String(LEASE_MS),
    RENDER_EVIDENCE_MAX_ATTEMPTS: '5',
  });
});

afterAll(async () => {
  await worker?.stop();
  await api?.close();
  await redis?.stop();
});

const get = async <T>(url: string): Promise<T> => (await (await fetch(`${api.base}${url}`)).json()) as T;

async function until<T>(what: string, probe: () => Promise<T | undefined | false>, ms = 90_000): Promise<T> {
  for (const deadline = Date.now() + ms; Date.now() < deadline; await new Promise((r) => setTimeout(r, 100))) {
    const v = await probe().catch(() => undefined);
    if (v) return v;
  }
  throw new Error(`timed out waiting for ${what}\n${worker.log().slice(-3000)}`);
}

describe('Redis killed mid-run and unreachable for a while (real redis-server, real worker process)', () => {
  it('keeps every job, answers 503 with Retry-After meanwhile, and the same worker finishes the jobs once Redis is back', async () => {
    const accepted: string[] = [];
    const submit = async (body: unknown) => {
      const res = await postJson(api.base, body);
      expect(res.status).toBe(202);
      accepted.push(((await res.json()) as { jobId: string }).jobId);
    };
    await submit({ ...cheapAuroraJob(), seed: 1 });
    await submit({ ...longSamplingJob(), seed: 2 });
    await submit({ ...cheapAuroraJob(), seed: 3 });
    const [first, long] = accepted as [string, string];
    const done = await until('the first job to succeed', async () => {
      const j = await get<JobStatus>(`/v1/jobs/${first}`);
      return j.state === 'succeeded' && j;
    });
    // The API tier indexes a completed job's bundle from BullMQ's completion event, a moment after the job reads succeeded.
    await until('the first bundle to be indexed', async () => (await fetch(`${api.base}/v1/bundles/${done.bundleId}`)).status === 200);
    await until('the long job to sample', async () => (await get<JobStatus>(`/v1/jobs/${long}`)).message?.startsWith('sampling'));

    await redis.kill();
    const refused = await postJson(api.base, { ...cheapAuroraJob(), seed: 4 });
    expect(refused.status).toBe(503);
    expect(Number(refused.headers.get('retry-after'))).toBeGreaterThan(0);
    const read = await fetch(`${api.base}/v1/jobs/${first}`);
    expect(read.status).toBe(503);
    expect(read.headers.get('retry-after')).toBeTruthy();
    // Reads that need no queue keep working: the bundle index and the bundles themselves.
    expect((await fetch(`${api.base}/v1/bundles/${done.bundleId}`)).status).toBe(200);
    // Away for longer than a lease: the running job's lock lapses meanwhile.
    await new Promise((r) => setTimeout(r, 2 * LEASE_MS));

    await redis.restart();
    // What was accepted before the kill is all still there, finished work unchanged.
    const again = await until('the API to reach Redis again', async () => {
      const res = await fetch(`${api.base}/v1/jobs/${first}`);
      return res.status === 200 && ((await res.json()) as JobStatus);
    });
    expect(again).toMatchObject({ state: 'succeeded', bundleId: done.bundleId });
    for (const id of accepted) expect((await fetch(`${api.base}/v1/jobs/${id}`)).status).toBe(200);
    await submit({ ...cheapAuroraJob(), seed: 5 });
    await expectConsistent(api.base, shared, accepted, 120_000);
    // Resumed on its own: the worker process was never restarted.
    expect(worker.child.exitCode).toBeNull();
    expect(worker.child.signalCode).toBeNull();
  }, 240_000);
});
