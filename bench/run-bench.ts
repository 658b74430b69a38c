import { mkdtemp, readFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import pino from 'pino';
import type { CaptureSessionDocument } from '../schemas/bundle-files.js';
import { coverageLine, loadLedgers } from '../server/claims/claims-ledgers.js';
import { configFromEnv } from '../server/config.js';
import { RenderRuntime, runtimeOptionsFrom } from '../server/run/render-runtime.js';
import { type Service, startService } from '../server/service.js';
import { falsifiabilityListing, formatListing } from '../tests/falsifiers/listing.js';
import { aaCalibration } from './aa-calibration.js';
import { dashboardScale } from './dashboard-scale.js';
import {
  benchJob,
  harnessLine,
  IN_PAGE,
  type JobFigures,
  loadAverage,
  loadManifest,
  phaseLine,
  phasesOf,
  sumPhases,
} from './job-phases.js';
import { measurementTrade } from './measurement-trade.js';
import { soak } from './soak.js';
import { workerThroughput } from './worker-throughput.js';

/** Benchmarks, measured side by side in one run. Nothing here is asserted: it is printed. */

const WORKLOADS = ['workloads/materials/gold-walnut-plate.json', 'workloads/ao/gtao-wall-receiver.json', 'workloads/vfx/aurora-slab.json'];
const config = configFromEnv();
const driverOptions = runtimeOptionsFrom(config);
// The bench polls jobs every 50 ms for timing resolution: that is not the traffic the rate limit is for.
const http = { ...config, rateLimitPerMinute: 0 };

/** The real service on a free port with a fresh data folder. */
async function benchService(over: Partial<typeof config> = {}): Promise<{ service: Service; base: string }> {
  const dataDir = await mkdtemp(path.join(os.tmpdir(), 're-bench-'));
  const service = await startService(
    { ...http, host: '127.0.0.1', port: 0, dataDir, bundlesDir: path.join(dataDir, 'bundles'), ...over },
    pino({ level: 'warn' }),
  );
  return { service, base: service.url };
}

async function harnessEfficiency(out: string) {
  console.log('\n## Harness efficiency (GPU timestamp time / sampling wall) and overhead ((sampling wall - GPU time) / frames)');
  console.log(
    'per-frame method: a page call per four frames (one round of a pair, two of a single arm), each frame on a drained queue; blocks: one call per look of the stopping rule, frames pipelined',
  );
  const runtime = new RenderRuntime(driverOptions);
  try {
    for (const f of WORKLOADS) {
      const manifest = await loadManifest(f);
      const isolated = await loadManifest(f, { framePolicy: { ...manifest.framePolicy, frames: 'isolated' } });
      const perFrame = await benchJob(runtime, isolated, out, { framesPerCall: 4 });
      const blocks = await benchJob(runtime, manifest, out);
      const name = path.basename(f, '.json');
      console.log(`${name.padEnd(22)} per-frame ${harnessLine(perFrame)}`);
      console.log(`${''.padEnd(22)} blocks    ${harnessLine(blocks)}  (${loadAverage()})`);
      console.log(`${''.padEnd(22)} phases (blocks run): ${phaseLine(blocks.phases)}; bundle ${(blocks.bytes / 1e6).toFixed(2)} MB`);
    }
  } finally {
    await runtime.close();
  }
}

async function peerSizedGtao(out: string) {
  console.log(
    "\n## gtao-wall-receiver at 1200x800 (the peer capture's size), all gates: a warm browser's first GTAO job, then a second on the page it left warm",
  );
  const runtime = new RenderRuntime(driverOptions);
  try {
    await benchJob(runtime, await loadManifest(WORKLOADS[2]!, { resolution: { width: 32, height: 18, dpr: 1 } }), out);
    const manifest = await loadManifest(WORKLOADS[1]!, { resolution: { width: 1200, height: 800, dpr: 1 } });
    for (const label of ['first', 'warm page']) {
      const job = await benchJob(runtime, manifest, out).catch((err: unknown) => {
        console.log(`${label.padEnd(10)} not measured: ${err instanceof Error ? err.message : String(err)}`);
        return null;
      });
      if (!job) break;
      const sampling = job.perf.harness.wallMsSampling.value;
      console.log(
        `${label.padEnd(10)} job wall ${(job.wallMs / 1000).toFixed(1)} s, timestamped sampling ${(sampling / 1000).toFixed(1)} s (job/sampling ${(job.wallMs / sampling).toFixed(2)}x), bundle ${(job.bytes / 1e6).toFixed(1)} MB (${loadAverage()})`,
      );
      console.log(`${''.padEnd(10)} phases: ${phaseLine(job.phases)}`);
      console.log(`${''.padEnd(10)} harness: ${harnessLine(job)}`);
    }
  } finally {
    await runtime.close();
  }
}

async function postToBundle() {
  console.log(
    '\n## POST-to-bundle seconds through the HTTP service on a warm browser (the cheapest job launched it); outside the page: the wall minus the page calls and the browser launch',
  );
  const { service, base } = await benchService();
  try {
    for (const [name, body] of [
      ['(browser launch)', await cheapestBody()],
      ...(await Promise.all(WORKLOADS.map(async (f) => [path.basename(f, '.json'), await readFile(f, 'utf8')]))),
    ] as [string, string][]) {
      const t0 = performance.now();
      const res = await fetch(`${base}/v1/workloads`, { method: 'POST', body, headers: { 'content-type': 'application/json' } });
      if (res.status !== 202) {
        console.log(`${name.padEnd(22)} not queued: ${res.status} ${await res.text()}`);
        continue;
      }
      const { location } = (await res.json()) as { location: string };
      let job: { state: string; bundleId: string | null } = { state: 'queued', bundleId: null };
      while (job.state === 'queued' || job.state === 'running') {
        await new Promise((r) => setTimeout(r, 50));
        job = (await (await fetch(`${base}${location}`)).json()) as typeof job;
      }
      const wallMs = performance.now() - t0;
      const session = job.bundleId
        ? ((await (await fetch(`${base}/v1/bundles/${job.bundleId}/files/capture-session.json`)).json()) as CaptureSessionDocument)
        : null;
      const phases = session ? phasesOf(session) : [];
      const outside = wallMs - sumPhases(phases, [...IN_PAGE, 'browser-launch']);
      console.log(
        `${name.padEnd(22)} ${(wallMs / 1000).toFixed(2)} s (${job.state}), outside the page ${(outside / 1000).toFixed(2)} s (${loadAverage()}): ${phaseLine(phases.filter((p) => !IN_PAGE.includes(p.phase)))}`,
      );
    }
  } finally {
    await service.close();
  }
}

async function coldVersusWarm(out: string) {
  console.log('\n## Cold vs warm browser: the same workload on a fresh Chromium, then again on the same one');
  const manifest = await loadManifest(WORKLOADS[2]!);
  const rounds = 3;
  const cold: number[] = [];
  const warm: number[] = [];
  const coldBuild: number[] = [];
  const warmBuild: number[] = [];
  const buildOf = (j: JobFigures) => sumPhases(j.phases, ['graph-build', 'extremes', 'references']) / 1000;
  for (let i = 0; i < rounds; i++) {
    const runtime = new RenderRuntime(driverOptions);
    try {
      const c = await benchJob(runtime, manifest, out);
      const w = await benchJob(runtime, manifest, out);
      cold.push(c.wallMs / 1000);
      warm.push(w.wallMs / 1000);
      coldBuild.push(buildOf(c));
      warmBuild.push(buildOf(w));
    } finally {
      await runtime.close();
    }
  }
  const med = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)]!;
  console.log(
    `cold median ${med(cold).toFixed(2)} s, warm median ${med(warm).toFixed(2)} s, cold/warm ${(med(cold) / med(warm)).toFixed(2)}x (${rounds} interleaved rounds)`,
  );
  console.log(
    `graph build and first draws (pipeline compilation; extremes and references included): cold median ${med(coldBuild).toFixed(2)} s, warm median ${med(warmBuild).toFixed(2)} s`,
  );
}

