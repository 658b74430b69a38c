import { randomUUID } from 'node:crypto';
import { mkdtemp } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { CrashPoint } from '../../server/fault-injection.js';
import { cheapAuroraJob, postJson } from '../helpers/cheap-workload.js';
import { expectConsistent } from '../helpers/consistency.js';
import { type RedisServer, startRedis } from '../helpers/redis-server.js';
import { type ApiProcess, spawnApi, spawnWorker, type WorkerProcess } from '../helpers/worker-process.js';

/**
 * Kill every process at every crash point of a job's life (RENDER_EVIDENCE_TEST_FAULT=crash-at:<point>
 * SIGKILLs the process itself there), on both queue backends, restart what died, and check that
 * nothing was lost or half-written. One API process lives through all the worker points; each
 * worker point costs one worker process (it dies on its first job), and the restarted processes
 * recover what the dead ones left. The API tier dies at each submit point (the client retries
 * with its Idempotency-Key) and, on Redis, at each index point. The two backends are separate
 * deployments (own data folders, own queue prefix) and run concurrently: most of a matrix is waiting
 * for processes to start, die and for leases to expire.
 */
const WORKER_POINTS: CrashPoint[] = ['claimed', 'page-built', 'sampling', 'readback', 'bundle-temp', 'bundle-renamed', 'committed'];
const LEASE_MS = 2000;

let redis: RedisServer;
beforeAll(async () => {
  redis = await startRedis();
});
afterAll(async () => {
  await redis?.stop();
});

const fault = (point: CrashPoint | undefined): Record<string, string> => (point ? { RENDER_EVIDENCE_TEST_FAULT: `crash-at:${point}` } : {});

/** The process died by SIGKILL, and at the point it was armed with (its own last words on stderr). */
async function expectKilledAt(proc: WorkerProcess, point: CrashPoint): Promise<void> {
  let timer: NodeJS.Timeout | undefined;
  const how = await Promise.race([proc.exited, new Promise((r) => (timer = setTimeout(() => r('still running'), 90_000)))]);
  clearTimeout(timer);
  expect(how, proc.log().slice(-3000)).toBe('SIGKILL');
  expect(proc.log()).toContain(`crash point ${point} reached`);
}

interface Backend {
  /** Environment of every process of one deployment (API tier and workers). */
  env(): Promise<{ env: Record<string, string>; bundlesDir: string }>;
  submitPoints: CrashPoint[];
  indexPoints: CrashPoint[];
}

const backends: [string, Backend][] = [
  [
    'sqlite',
    {
      async env() {
        const data = await mkdtemp(path.join(os.tmpdir(), 're-crash-sqlite-'));
        return { env: { RENDER_EVIDENCE_DATA: data }, bundlesDir: path.join(data, 'bundles') };
      },
      submitPoints: ['submit-persisted'],
      // The worker's commit indexes the bundle in the same SQLite transaction: `committed` covers it.
      indexPoints: [],
    },
  ],
  [
    'redis',
    {
      async env() {
        const data = await mkdtemp(path.join(os.tmpdir(), 're-crash-api-'));
        const bundlesDir = await mkdtemp(path.join(os.tmpdir(), 're-crash-shared-'));
        return {
          env: {
            RENDER_EVIDENCE_DATA: data,
            RENDER_EVIDENCE_BUNDLES: bundlesDir,
            RENDER_EVIDENCE_QUEUE: redis.url,
            RENDER_EVIDENCE_QUEUE_PREFIX: `re-crash-${randomUUID().slice(0, 8)}`,
          },
          bundlesDir,
        };
      },
      submitPoints: ['submit-recorded', 'submit-persisted'],
      indexPoints: ['index-verified', 'indexed'],
    },
  ],
];

describe.concurrent.each(backends)('crash matrix on the %s queue (real processes, SIGKILL at each point)', (_name, backend) => {
  it('ends every accepted job exactly once with one verified bundle, no orphan or temporary folder, the index matching the folder', async () => {
    const { env: deployment, bundlesDir } = await backend.env();
    const env = {
      ...deployment,
      RENDER_EVIDENCE_LEASE_MS: String(LEASE_MS),
      RENDER_EVIDENCE_MAX_ATTEMPTS: '10',
      RENDER_EVIDENCE_RETRY_BACKOFF_MS: '100',
      RENDER_EVIDENCE_RATE_LIMIT: '0',
      // Load shedding answers 503 before a request reaches the queue: on a busy machine it would hide the submit points.
      RENDER_EVIDENCE_MAX_EVENT_LOOP_DELAY_MS: '0',
    };
    const processes: WorkerProcess[] = [];
    const accepted: string[] = [];
    // Each restarted API is armed with the next API point; the last one runs clean.
    const apiFaults = [...backend.submitPoints, ...backend.indexPoints];
    let api: ApiProcess;
    let base = '';
    const startApi = async () => {
      api = spawnApi({ ...env, ...fault(apiFaults[0]) });
      processes.push(api);
      base = await api.url;
    };
    const apiDiesAt = async (point: CrashPoint) => {
      expect(apiFaults.shift()).toBe(point);
      await expectKilledAt(api, point);
      await startApi();
    };
    try {
      await startApi();

      // Submit: the API dies before its 202 (and on Redis, between its two writes); the client retries with its key.
      const body = { ...cheapAuroraJob(), seed: 7 };
      const key = `crash-matrix-${randomUUID()}`;
      for (const point of backend.submitPoints) {
        await expect(postJson(base, body, { 'idempotency-key': key })).rejects.toThrow();
        await apiDiesAt(point);
      }
      const retried = await postJson(base, body, { 'idempotency-key': key });
      expect(retried.status).toBe(202);
      expect(retried.headers.get('idempotent-replayed')).toBe('true');
      accepted.push(((await retried.json()) as { jobId: string }).jobId);

      // Each worker point: a fresh worker armed with it dies on the first job it takes, the next one recovers what it left.
      for (const [i, point] of WORKER_POINTS.entries()) {
        const worker = spawnWorker({ ...env, ...fault(point) });
        processes.push(worker);
        const res = await postJson(base, { ...cheapAuroraJob(), seed: 100 + i });
        expect(res.status).toBe(202);
        accepted.push(((await res.json()) as { jobId: string }).jobId);
        await expectKilledAt(worker, point);
      }

      // Index (Redis): the API tier dies as it indexes the job the `committed` worker finished, and again once it has.
      for (const point of backend.indexPoints) await apiDiesAt(point);

      processes.push(spawnWorker(env));
      await expectConsistent(base, bundlesDir, accepted, 120_000);
    } finally {
      await Promise.all(processes.map((p) => p.stop()));
    }
  }, 480_000);
});
