import { mkdtemp, readFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import pino from 'pino';
import { loadLedgers, coverageLine } from '../server/claims/claims-ledgers.js';
import { configFromEnv } from '../server/config.js';
import { processTreeRssBytes } from '../server/browser/process-rss.js';
import { RenderRuntime, runtimeOptionsFrom } from '../server/run/render-runtime.js';
import { runWorkload } from '../server/run/run-workload.js';
import { dashboardScale } from './dashboard-scale.js';
import { measurementTrade } from './measurement-trade.js';
import { workerThroughput } from './worker-throughput.js';
import { startService, type Service } from '../server/service.js';
import type { JobStatus } from '../schemas/api.js';
import { WorkloadManifest } from '../schemas/manifest.js';
import { falsifiabilityListing, formatListing } from '../tests/falsifiers/listing.js';

/** Benchmarks, measured side by side in one run. Nothing here is asserted: it is printed. */

const WORKLOADS = ['workloads/materials/gold-walnut-plate.json', 'workloads/ao/gtao-wall-receiver.json', 'workloads/vfx/aurora-slab.json'];
const config = configFromEnv();
const driverOptions = runtimeOptionsFrom(config);
// The bench polls jobs every 50 ms for timing resolution: that is not the traffic the rate limit is for.
const http = { ...config, rateLimitPerMinute: 0 };

/** The real service on a free port with a fresh data folder. */
async function benchService(over: Partial<typeof config> = {}): Promise<{ service: Service; base: string }> {
  const dataDir = await mkdtemp(path.join(os.tmpdir(), 're-bench-'));
  const service = await startService({ ...http, host: '127.0.0.1', port: 0, dataDir, bundlesDir: path.join(dataDir, 'bundles'), ...over }, pino({ level: 'warn' }));
  return { service, base: service.url };
}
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
  const { service, base } = await benchService();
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
    await service.close();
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

/** The cheapest real job: aurora-slab at 32x18, 8 vs 16 steps, 2-4 samples, no warm-up. */
async function cheapestBody(): Promise<string> {
  const manifest = JSON.parse(await readFile(WORKLOADS[2]!, 'utf8')) as Record<string, Record<string, unknown>>;
  manifest.resolution = { width: 32, height: 18, dpr: 1 };
  manifest.graph = { ...manifest.graph, steps: 8, referenceSteps: [16] };
  manifest.framePolicy = { ...manifest.framePolicy, warmupFrames: 0, minSamples: 2, maxSamples: 4 };
  return JSON.stringify(manifest);
}

async function soak() {
  const jobs = 100;
  console.log(`\n## Soak: ${jobs} cheapest jobs (aurora-slab at 32x18, 8 vs 16 steps, 2-4 samples, no warm-up) through the HTTP service, all queued at once`);
  const body = await cheapestBody();
  const { service, base } = await benchService({ queueCap: jobs });
  const { queue, runtime, store } = service;
  const mib = (b: number) => b / 1024 / 1024;
  // One memory sample per finished job: the service's own RSS and Chromium's whole process tree.
  const samples: { finishedAt: number; service: number; chromium: number }[] = [];
  const done = new Promise<void>((resolve) => {
    const pending: Promise<void>[] = [];
    queue.onChange((job: JobStatus) => {
      if (job.state !== 'succeeded' && job.state !== 'failed') return;
      const pid = runtime.browserProcess()?.pid;
      pending.push(
        (pid ? processTreeRssBytes(pid) : Promise.resolve(0)).then((chromium) => {
          samples.push({ finishedAt: performance.now(), service: process.memoryUsage().rss, chromium });
          if (samples.length === jobs) resolve();
        }),
      );
    });
  });
  try {
    const t0 = performance.now();
    for (let i = 0; i < jobs; i++) {
      const res = await fetch(`${base}/v1/workloads`, { method: 'POST', body, headers: { 'content-type': 'application/json' } });
      if (res.status !== 202) throw new Error(`soak POST ${i} answered ${res.status}: ${await res.text()}`);
    }
    await done;
    const failed = store.countByState('failed');
    // Steady state: from the 10th finished job to the last, past the first launch and warm-up.
    const steady = samples.slice(9);
    const perMinute = ((steady.length - 1) / ((steady.at(-1)!.finishedAt - steady[0]!.finishedAt) / 60_000));
    const mean = (xs: number[]) => xs.reduce((a, b) => a + b, 0) / xs.length;
    const window = (xs: typeof samples) => `service ${mib(mean(xs.map((s) => s.service))).toFixed(0)} MiB, chromium ${mib(mean(xs.map((s) => s.chromium))).toFixed(0)} MiB`;
    const peak = Math.max(...samples.map((s) => s.service + s.chromium));
    console.log(`${jobs} jobs in ${seconds(t0).toFixed(1)} s, ${failed} failed, ${runtime.launches} browser launches (recycled every ${driverOptions.recycleAfterJobs} jobs)`);
    console.log(`steady state ${perMinute.toFixed(1)} jobs/min (jobs 10-${jobs})`);
    console.log(`RSS first 10 jobs: ${window(samples.slice(0, 10))}`);
    console.log(`RSS last 10 jobs:  ${window(samples.slice(-10))}`);
    console.log(`peak service + chromium RSS ${mib(peak).toFixed(0)} MiB`);
  } finally {
    await service.close();
  }
}

/** Every shipped gate with the tests that make it FAIL (tests/falsifiers); the last line counts those with none. */
function falsifiability() {
  console.log('\n## Falsifiability: every gate of every shipped workload and the test that makes it FAIL');
  const lines = formatListing(falsifiabilityListing());
  for (const line of lines.filter((l) => l.includes('0 (no falsifying test)'))) console.log(line);
  console.log(lines.at(-1));
}

const out = await mkdtemp(path.join(os.tmpdir(), 're-bench-out-'));
console.log(`# render-evidence bench (${os.cpus().length} cores, ${config.hardwareGpu ? 'hardware' : 'software'} GPU flags)`);
falsifiability();
console.log('\n## Claims coverage (claims/<skill>.json)');
for (const ledger of await loadLedgers()) console.log(`${ledger.skill.padEnd(34)} ${coverageLine(ledger)}`);
await harnessEfficiency(out);
await postToBundle();
await coldVersusWarm(out);
{
  const runtime = new RenderRuntime(driverOptions);
  try {
    await measurementTrade(runtime, out);
  } finally {
    await runtime.close();
  }
}
await soak();
await workerThroughput(http, await cheapestBody(), 40);
await dashboardScale(config, http, driverOptions);
