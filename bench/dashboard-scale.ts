import { mkdtemp } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import pino from 'pino';
import type { BundleSummary } from '../schemas/api.js';
import type { ServiceConfig } from '../server/config.js';
import { buildApp } from '../server/http/app.js';
import type { HttpConfig } from '../server/http/app-deps.js';
import { queueOptionsFrom } from '../server/queue/job-queue.js';
import { SqliteQueue } from '../server/queue/sqlite-queue.js';
import { RenderRuntime, type RuntimeOptions } from '../server/run/render-runtime.js';
import { Store } from '../server/store/store.js';

/** The overview with 200 workloads x 20 bundles each (12 gates apiece), served cold and warm; nothing renders. */
export async function dashboardScale(config: ServiceConfig, http: HttpConfig, runtimeOptions: RuntimeOptions): Promise<void> {
  const workloads = 200;
  const perWorkload = 20;
  console.log(`\n## Dashboard overview with ${workloads} workloads x ${perWorkload} bundles (synthetic index rows, real store and server)`);
  const store = new Store(await mkdtemp(path.join(os.tmpdir(), 're-bench-dash-')));
  const verdicts = ['PASS', 'FAIL', 'INSUFFICIENT_EVIDENCE'] as const;
  for (let w = 0; w < workloads; w++) {
    for (let r = 0; r < perWorkload; r++) {
      const b: BundleSummary = {
        id: `w${w}.run${String(r).padStart(2, '0')}`,
        workloadId: `workload-${String(w).padStart(3, '0')}`,
        skill: ['threejs-procedural-materials', 'threejs-ambient-contact-shading', 'threejs-procedural-vfx'][w % 3]!,
        title: `synthetic workload ${w}`,
        createdAt: new Date(Date.UTC(2026, 0, 1) + (w * perWorkload + r) * 60_000).toISOString(),
        adapterClass: w % 2 ? 'software' : 'hardware',
        adapter: 'bench adapter',
        claimVerdicts: {
          visualCorrectness: 'PASS',
          mechanismCorrectness: 'PASS',
          performanceCompliance: 'NOT_CLAIMED',
          gpuAttribution: 'PASS',
          lifecycleStability: 'NOT_CLAIMED',
        } as BundleSummary['claimVerdicts'],
        gates: { passed: 10, failed: 1, insufficient: 1 },
        gatePoints: Array.from({ length: 12 }, (_, g) => ({
          id: `gate-${g}`,
          metric: `m.g${g}`,
          unit: 'ms',
          label: 'Measured',
          comparison: '<=' as const,
          value: 5 + Math.sin(r + g),
          low: 4 + Math.sin(r + g),
          high: 6 + Math.sin(r + g),
          verdict: verdicts[(r + g) % 3]!,
        })),
        baseline: r === 0,
        jobId: null,
        workerId: null,
      };
      store.index.indexBundle(b);
    }
  }
  const logger = pino({ level: 'warn' });
  const runtime = new RenderRuntime(runtimeOptions);
  const queue = new SqliteQueue(store.jobs, logger, queueOptionsFrom(config));
  const app = await buildApp({ index: store.index, queue, runtime, worker: undefined, logger, http });
  try {
    const times: number[] = [];
    let bytes = 0;
    for (let i = 0; i < 6; i++) {
      const t0 = performance.now();
      const res = await app.inject({ method: 'GET', url: '/' });
      times.push(performance.now() - t0);
      bytes = res.body.length;
      if (res.statusCode !== 200) throw new Error(`overview answered ${res.statusCode}`);
    }
    const warm = [...times.slice(1)].sort((a, b) => a - b);
    console.log(
      `first load ${times[0]!.toFixed(0)} ms, warm median ${warm[Math.floor(warm.length / 2)]!.toFixed(0)} ms (${bytes} bytes of HTML, ${workloads * perWorkload} bundles); target < 1000 ms`,
    );
  } finally {
    await app.close();
    await runtime.close();
    store.close();
  }
}
