import { randomUUID } from 'node:crypto';
import { mkdtemp, readdir, readFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { JobStatus, WorkerInfo } from '../../schemas/api.js';
import { isRunning } from '../../server/browser/profile-folders.js';
import { cheapAuroraJob, longSamplingJob, postJson } from '../helpers/cheap-workload.js';
import { type RedisServer, startRedis } from '../helpers/redis-server.js';
import { startService, type TestService } from '../helpers/service.js';
import { spawnWorker, type WorkerProcess } from '../helpers/worker-process.js';

/**
 * The API tier (no worker) and two `render-evidence worker` processes on one machine against a real
 * Redis, sharing one bundle folder: jobs spread over both workers, one worker is killed mid-job and
 * its job moves to the other by BullMQ's stalled-job recovery, and nothing is lost or duplicated.
 */
// Enough that a long job is still running or queued once both workers have committed one.
const JOBS = 12;
const LEASE_MS = 3000;

let redis: RedisServer;
let api: TestService;
let shared: string;
const prefix = `re-scale-${randomUUID().slice(0, 8)}`;
const workers: WorkerProcess[] = [];

const startWorker = () =>
  workers.push(
    spawnWorker({
      RENDER_EVIDENCE_QUEUE: redis.url,
      RENDER_EVIDENCE_QUEUE_PREFIX: prefix,
      RENDER_EVIDENCE_BUNDLES: shared,
      RENDER_EVIDENCE_LEASE_MS: String(LEASE_MS),
    }),
  );

const get = async <T>(url: string): Promise<T> => (await (await fetch(`${api.base}${url}`)).json()) as T;

/** Polls `probe` until it answers, failing with the Redis workers' logs. */
const until = <T>(what: string, probe: () => Promise<T | undefined | false>, ms: number) =>
  waitFor(what, probe, () => workers.map((w) => w.log().slice(-2000)).join('\n'), ms);

describe('an API tier and two GPU workers on Redis (real Chromium in each worker)', () => {
  beforeAll(async () => {
    redis = await startRedis();
    shared = await mkdtemp(path.join(os.tmpdir(), 're-shared-bundles-'));
    api = await startService({
      queueUrl: redis.url,
      queuePrefix: prefix,
      worker: false,
      bundlesDir: shared,
      leaseMs: LEASE_MS,
      rateLimitPerMinute: 0,
      queueCap: 100,
    });
    startWorker();
    startWorker();
  });

  afterAll(async () => {
    await Promise.all(workers.map((w) => w.stop()));
    await api?.close();
    await redis?.stop();
  });

  it(`spreads ${JOBS} jobs over both workers, recovers a killed worker’s job on the other, lands every bundle once, and holds a hardware-only job`, async () => {
    const live = await until(
      'two registered workers',
      async () => {
        const ws = await get<WorkerInfo[]>('/v1/workers');
        return ws.length === 2 && ws;
      },
      90_000,
    );
    expect(live.every((w) => w.capabilities.adapterClass === 'software' && w.lanes.includes('any'))).toBe(true);

    const hardware = (await (await postJson(api.base, { ...cheapAuroraJob(), requires: { adapterClass: 'hardware' } })).json()) as {
      jobId: string;
    };
    // Every third job samples for about two seconds: there is always a long job to kill a worker in.
    const ids: string[] = [];
    for (let i = 0; i < JOBS; i++) {
      const res = await postJson(api.base, { ...(i % 3 === 2 ? longSamplingJob() : cheapAuroraJob()), seed: 1000 + i });
      expect(res.status).toBe(202);
      ids.push(((await res.json()) as { jobId: string }).jobId);
    }

    // Once each worker has committed a bundle, kill the one sampling a long job.
    const victim = await until(
      'a long job running after both workers produced a bundle',
      async () => {
        const producers = new Set(api.store.index.bundles().map((b) => b.workerId));
        if (!live.every((w) => producers.has(w.id))) return undefined;
        const jobs = await get<JobStatus[]>('/v1/jobs');
        return jobs.find((j) => j.state === 'running' && j.message?.startsWith('sampling') && ids.indexOf(j.id) % 3 === 2);
      },
      180_000,
    );
    const victimWorker = live.find((w) => w.id === victim.workerId)!;
    const survivor = live.find((w) => w.id !== victim.workerId)!;
    const victimProcess = workers.find((w) => w.child.pid === victimWorker.pid)!;
    const victimBrowser = await victimProcess.children();
    expect(victimBrowser.length).toBeGreaterThan(0);
    victimProcess.kill();
    // Its Chromium exits with it (DevTools over a pipe): a dead worker leaves no browser running.
    await until('the killed worker’s Chromium to exit', async () => victimBrowser.every((pid) => !isRunning(pid)), 15_000);

    const finished = await until(
      'every job finished',
      async () => {
        const all = await Promise.all(ids.map((id) => get<JobStatus>(`/v1/jobs/${id}`)));
        return all.every((j) => j.state === 'succeeded' || j.state === 'failed') && all;
      },
      240_000,
    );
    expect(finished.filter((j) => j.state !== 'succeeded').map((j) => `${j.id}: ${j.error}`)).toEqual([]);

    // The killed worker's job moved to the survivor, on a second start.
    const moved = finished.find((j) => j.id === victim.id)!;
    expect(moved).toMatchObject({ attempts: 2, workerId: survivor.id });

    // Every bundle landed once: one indexed bundle per job, and the shared folder holds exactly those.
    await until('all bundles indexed', async () => api.store.index.bundles().length >= JOBS, 30_000);
    const bundles = api.store.index.bundles();
    expect(bundles.map((b) => b.jobId).sort()).toEqual([...ids].sort());
    expect(finished.map((j) => j.bundleId).sort()).toEqual(bundles.map((b) => b.id).sort());
    expect((await readdir(shared)).filter((f) => !f.startsWith('.')).sort()).toEqual(bundles.map((b) => b.id).sort());
    const byWorker = new Map<string, number>();
    for (const b of bundles) byWorker.set(b.workerId!, (byWorker.get(b.workerId!) ?? 0) + 1);
    expect(byWorker.get(victimWorker.id)).toBeGreaterThan(0);
    expect(byWorker.get(survivor.id)).toBeGreaterThan(0);
    expect(bundles.find((b) => b.jobId === victim.id)!.workerId).toBe(survivor.id);

    // The bundle itself records where it ran.
    const session = JSON.parse(await readFile(path.join(shared, moved.bundleId!, 'capture-session.json'), 'utf8')) as {
      producer: { workerId: string; lane: string };
    };
    expect(session.producer).toMatchObject({ workerId: survivor.id, lane: 'any' });

    // The hardware-only job never ran on a software worker, and says why it waits.
    const held = await get<JobStatus>(`/v1/jobs/${hardware.jobId}`);
    expect(held).toMatchObject({ state: 'queued', attempts: 0, lane: 'class-hardware' });
    expect(held.message).toMatch(/^waiting for a worker with adapterClass hardware: none of the \d live worker\(s\) qualifies/);

    // The finished counter follows the queue's change events, which reach the API tier after a job's
    // state can be read: it counts every job once its last event has arrived.
    const succeeded = new RegExp(`render_evidence_jobs_finished_total\\{state="succeeded"\\} ${JOBS}\\b`);
    const metrics = await until(
      'the finished counter to count every job',
      async () => {
        const text = await (await fetch(`${api.base}/metrics`)).text();
        return succeeded.test(text) && text;
      },
      10_000,
    );
    expect(metrics).toMatch(/render_evidence_queue_jobs\{state="queued"\} 1\b/);

    // The dashboard lists the surviving worker and its adapter.
    const overview = await (await fetch(`${api.base}/`)).text();
    expect(overview).toContain(survivor.id);
  }, 600_000);
});

describe('an API tier and a worker process on one data folder (the embedded SQLite queue)', () => {
  it('runs jobs in the worker process, streams their changes to the API’s live view, and drains on SIGTERM by releasing its job', async () => {
    const dataDir = await mkdtemp(path.join(os.tmpdir(), 're-sqlite-workers-'));
    const svc = await startService({ dataDir, worker: false, leaseMs: LEASE_MS, rateLimitPerMinute: 0 });
    const worker = spawnWorker({
      RENDER_EVIDENCE_DATA: dataDir,
      RENDER_EVIDENCE_LEASE_MS: String(LEASE_MS),
      RENDER_EVIDENCE_SHUTDOWN_GRACE_MS: '0',
    });
    const stream = new AbortController();
    try {
      const heard: JobStatus[] = [];
      const events = await fetch(`${svc.base}/v1/events`, { signal: stream.signal });
      void (async () => {
        let buffer = '';
        for await (const chunk of events.body!) {
          buffer += Buffer.from(chunk).toString();
          for (let end = buffer.indexOf('\n\n'); end >= 0; end = buffer.indexOf('\n\n')) {
            const data = /^data: (.*)$/m.exec(buffer.slice(0, end));
            if (data) heard.push(JSON.parse(data[1]!) as JobStatus);
            buffer = buffer.slice(end + 2);
          }
        }
      })().catch(() => undefined);
      const [info] = await waitFor(
        'the worker to register',
        async () => {
          const ws = (await (await fetch(`${svc.base}/v1/workers`)).json()) as WorkerInfo[];
          return ws.length === 1 && ws;
        },
        () => worker.log(),
      );
      const ids: string[] = [];
      for (let i = 0; i < 3; i++)
        ids.push(((await (await postJson(svc.base, { ...cheapAuroraJob(), seed: 2000 + i })).json()) as { jobId: string }).jobId);
      for (const id of ids)
        await waitFor(
          `job ${id}`,
          async () => heard.some((j) => j.id === id && j.state === 'succeeded'),
          () => worker.log(),
        );
      expect(
        svc.store.index
          .bundles()
          .map((b) => [b.jobId, b.workerId])
          .sort(),
      ).toEqual(ids.map((id) => [id, info!.id]).sort());
      expect(heard.some((j) => ids.includes(j.id) && j.state === 'running' && j.workerId === info!.id)).toBe(true);

      const long = ((await (await postJson(svc.base, longSamplingJob())).json()) as { jobId: string }).jobId;
      await waitFor(
        'the long job to sample',
        async () => svc.store.jobs.job(long)?.message?.startsWith('sampling'),
        () => worker.log(),
      );
      await worker.stop();
      expect(worker.child.exitCode).toBe(0);
      expect(svc.store.jobs.job(long)).toMatchObject({ state: 'queued', attempts: 0, bundleId: null });
      expect(await (await fetch(`${svc.base}/v1/workers`)).json()).toEqual([]);
      expect(((await (await fetch(`${svc.base}/v1/jobs/${long}`)).json()) as JobStatus).message).toBe(
        'waiting for any worker: no worker is live',
      );
    } finally {
      stream.abort();
      worker.kill();
      await svc.close();
    }
  }, 180_000);
});

async function waitFor<T>(what: string, probe: () => Promise<T | undefined | false>, log: () => string, ms = 90_000): Promise<T> {
  for (const deadline = Date.now() + ms; Date.now() < deadline; await new Promise((r) => setTimeout(r, 100))) {
    const v = await probe();
    if (v) return v;
  }
  throw new Error(`timed out waiting for ${what}\n${log().slice(-3000)}`);
}
