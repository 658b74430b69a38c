import { mkdir, mkdtemp, readFile, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import type { Browser, Page } from 'puppeteer-core';
import * as tar from 'tar';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { cheapAurora, FEWEST_FRAMES, postJson } from '../helpers/cheap-workload.js';
import { startService, type TestService, waitForJob } from '../helpers/service.js';
import { launchViewer } from '../helpers/viewer.js';

const ARTIFACTS = path.resolve('test-artifacts');

describe('dashboard in real headless Chromium', () => {
  let svc: TestService;
  let browser: Browser;
  const run = async (body: unknown) => {
    const res = await postJson(svc.base, body);
    const job = await waitForJob(svc.base, ((await res.json()) as { location: string }).location);
    return job.bundleId as string;
  };
  const open = async (url: string, width = 1100): Promise<Page> => {
    const page = await browser.newPage();
    await page.setViewport({ width, height: 800 });
    await page.goto(`${svc.base}${url}`);
    return page;
  };
  const text = (page: Page) => page.evaluate(() => document.body.innerText);
  let auroraRuns: string[] = [];

  beforeAll(async () => {
    await mkdir(ARTIFACTS, { recursive: true });
    svc = await startService();
    await run(await readFile('workloads/ao/gtao-wall-receiver.json', 'utf8'));
    // A materials row for the skill filter; its extremes' renders and a long sampling phase are read by no page here.
    const { extremes: _extremes, ...plate } = JSON.parse(await readFile('workloads/materials/gold-walnut-plate.json', 'utf8')) as Record<
      string,
      unknown
    >;
    await run({ ...plate, framePolicy: FEWEST_FRAMES });
    auroraRuns = [await run(cheapAurora()), await run(cheapAurora())];
    browser = await launchViewer();
  }, 300_000);
  afterAll(async () => {
    await browser?.close();
    await svc?.close();
  });

  it('shows every workload as a row with verdicts, gate counts, adapter and a trend, and filters by skill', async () => {
    const page = await open('/');
    const t = await text(page);
    for (const w of ['gtao-wall-receiver', 'gold-walnut-plate', 'aurora-slab']) expect(t).toContain(w);
    expect(t).toMatch(/3 of 3 workload\(s\)/);
    expect(t).toMatch(/software/);
    expect(t).toMatch(/performanceCompliance: NOT CLAIMED/);
    expect(t).toMatch(/\d+ passed, \d+ failed, \d+ insufficient/);
    expect(await page.$$eval('svg.trend', (s) => s.length)).toBe(3);
    // Every control is labelled (keyboard and screen-reader users reach them by name).
    const unlabelled = await page.$$eval(
      'select, button',
      (els) => els.filter((e) => !(e.closest('label') || e.textContent?.trim() || e.getAttribute('aria-label'))).length,
    );
    expect(unlabelled).toBe(0);
    await page.screenshot({ path: path.join(ARTIFACTS, 'dashboard-overview.png'), fullPage: true });
    await page.select('select[name="skill"]', 'threejs-procedural-materials');
    await Promise.all([page.waitForNavigation(), page.click('form.filters button')]);
    const filtered = await text(page);
    expect(filtered).toMatch(/1 of 3 workload\(s\)/);
    expect(filtered).toContain('gold-walnut-plate');
    expect(filtered).not.toContain('gtao-wall-receiver');
    await page.screenshot({ path: path.join(ARTIFACTS, 'dashboard-overview-filtered.png'), fullPage: true });
    await page.setViewport({ width: 390, height: 800 });
    await page.goto(`${svc.base}/`);
    await page.screenshot({ path: path.join(ARTIFACTS, 'dashboard-overview-phone.png'), fullPage: true });
    await page.close();
  });

  it("shows a skill's claims coverage with the latest verdict of each answering gate", async () => {
    const overview = await open('/');
    await Promise.all([overview.waitForNavigation(), overview.click('a[href="/coverage/threejs-ambient-contact-shading"]')]);
    const t = await text(overview);
    expect(t).toMatch(/gated \d+ \/ hardware-only \d+ \/ not-gated \d+ of \d+/);
    const row = await overview.$eval('tr#samples-16-36-taps', (r) => (r as HTMLElement).innerText);
    expect(row).toMatch(/gtao-wall-receiver \/ taps-per-pixel\s+PASS/);
    expect(await overview.$eval('tr#bias-render-from-meters', (r) => (r as HTMLElement).innerText)).toContain('not-gated');
    expect(t).toContain('not run yet');
    expect((await fetch(`${svc.base}/coverage/no-such-skill`)).status).toBe(404);
  });

  it('opens a workload history with per-gate trends and compares two runs side by side', async () => {
    const page = await open('/workloads/aurora-slab');
    const t = await text(page);
    expect(t).toContain('2 run(s)');
    expect(await page.$$eval('.trends svg.trend', (s) => s.length)).toBeGreaterThan(3);
    await page.screenshot({ path: path.join(ARTIFACTS, 'dashboard-workload.png'), fullPage: true });
    await Promise.all([page.waitForNavigation(), page.click('form[action="/compare"] button[type="submit"]')]);
    expect(page.url()).toContain(`a=${encodeURIComponent(auroraRuns[0]!)}`);
    const c = await text(page);
    expect(c).toContain('Compare two runs');
    expect(c).toContain('mean-radiance-step-independent');
    const rows = await page.$$eval('table[aria-labelledby="gate-diff"] tbody tr', (trs) => trs.length);
    expect(rows).toBeGreaterThan(5);
    const images = await page.$$eval('img', (imgs) => imgs.map((i) => ({ ok: i.complete && i.naturalWidth > 0, alt: i.alt })));
    expect(images.map((i) => i.alt)).toEqual([
      'A: images/main.hdr.png',
      'B: images/main.hdr.png',
      expect.stringContaining('heat map of main.hdr'),
    ]);
    for (const img of images) expect(img.ok, img.alt).toBe(true);
    await page.screenshot({ path: path.join(ARTIFACTS, 'dashboard-compare.png'), fullPage: true });
    await page.close();
  });

  it('approves a baseline from the dashboard; the later run links its difference to it', async () => {
    const page = await open('/workloads/aurora-slab');
    await Promise.all([page.waitForNavigation(), page.click(`button.approve[data-bundle="${auroraRuns[0]}"]`)]);
    expect(await text(page)).toMatch(/baseline/);
    const api = (await (await fetch(`${svc.base}/v1/workloads/aurora-slab/baseline`)).json()) as { bundleId: string };
    expect(api.bundleId).toBe(auroraRuns[0]);
    await page.goto(`${svc.base}/bundles/${encodeURIComponent(auroraRuns[1]!)}`);
    expect(
      await page.$(`a[href="/compare?a=${encodeURIComponent(auroraRuns[0]!)}&b=${encodeURIComponent(auroraRuns[1]!)}"]`),
    ).not.toBeNull();
    expect(
      (
        await fetch(`${svc.base}/v1/workloads/aurora-slab/baseline`, {
          method: 'POST',
          body: JSON.stringify({ bundleId: 'nope' }),
          headers: { 'content-type': 'application/json' },
        })
      ).status,
    ).toBe(404);
    await page.close();
  });

  it('shows a running job live and its new run without a reload', async () => {
    const page = await open('/');
    await page.evaluate(() => ((window as unknown as { marker: number }).marker = 1));
    const res = await postJson(svc.base, cheapAurora({ minSamples: 120, maxSamples: 120 }));
    expect(res.status).toBe(202);
    await page.waitForFunction(() => document.getElementById('live')!.innerText.includes('aurora-slab'), { timeout: 60_000 });
    await page.screenshot({ path: path.join(ARTIFACTS, 'dashboard-live.png'), fullPage: true });
    await page.waitForFunction(() => document.body.innerText.includes('3 run(s)'), { timeout: 120_000 });
    expect(await page.evaluate(() => (window as unknown as { marker?: number }).marker)).toBe(1);
    expect(await page.$eval('#live', (l) => (l as HTMLElement).innerText)).toContain('No running or queued jobs');
    await page.close();
  }, 180_000);

  it('shows a bundle page with its gates table, timing, images, and downloads the whole bundle', async () => {
    const page = await open('/');
    await Promise.all([page.waitForNavigation(), page.click('a[href^="/bundles/gtao-wall-receiver"]')]);
    const headers = await page.$$eval('table[aria-labelledby="gates"] thead th', (ths) => ths.map((t) => t.textContent));
    expect(headers).toEqual(['Gate', 'Metric', 'Value', 'Label', 'Threshold', 'Verdict']);
    const t = await text(page);
    expect(t).toContain('taps-per-pixel');
    expect(t).toMatch(/36 depth taps \/ AO pixel/);
    expect(t).toContain('Integrity: verified');
    expect(t).toMatch(/delta-ao\s+ao − no-ao\s+[\d.]+ ms/);
    // Every arm's images are a toggle: open them all and every preview loads.
    expect(await page.$$eval('details', (d) => d.length)).toBeGreaterThanOrEqual(2);
    await page.$$eval('details', (ds) => ds.forEach((d) => ((d as HTMLDetailsElement).open = true)));
    await page.waitForFunction(() => [...document.images].every((i) => i.complete), { timeout: 30_000 });
    const images = await page.$$eval('img', (imgs) => imgs.map((i) => ({ ok: i.complete && i.naturalWidth > 0, alt: i.alt })));
    expect(images.length).toBeGreaterThanOrEqual(2);
    for (const img of images) expect(img.ok, img.alt).toBe(true);
    expect(t).toMatch(/Chromium flags\s+--enable-unsafe-webgpu/);
    expect(t).toMatch(/three\s+0\.185\.1/);
    expect(t).toMatch(/Measured by\s+worker \S+ on \S+, lane any; one worker: 1 paired timing comparison\(s\) interleave their arms/);
    expect(t).toMatch(/measured by worker \S+\./);
    expect(await page.$('svg.histogram')).not.toBeNull();
    expect(await page.$$eval('table[aria-labelledby="extremes"] tbody tr', (r) => r.length)).toBeGreaterThan(5);
    await page.screenshot({ path: path.join(ARTIFACTS, 'dashboard-bundle.png'), fullPage: true });
    await page.setViewport({ width: 390, height: 800 });
    await page.screenshot({ path: path.join(ARTIFACTS, 'dashboard-bundle-phone.png'), fullPage: true });

    const href = await page.$eval('a[download]', (a) => (a as HTMLAnchorElement).getAttribute('href')!);
    const archive = await fetch(`${svc.base}${href}`);
    expect(archive.headers.get('content-type')).toContain('gzip');
    const dir = await mkdtemp(path.join(os.tmpdir(), 're-archive-'));
    await writeFile(path.join(dir, 'b.tar.gz'), Buffer.from(await archive.arrayBuffer()));
    const entries: string[] = [];
    await tar.list({ file: path.join(dir, 'b.tar.gz'), onReadEntry: (e) => void entries.push(e.path) });
    expect(entries.some((e) => e.endsWith('/evidence-manifest.json'))).toBe(true);
    expect(entries.some((e) => e.endsWith('/gates.json'))).toBe(true);
    await page.close();
  });
});
