import { randomUUID } from 'node:crypto';
import { mkdtemp } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import pino from 'pino';
import type { JobStatus, WorkerInfo } from '../schemas/api.js';
import type { ServiceConfig } from '../server/config.js';
import { startService } from '../server/service.js';
import { startRedis } from '../tests/helpers/redis-server.js';
import { spawnWorker } from '../tests/helpers/worker-process.js';

const sleep = (ms: number) => new Promise((r) => setTimeout(r, ms));

/**
 * Jobs per minute through an API tier on Redis with one and then two `render-evidence worker`
 * processes on this machine, the same cheap manifest each time, measured back to back.
 */
export async function workerThroughput(config: ServiceConfig, body: string, jobs: number): Promise<void> {
  console.log(
    `\n## Scale-out: ${jobs} cheap jobs through the API tier on Redis (BullMQ) with 1 and 2 worker processes on this machine (${os.cpus().length} cores)`,
  );
  const redis = await startRedis();
  const rates: number[] = [];
  try {
    for (const n of [1, 2]) {
      const prefix = `re-bench-${randomUUID().slice(0, 8)}`;
      const bundlesDir = await mkdtemp(path.join(os.tmpdir(), 're-bench-shared-'));
      const dataDir = await mkdtemp(path.join(os.tmpdir(), 're-bench-api-'));
      const api = await startService(
        {
          ...config,
          host: '127.0.0.1',
          port: 0,
          dataDir,
          bundlesDir,
          queueUrl: redis.url,
          queuePrefix: prefix,
          worker: false,
          queueCap: jobs + 10,
        },
        pino({ level: 'warn' }),
      );
      const base = api.url;
      const workers = Array.from({ length: n }, () =>
        spawnWorker({ RENDER_EVIDENCE_QUEUE: redis.url, RENDER_EVIDENCE_QUEUE_PREFIX: prefix, RENDER_EVIDENCE_BUNDLES: bundlesDir }),
      );
      try {
        // Workers count once registered: their Chromium is up and the adapter probed.
        while (((await (await fetch(`${base}/v1/workers`)).json()) as WorkerInfo[]).length < n) await sleep(200);
        const t0 = Date.now();
        for (let i = 0; i < jobs; i++) {
          const res = await fetch(`${base}/v1/workloads`, { method: 'POST', body, headers: { 'content-type': 'application/json' } });
          if (res.status !== 202) throw new Error(`POST answered ${res.status}: ${await res.text()}`);
        }
        let done: JobStatus[] = [];
        while (done.length < jobs) {
          await sleep(200);
          done = ((await (await fetch(`${base}/v1/jobs`)).json()) as JobStatus[]).filter(
            (j) => j.state === 'succeeded' || j.state === 'failed',
          );
        }
        const last = Math.max(...done.map((j) => Date.parse(j.finishedAt!)));
        const perMinute = jobs / ((last - t0) / 60_000);
        rates.push(perMinute);
        const byWorker = new Map<string, number>();
        for (const j of done) byWorker.set(j.workerId ?? '?', (byWorker.get(j.workerId ?? '?') ?? 0) + 1);
        const failed = done.filter((j) => j.state === 'failed').length;
        console.log(
          `${n} worker(s): ${perMinute.toFixed(1)} jobs/min (${jobs} jobs in ${((last - t0) / 1000).toFixed(1)} s, ${failed} failed; per worker ${[...byWorker.values()].join(' / ')})`,
        );
      } finally {
        await Promise.all(workers.map((w) => w.stop()));
        await api.close();
      }
    }
    console.log(
      `two workers / one worker: ${(rates[1]! / rates[0]!).toFixed(2)}x (SwiftShader renders on the CPU: two workers share these cores)`,
    );
  } finally {
    await redis.stop();
  }
}
