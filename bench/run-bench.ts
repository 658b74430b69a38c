import { mkdtemp, readFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import pino from 'pino';
import { configFromEnv } from '../server/config.js';
import { buildApp } from '../server/http/app.js';
import { JobQueue } from '../server/queue/job-queue.js';
import { RenderRuntime } from '../server/run/render-runtime.js';
import { runWorkload } from '../server/run/run-workload.js';
import { Store } from '../server/store/store.js';
import { WorkloadManifest } from '../schemas/manifest.js';

/** Benchmarks, measured side by side in one run. Nothing here is asserted: it is printed. */

const WORKLOADS = ['workloads/materials/gold-walnut-plate.json', 'workloads/ao/gtao-wall-receiver.json', 'workloads/vfx/aurora-slab.json'];
const config = configFromEnv();
const driverOptions = { chromePath: config.chromePath, hardwareGpu: config.hardwareGpu, extraFlags: config.extraChromeFlags, pageCallTimeoutMs: config.pageCallTimeoutMs };
const load = async (f: string) => WorkloadManifest.parse(JSON.parse(await readFile(f, 'utf8')));
const seconds = (t0: number) => (performance.now() - t0) / 1000;

async function harnessEfficiency(out: string) {
  console.log('\n## Harness efficiency (sum of GPU timestamp time / wall time during sampling)');
  const runtime = new RenderRuntime(driverOptions);
  try {
    for (const f of WORKLOADS) {
      const run = await runWorkload(runtime, await load(f), out);
      const perf = JSON.parse(await readFile(path.join(run.dir, 'performance-envelope.json'), 'utf8')) as { harness: { gpuMsSum: { value: number }; wallMsSampling: { value: number }; efficiency?: { value: number } }; stop: { samples: { value: number } } };
      const h = perf.harness;
      console.log(`${path.basename(f, '.json').padEnd(22)} frames ${String(perf.stop.samples.value).padStart(4)}  gpu ${h.gpuMsSum.value.toFixed(0).padStart(6)} ms  wall ${h.wallMsSampling.value.toFixed(0).padStart(6)} ms  efficiency ${h.efficiency?.value.toFixed(3) ?? 'n/a'}`);
    }
  } finally {
    await runtime.close();
  }
}

async function postToBundle() {
  console.log('\n## POST-to-bundle seconds through the HTTP service (warm browser after the first job)');
  const dataDir = await mkdtemp(path.join(os.tmpdir(), 're-bench-'));
  const logger = pino({ level: 'warn' });
  const store = new Store(dataDir);
  const runtime = new RenderRuntime(driverOptions);
  const queue = new JobQueue(store, runtime, logger);
  const app = await buildApp({ store, queue, runtime, logger });
  await app.listen({ host: '127.0.0.1', port: 0 });
  queue.start();
  const address = app.server.address();
  const base = `http://127.0.0.1:${typeof address === 'object' && address ? address.port : 0}`;
  try {
    for (const f of WORKLOADS) {
      const t0 = performance.now();
      const res = await fetch(`${base}/v1/workloads`, { method: 'POST', body: await readFile(f, 'utf8'), headers: { 'content-type': 'application/json' } });
      const { location } = (await res.json()) as { location: string };
      let state = 'queued';
      while (state === 'queued' || state === 'running') {
        await new Promise((r) => setTimeout(r, 50));
        state = ((await (await fetch(`${base}${location}`)).json()) as { state: string }).state;
      }
      console.log(`${path.basename(f, '.json').padEnd(22)} ${seconds(t0).toFixed(2)} s (${state})`);
    }
  } finally {
    await app.close();
    await queue.stop();
    await runtime.close();
    store.close();
  }
}

async function coldVersusWarm(out: string) {
  console.log('\n## Cold vs warm browser: the same workload on a fresh Chromium, then again on the same one');
  const manifest = await load(WORKLOADS[2]!);
  const rounds = 3;
  const cold: number[] = [];
  const warm: number[] = [];
  for (let i = 0; i < rounds; i++) {
    const runtime = new RenderRuntime(driverOptions);
    try {
      let t0 = performance.now();
      await runWorkload(runtime, manifest, out);
      cold.push(seconds(t0));
      t0 = performance.now();
      await runWorkload(runtime, manifest, out);
      warm.push(seconds(t0));
    } finally {
      await runtime.close();
    }
  }
  const med = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)]!;
  console.log(`cold median ${med(cold).toFixed(2)} s, warm median ${med(warm).toFixed(2)} s, cold/warm ${(med(cold) / med(warm)).toFixed(2)}x (${rounds} interleaved rounds)`);
}

const out = await mkdtemp(path.join(os.tmpdir(), 're-bench-out-'));
console.log(`# render-evidence bench (${os.cpus().length} cores, ${config.hardwareGpu ? 'hardware' : 'software'} GPU flags)`);
await harnessEfficiency(out);
await postToBundle();
await coldVersusWarm(out);
