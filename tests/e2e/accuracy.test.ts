import { mkdir, mkdtemp, readdir, readFile, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { FEWEST_FRAMES } from '../helpers/cheap-workload.js';
import { runCli } from '../helpers/cli.js';
import { startService, type TestService, waitForJob } from '../helpers/service.js';
import { launchViewer } from '../helpers/viewer.js';

const tmp = (name: string) => mkdtemp(path.join(os.tmpdir(), `re-${name}-`));
const readJson = async <T = Record<string, unknown>>(file: string) => JSON.parse(await readFile(file, 'utf8')) as T;
const onlyBundle = async (out: string) => {
  const dirs = (await readdir(out, { withFileTypes: true })).filter((d) => d.isDirectory() && !d.name.startsWith('.'));
  expect(dirs).toHaveLength(1);
  return path.join(out, dirs[0]!.name);
};

interface Sweep {
  reference: { cacheKey: string; cacheHit: boolean };
  variants: { name: string; cost?: { ci?: unknown }; error?: { ci?: unknown }; paretoOptimal: boolean }[];
  recommendation: { variant: string | null; reason: string };
}

describe('speed against accuracy: a GTAO sweep (real Chromium)', () => {
  let svc: TestService;
  let bundleId: string;
  const cache = path.join(os.tmpdir(), `re-refcache-${process.pid}`);

  beforeAll(async () => {
    process.env.RENDER_EVIDENCE_REFERENCE_CACHE = cache;
    svc = await startService();
    const res = await fetch(`${svc.base}/v1/workloads`, {
      method: 'POST',
      body: await readFile('workloads/ao/gtao-sweep.json', 'utf8'),
      headers: { 'content-type': 'application/json' },
    });
    const job = await waitForJob(svc.base, ((await res.json()) as { location: string }).location, 180_000);
    expect(job.state, String(job.error)).toBe('succeeded');
    bundleId = job.bundleId as string;
  }, 240_000);
  afterAll(async () => {
    await svc?.close();
    delete process.env.RENDER_EVIDENCE_REFERENCE_CACHE;
  });

  it('gives every variant a paired cost and an error, both with CIs, a Pareto split and a recommendation', async () => {
    const sweep = (await (await fetch(`${svc.base}/v1/bundles/${bundleId}/files/sweep-results.json`)).json()) as Sweep;
    expect(sweep.variants).toHaveLength(12);
    for (const v of sweep.variants) {
      expect(v.cost?.ci, v.name).toBeDefined();
      expect(v.error?.ci, v.name).toBeDefined();
    }
    expect(sweep.variants.some((v) => v.paretoOptimal)).toBe(true);
    expect(sweep.recommendation.variant).toMatch(/^v\d\d$/);
    expect(sweep.reference.cacheHit).toBe(false);
    const envelope = (await (await fetch(`${svc.base}/v1/bundles/${bundleId}/files/evidence-manifest.json`)).json()) as {
      images: { path: string; role: string }[];
    };
    const heat = envelope.images.filter((i) => i.role === 'sweep.error-heatmap').map((i) => i.path);
    expect(heat).toHaveLength(12);
    expect((await fetch(`${svc.base}/v1/bundles/${bundleId}/files/${heat[0]}`)).headers.get('content-type')).toBe('image/png');
  });

  it('shows the Pareto plot, the CIs and the recommendation on the dashboard', async () => {
    const browser = await launchViewer();
    try {
      const page = await browser.newPage();
      await page.setViewport({ width: 1100, height: 900 });
      await page.goto(`${svc.base}/bundles/${bundleId}`);
      const text = await page.evaluate(() => document.body.innerText);
      expect(text).toContain('Speed against accuracy');
      expect(text).toMatch(/Recommendation for error ≤ 0\.02: v\d\d/);
      const plot = await page.$eval('img.plot', (i) => ({
        ok: (i as HTMLImageElement).complete && (i as HTMLImageElement).naturalWidth > 0,
        alt: (i as HTMLImageElement).alt,
      }));
      expect(plot.ok).toBe(true);
      const rows = await page.$$eval('table[aria-labelledby="sweep"] tbody tr', (trs) => trs.length);
      expect(rows).toBe(12);
      await mkdir('test-artifacts', { recursive: true });
      await page.screenshot({ path: path.resolve('test-artifacts', 'dashboard-sweep.png'), fullPage: true });
    } finally {
      await browser.close();
    }
  });

  it('reuses the cached reference on the next run of the same inputs', async () => {
    // The reference's key is its own arm (graph, features, seed, size, sources, adapter): the variants
    // and the frame policy are not in it, so one variant at the fewest frames reruns the same reference.
    // The one kept is the 32-sample full-resolution tier its error gate reads (v12 of the full grid).
    const m = await readJson<{ sweep: { parameters: Record<string, number[]> }; gates: { metric: string }[] }>(
      'workloads/ao/gtao-sweep.json',
    );
    m.sweep.parameters = { samples: [32], resolutionScale: [1] };
    for (const g of m.gates) g.metric = g.metric.replace(/^sweep\.v12\./, 'sweep.v01.');
    const dir = await tmp('sweep-again');
    await writeFile(path.join(dir, 'gtao-sweep.json'), JSON.stringify({ ...m, framePolicy: FEWEST_FRAMES }));
    const out = path.join(dir, 'out');
    const r = await runCli(['run', path.join(dir, 'gtao-sweep.json'), '--out', out], { RENDER_EVIDENCE_REFERENCE_CACHE: cache });
    expect(r.code).toBe(0);
    const again = await readJson<Sweep>(path.join(await onlyBundle(out), 'sweep-results.json'));
    const first = (await (await fetch(`${svc.base}/v1/bundles/${bundleId}/files/sweep-results.json`)).json()) as Sweep;
    expect(again.reference.cacheHit).toBe(true);
    expect(again.reference.cacheKey).toBe(first.reference.cacheKey);
  }, 180_000);
});

describe('extremes and frame-policy presets', () => {
  it('gates every declared extreme at zero NaN/Inf and overflow, and reports the preset it sampled with', async () => {
    const dir = await tmp('extremes');
    const m = await readJson<Record<string, unknown>>('workloads/vfx/aurora-slab.json');
    // At 32x18 every gate still passes (exit 0); the preset and the extremes' gates need no larger render.
    m.resolution = { width: 32, height: 18, dpr: 1 };
    m.framePolicy = { mode: 'quick' };
    await writeFile(path.join(dir, 'aurora-quick.json'), JSON.stringify(m));
    const out = path.join(dir, 'out');
    const r = await runCli(['run', path.join(dir, 'aurora-quick.json'), '--out', out]);
    expect(r.code).toBe(0);
    const bundle = await onlyBundle(out);
    const gates = await readJson<{ gates: { id: string; verdict: string }[] }>(path.join(bundle, 'gates.json'));
    const extremes = gates.gates.filter((g) => g.id.startsWith('extreme-'));
    expect(extremes).toHaveLength(10);
    for (const g of extremes) expect(g.verdict, g.id).toBe('PASS');
    const perf = await readJson<{ framePolicy: { mode: string; maxSamples: { value: number } } }>(
      path.join(bundle, 'performance-envelope.json'),
    );
    expect(perf.framePolicy.mode).toBe('quick');
    expect(perf.framePolicy.maxSamples.value).toBe(40);
  }, 120_000);
});