/** The cheapest real job: aurora-slab at 32x18, 8 vs 16 steps, 2-4 samples, no warm-up. */
async function cheapestBody(): Promise<string> {
  const manifest = JSON.parse(await readFile(WORKLOADS[2]!, 'utf8')) as Record<string, Record<string, unknown>>;
  manifest.resolution = { width: 32, height: 18, dpr: 1 };
  manifest.graph = { ...manifest.graph, steps: 8, referenceSteps: [16] };
  manifest.framePolicy = { ...manifest.framePolicy, warmupFrames: 0, minSamples: 2, maxSamples: 4 };
  return JSON.stringify(manifest);
}

/** Jobs in the soak; a shorter soak for a quick look: RENDER_EVIDENCE_BENCH_SOAK_JOBS=200. */
const SOAK_JOBS = Number(process.env.RENDER_EVIDENCE_BENCH_SOAK_JOBS ?? 1000);

/** A section that drives its own browser, closed whatever the section throws. */
async function withRuntime(section: (runtime: RenderRuntime) => Promise<unknown>): Promise<void> {
  const runtime = new RenderRuntime(driverOptions);
  try {
    await section(runtime);
  } finally {
    await runtime.close();
  }
}

const out = await mkdtemp(path.join(os.tmpdir(), 're-bench-out-'));
const SECTIONS: Record<string, () => Promise<void>> = {
  claims: async () => {
    console.log('\n## Claims coverage (claims/<skill>.json)');
    for (const ledger of await loadLedgers()) console.log(`${ledger.skill.padEnd(34)} ${coverageLine(ledger)}`);
  },
  // Every shipped gate with the tests that make it FAIL (tests/falsifiers); the last line counts those with none.
  falsifiability: async () => {
    console.log('\n## Falsifiability: every gate of every shipped workload and the test that makes it FAIL');
    const lines = formatListing(falsifiabilityListing());
    for (const line of lines.filter((l) => l.includes('0 (no falsifying test)'))) console.log(line);
    console.log(lines.at(-1));
  },
  harness: () => harnessEfficiency(out),
  gtao: () => peerSizedGtao(out),
  post: () => postToBundle(),
  cold: () => coldVersusWarm(out),
  trade: () => withRuntime((runtime) => measurementTrade(runtime, out)),
  aa: () => withRuntime((runtime) => aaCalibration(runtime, out)),
  soak: async () => soak(http, await cheapestBody(), SOAK_JOBS),
  workers: async () => workerThroughput(http, await cheapestBody(), 40),
  dashboard: () => dashboardScale(config, http, driverOptions),
};
// `npm run bench -- harness gtao` runs those sections only; no argument runs them all, in this order.
const chosen = process.argv.slice(2);
const unknown = chosen.filter((c) => !(c in SECTIONS));
if (unknown.length > 0) throw new Error(`unknown bench section(s) ${unknown.join(', ')}: choose from ${Object.keys(SECTIONS).join(', ')}`);
console.log(`# render-evidence bench (${os.cpus().length} cores, ${config.hardwareGpu ? 'hardware' : 'software'} GPU flags)`);
for (const [name, run] of Object.entries(SECTIONS)) if (chosen.length === 0 || chosen.includes(name)) await run();
