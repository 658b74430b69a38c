import { randomUUID } from 'node:crypto';
import { mkdtemp } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import pino from 'pino';
import { afterAll, afterEach, beforeAll, describe, expect, it } from 'vitest';
import type { BundleSummary, WorkerInfo } from '../../schemas/api.js';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { BullmqQueue } from '../../server/queue/bullmq-queue.js';
import type { JobLease, JobQueue, QueueOptions } from '../../server/queue/job-queue.js';
import { SqliteQueue } from '../../server/queue/sqlite-queue.js';
import { Store } from '../../server/store/store.js';
import { cheapAuroraJob } from '../helpers/cheap-workload.js';
import { type RedisServer, startRedis } from '../helpers/redis-server.js';
import { startService } from '../helpers/service.js';

/**
 * The same queue guarantees on both backends, against the real SQLite file and a real Redis:
 * persisted before acknowledged, idempotency keys, caps, lanes, stalled-job recovery, bounded
 * retries with backoff, cancellation, the worker registry. No browser: leases are driven directly.
 */
const SOFTWARE = [`adapter-${'b'.repeat(64)}`, 'class-software', 'any'];
const HARDWARE = [`adapter-${'c'.repeat(64)}`, 'class-hardware', 'any'];
const OPTIONS: QueueOptions = { queueCap: 5, maxAttempts: 2, leaseMs: 600, retryBackoffMs: 400 };
const log = pino({ level: 'silent' });
const manifest = (over: Record<string, unknown> = {}) => WorkloadManifest.parse({ ...cheapAuroraJob(), ...over });
const summary = (jobId: string): BundleSummary => ({
  id: `b-${jobId}`,
  workloadId: 'aurora-slab',
  skill: 'threejs-procedural-vfx',
  title: 't',
  createdAt: new Date().toISOString(),
  adapterClass: 'software',
  adapter: 'a',
  claimVerdicts: {} as BundleSummary['claimVerdicts'],
  gates: { passed: 0, failed: 0, insufficient: 0 },
  gatePoints: [],
  baseline: false,
  jobId,
  workerId: 'w',
});
const sleep = (ms: number) => new Promise((r) => setTimeout(r, ms));

/** Claim until a job comes (a stalled one needs the checker to run first), or give up. */
async function claimWithin(q: JobQueue, worker: string, lanes: string[], ms: number): Promise<JobLease | undefined> {
  for (const deadline = Date.now() + ms; Date.now() < deadline; await sleep(50)) {
    const lease = await q.claim(worker, lanes);
    if (lease) return lease;
  }
  return undefined;
}

let redis: RedisServer;
beforeAll(async () => {
  redis = await startRedis();
});
afterAll(async () => {
  await redis.stop();
});

interface Backend {
  /** A queue instance; instances from one `place` share the same jobs, as processes on one deployment do. */
  open(place: string, options?: QueueOptions): JobQueue;
  place(): Promise<string>;
}

const opened: { close(): Promise<void> | void }[] = [];
afterEach(async () => {
  for (const o of opened.splice(0).reverse()) await o.close();
});

const backends: [string, Backend][] = [
  [
    'sqlite',
    {
      place: () => mkdtemp(path.join(os.tmpdir(), 're-queue-')),
      open(dir, options = OPTIONS) {
        const store = new Store(dir);
        const q = new SqliteQueue(store.jobs, log, options);
        opened.push(store, q);
        return q;
      },
    },
  ],
  [
    'redis',
    {
      place: async () => `re-test-${randomUUID().slice(0, 8)}`,
      open(prefix, options = OPTIONS) {
        const q = new BullmqQueue(redis.url, prefix, log, options);
        opened.push(q);
        return q;
      },
    },
  ],
];

