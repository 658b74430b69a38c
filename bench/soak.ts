import { mkdtemp } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import pino from 'pino';
import type { JobStatus } from '../schemas/api.js';
import { processTreeRssBytes } from '../server/browser/process-rss.js';
import type { ServiceConfig } from '../server/config.js';
import { startService } from '../server/service.js';

const mib = (b: number) => b / 1024 / 1024;
const mean = (xs: number[]) => xs.reduce((a, b) => a + b, 0) / xs.length;

/**
 * A long run: `jobs` copies of the cheapest job through the HTTP service (one process, its own
 * worker and Chromium), all queued at once. Prints jobs per minute at steady state, failures, and
 * the service's and Chromium's RSS over the first and the last hundred jobs (flat is the goal).
 */
export async function soak(config: ServiceConfig, body: string, jobs: number): Promise<void> {
  const edge = Math.max(1, Math.min(100, Math.floor(jobs / 10)));
  console.log(
    `\n## Soak: ${jobs} cheapest jobs (aurora-slab at 32x18, 8 vs 16 steps, 2-4 samples, no warm-up) through the HTTP service, all queued at once`,
  );
  const dataDir = await mkdtemp(path.join(os.tmpdir(), 're-bench-soak-'));
  const service = await startService(
    { ...config, host: '127.0.0.1', port: 0, dataDir, bundlesDir: path.join(dataDir, 'bundles'), queueCap: jobs },
    pino({ level: 'warn' }),
  );
  const { queue, runtime, store } = service;
  // One memory sample per finished job: the service's own RSS and Chromium's whole process tree.
  const samples: { finishedAt: number; service: number; chromium: number }[] = [];
  const done = new Promise<void>((resolve) => {
    queue.onChange((job: JobStatus) => {
      if (job.state !== 'succeeded' && job.state !== 'failed') return;
      const pid = runtime.browserProcess()?.pid;
      void (pid ? processTreeRssBytes(pid) : Promise.resolve(0)).then((chromium) => {
        samples.push({ finishedAt: performance.now(), service: process.memoryUsage().rss, chromium });
        if (samples.length === jobs) resolve();
      });
    });
  });
  try {
    const t0 = performance.now();
    for (let i = 0; i < jobs; i++) {
      const res = await fetch(`${service.url}/v1/workloads`, { method: 'POST', body, headers: { 'content-type': 'application/json' } });
      if (res.status !== 202) throw new Error(`soak POST ${i} answered ${res.status}: ${await res.text()}`);
    }
    await done;
    const failed = store.jobs.countByState('failed');
    // Steady state: from the 10th finished job to the last, past the first launch and warm-up.
    const steady = samples.slice(9);
    const perMinute = (steady.length - 1) / ((steady.at(-1)!.finishedAt - steady[0]!.finishedAt) / 60_000);
    const window = (xs: typeof samples) =>
      `service ${mib(mean(xs.map((s) => s.service))).toFixed(0)} MiB, chromium ${mib(mean(xs.map((s) => s.chromium))).toFixed(0)} MiB`;
    const peak = Math.max(...samples.map((s) => s.service + s.chromium));
    console.log(
      `${jobs} jobs in ${((performance.now() - t0) / 1000).toFixed(1)} s, ${failed} failed, ${runtime.launches} browser launches (recycled every ${config.browserRecycleJobs} jobs)`,
    );
    console.log(`steady state ${perMinute.toFixed(1)} jobs/min (jobs 10-${jobs})`);
    console.log(`RSS first ${edge} jobs: ${window(samples.slice(0, edge))}`);
    console.log(`RSS last ${edge} jobs:  ${window(samples.slice(-edge))}`);
    console.log(`peak service + chromium RSS ${mib(peak).toFixed(0)} MiB`);
  } finally {
    await service.close();
  }
}