describe.each(backends)('the %s queue backend', (_name, backend) => {
  it('persists a job before submit resolves: another instance sees it queued', async () => {
    const place = await backend.place();
    const a = backend.open(place);
    const r = await a.submit(manifest());
    expect(r.outcome).toBe('created');
    const id = r.outcome === 'created' ? r.job.id : '';
    const b = backend.open(place);
    expect(await b.job(id)).toMatchObject({ id, state: 'queued', attempts: 0, lane: 'any', workloadId: 'aurora-slab' });
    expect((await b.jobs()).map((j) => j.id)).toEqual([id]);
    expect(await b.counts()).toEqual({ queued: 1, running: 0 });
  });

  it('answers a repeated Idempotency-Key with the first job, and a key reused for another body as a conflict', async () => {
    const q = backend.open(await backend.place());
    const first = await q.submit(manifest(), 'key-1');
    const again = await q.submit(manifest(), 'key-1');
    const other = await q.submit(manifest({ seed: 99 }), 'key-1');
    expect(first.outcome).toBe('created');
    expect(again).toMatchObject({ outcome: 'replayed', job: { id: first.outcome === 'created' ? first.job.id : '' } });
    expect(other.outcome).toBe('key-conflict');
    expect(await q.jobs()).toHaveLength(1);
  });

  it('refuses past the cap of queued plus running jobs', async () => {
    const q = backend.open(await backend.place(), { ...OPTIONS, queueCap: 2 });
    expect((await q.submit(manifest())).outcome).toBe('created');
    expect((await q.submit(manifest())).outcome).toBe('created');
    expect(await q.submit(manifest())).toEqual({ outcome: 'full', depth: 2 });
  });

  it('holds the cap and the idempotency key across two instances submitting at once', async () => {
    const place = await backend.place();
    const [a, b] = [backend.open(place, { ...OPTIONS, queueCap: 5 }), backend.open(place, { ...OPTIONS, queueCap: 5 })];
    const outcomes = await Promise.all(Array.from({ length: 16 }, (_, i) => (i % 2 ? a : b).submit(manifest({ seed: i }))));
    expect(outcomes.filter((o) => o.outcome === 'created')).toHaveLength(5);
    expect(outcomes.filter((o) => o.outcome === 'full')).toHaveLength(11);
    const place2 = await backend.place();
    const [c, d] = [backend.open(place2), backend.open(place2)];
    const same = await Promise.all(Array.from({ length: 6 }, (_, i) => (i % 2 ? c : d).submit(manifest(), 'shared-key')));
    expect(same.filter((o) => o.outcome === 'created')).toHaveLength(1);
    expect(new Set(same.map((o) => (o.outcome === 'full' ? '' : o.job.id))).size).toBe(1);
    expect(await c.jobs()).toHaveLength(1);
  });

  it('gives a job that requires a hardware adapter only to a worker serving that lane', async () => {
    const q = backend.open(await backend.place());
    const hw = await q.submit(manifest({ requires: { adapterClass: 'hardware' } }));
    expect(hw.outcome === 'created' && hw.job.lane).toBe('class-hardware');
    expect(await q.claim('software-worker', SOFTWARE)).toBeUndefined();
    const lease = await q.claim('hardware-worker', HARDWARE);
    expect(lease?.job).toMatchObject({ lane: 'class-hardware', state: 'running', attempts: 1 });
  });

  it("recovers a dead worker's job once its lease lapses (stalled), and counts the start", async () => {
    const place = await backend.place();
    const dead = backend.open(place);
    const { job } = (await dead.submit(manifest())) as { job: { id: string } };
    const lease = await dead.claim('dead-worker', SOFTWARE);
    expect(lease?.job.id).toBe(job.id);
    // The process dies: no renewals, no release.
    await opened.splice(opened.indexOf(dead), 1)[0]!.close();
    const live = backend.open(place);
    await live.start();
    const again = await claimWithin(live, 'live-worker', SOFTWARE, 8000);
    expect(again?.job).toMatchObject({ id: job.id, attempts: 2 });
    expect(await again!.succeed(summary(job.id))).toBe(true);
    expect(await live.job(job.id)).toMatchObject({ state: 'succeeded', attempts: 2, bundleId: `b-${job.id}` });
  });

  it('fails a job whose workers died on each of its maxAttempts starts, as stalled', async () => {
    const place = await backend.place();
    const { job } = (await backend.open(place).submit(manifest())) as { job: { id: string } };
    for (let start = 1; start <= OPTIONS.maxAttempts; start++) {
      const q = backend.open(place);
      await q.start();
      expect((await claimWithin(q, `dies-${start}`, SOFTWARE, 8000))?.job).toMatchObject({ id: job.id, attempts: start });
      await opened.splice(opened.indexOf(q), 1)[0]!.close();
    }
    const last = backend.open(place);
    await last.start();
    for (const deadline = Date.now() + 8000; Date.now() < deadline && (await last.job(job.id))?.state !== 'failed'; ) {
      await last.claim('survivor', SOFTWARE);
      await sleep(100);
    }
    const failed = await last.job(job.id);
    expect(failed).toMatchObject({ state: 'failed', errorKind: 'stalled' });
    // BullMQ counts the fetch that finds the job over its stall limit as a start too.
    expect(failed!.attempts).toBeGreaterThanOrEqual(OPTIONS.maxAttempts);
  });

  it('keeps a job whose worker renews its lease', async () => {
    const place = await backend.place();
    // Renewed every third of a lease, the job survives a stall of this process of up to 2/3 of one
    // (1 s here: a synchronous SQLite commit waits on fsync, which a loaded machine can stretch).
    const leaseMs = 1500;
    const q = backend.open(place, { ...OPTIONS, leaseMs });
    await q.start();
    const { job } = (await q.submit(manifest())) as { job: { id: string } };
    const lease = (await q.claim('w1', SOFTWARE))!;
    // Six renewals: two leases, so the first one's expiry has passed.
    for (let i = 0; i < 6; i++) {
      await sleep(leaseMs / 3);
      expect(await lease.renew()).toBe(true);
    }
    expect((await q.job(job.id))?.state).toBe('running');
    expect(await claimWithin(q, 'w2', SOFTWARE, 300)).toBeUndefined();
  });

  it('retries an interrupted job after a backoff, at most maxAttempts starts, then fails it with the reason', async () => {
    const q = backend.open(await backend.place());
    const { job } = (await q.submit(manifest())) as { job: { id: string } };
    const first = (await q.claim('w', SOFTWARE))!;
    expect(await first.fail({ kind: 'browser-gone', reason: 'Chromium exited' }, true)).toBe('requeued');
    expect(await q.job(job.id)).toMatchObject({ state: 'queued', attempts: 1 });
    // Backoff: not claimable at once, claimable after the delay.
    expect(await q.claim('w', SOFTWARE)).toBeUndefined();
    const second = await claimWithin(q, 'w', SOFTWARE, 3000);
    expect(second?.job).toMatchObject({ id: job.id, attempts: 2 });
    expect(await second!.fail({ kind: 'browser-gone', reason: 'Chromium exited again' }, true)).toBe('failed');
    expect(await q.job(job.id)).toMatchObject({
      state: 'failed',
      errorKind: 'browser-gone',
      error: expect.stringContaining('Chromium exited again') as string,
    });
  });

  it('fails a job at once when the failure is the manifest’s own', async () => {
    const q = backend.open(await backend.place());
    const { job } = (await q.submit(manifest())) as { job: { id: string } };
    const lease = (await q.claim('w', SOFTWARE))!;
    expect(await lease.fail({ kind: 'invalid-manifest', reason: 'resolution: too large' }, false)).toBe('failed');
    expect(await q.job(job.id)).toMatchObject({
      state: 'failed',
      attempts: 1,
      errorKind: 'invalid-manifest',
      error: 'resolution: too large',
    });
  });

  it('cancels a queued job (never claimed) and a running one (its lease and commit are refused)', async () => {
    const q = backend.open(await backend.place());
    const queued = (await q.submit(manifest())) as { job: { id: string } };
    expect(await q.cancel(queued.job.id)).toMatchObject({ outcome: 'cancelled', was: 'queued', job: { state: 'cancelled' } });
    expect(await q.claim('w', SOFTWARE)).toBeUndefined();
    const running = (await q.submit(manifest())) as { job: { id: string } };
    const lease = (await q.claim('w', SOFTWARE))!;
    expect(await q.cancel(running.job.id)).toMatchObject({ outcome: 'cancelled', was: 'running' });
    expect(await lease.renew()).toBe(false);
    expect(await lease.markWriting('b-x')).toBe(false);
    expect(await lease.succeed(summary(running.job.id))).toBe(false);
    expect(await q.job(running.job.id)).toMatchObject({ state: 'cancelled', bundleId: null });
    expect((await q.cancel(running.job.id)).outcome).toBe('finished');
    expect((await q.cancel(randomUUID())).outcome).toBe('missing');
    // The worker settles its stopped job; it stays cancelled and stops counting as running.
    await lease.fail({ kind: 'cancelled', reason: 'stopped: cancelled' }, false);
    expect(await q.job(running.job.id)).toMatchObject({ state: 'cancelled' });
    expect(await q.counts()).toEqual({ queued: 0, running: 0 });
  });

  it('gives a released job (graceful drain) back to the queue for another worker', async () => {
    const q = backend.open(await backend.place());
    const { job } = (await q.submit(manifest())) as { job: { id: string } };
    await (await q.claim('draining', SOFTWARE))!.release();
    expect((await q.job(job.id))?.state).toBe('queued');
    expect((await claimWithin(q, 'other', SOFTWARE, 2000))?.job.id).toBe(job.id);
  });

  it('lists workers while their heartbeats are current and drops them when they stop', async () => {
    const q = backend.open(await backend.place());
    const now = new Date().toISOString();
    const info: WorkerInfo = {
      id: 'w-1',
      host: 'h',
      pid: 1,
      state: 'idle',
      lanes: SOFTWARE,
      currentJob: null,
      jobsDone: 0,
      jobsFailed: 0,
      startedAt: now,
      heartbeatAt: now,
      capabilities: {
        adapterClass: 'software',
        adapterIdentity: `sha256:${'b'.repeat(64)}`,
        adapter: 'SwiftShader',
        browser: 'test',
        maxTextureDimension2D: 8192,
      },
    };
    await q.heartbeatWorker(info, 300);
    expect((await q.workers()).map((w) => w.id)).toEqual(['w-1']);
    await sleep(400);
    expect(await q.workers()).toEqual([]);
    await q.heartbeatWorker(info, 10_000);
    await q.removeWorker('w-1');
    expect(await q.workers()).toEqual([]);
  });
});

describe('an API tier whose Redis goes away', () => {
  it('answers 503 with Retry-After instead of hanging, and /healthz reports the queue unreachable', async () => {
    const own = await startRedis();
    const api = await startService({ queueUrl: own.url, queuePrefix: `re-test-${randomUUID().slice(0, 8)}`, worker: false });
    try {
      expect(
        (
          await fetch(`${api.base}/v1/workloads`, {
            method: 'POST',
            body: JSON.stringify(cheapAuroraJob()),
            headers: { 'content-type': 'application/json' },
          })
        ).status,
      ).toBe(202);
      await own.stop();
      const res = await fetch(`${api.base}/v1/workloads`, {
        method: 'POST',
        body: JSON.stringify(cheapAuroraJob()),
        headers: { 'content-type': 'application/json' },
      });
      expect(res.status).toBe(503);
      expect(res.headers.get('retry-after')).toBe('5');
      expect(((await res.json()) as { error: string }).error).toMatch(
        /^the queue's Redis is unreachable \(connection \w+\) while [a-z ]+; retry after 5 s$/,
      );
      expect((await fetch(`${api.base}/v1/jobs`)).status).toBe(503);
      const health = (await (await fetch(`${api.base}/healthz`)).json()) as Record<string, unknown>;
      expect(health).toMatchObject({
        status: 'degraded',
        queue: { backend: 'redis', reachable: false, queued: null, running: null },
        liveWorkers: null,
      });
    } finally {
      await api.close();
    }
  }, 30_000);
});
