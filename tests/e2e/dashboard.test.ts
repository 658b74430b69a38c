import { mkdir, readFile } from 'node:fs/promises';
import path from 'node:path';
import puppeteer, { type Browser } from 'puppeteer-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { configFromEnv } from '../../server/config.js';
import { chromiumFlags } from '../../server/browser/chromium-flags.js';
import { startService, waitForJob, type TestService } from '../helpers/service.js';

const ARTIFACTS = path.resolve('test-artifacts');

describe('dashboard in real headless Chromium', () => {
  let svc: TestService;
  let browser: Browser;
  beforeAll(async () => {
    await mkdir(ARTIFACTS, { recursive: true });
    svc = await startService();
    for (const file of ['workloads/ao/gtao-wall-receiver.json', 'workloads/materials/gold-walnut-plate.json']) {
      const res = await fetch(`${svc.base}/v1/workloads`, { method: 'POST', body: await readFile(file, 'utf8'), headers: { 'content-type': 'application/json' } });
      await waitForJob(svc.base, ((await res.json()) as { location: string }).location);
    }
    browser = await puppeteer.launch({ executablePath: configFromEnv().chromePath, headless: true, args: chromiumFlags({ hardwareGpu: false, extra: [] }) });
  }, 240_000);
  afterAll(async () => {
    await browser?.close();
    await svc?.close();
  });

  it('lists bundles with workload, adapter class, claim verdicts and gate counts', async () => {
    const page = await browser.newPage();
    await page.setViewport({ width: 1100, height: 700 });
    await page.goto(`${svc.base}/`);
    const text = await page.evaluate(() => document.body.innerText);
    expect(text).toContain('gtao-wall-receiver');
    expect(text).toContain('gold-walnut-plate');
    expect(text).toMatch(/software/);
    expect(text).toMatch(/performanceCompliance: NOT CLAIMED/);
    expect(text).toMatch(/\d+ passed, 0 failed, \d+ insufficient/);
    await page.screenshot({ path: path.join(ARTIFACTS, 'dashboard-overview.png'), fullPage: true });
    await page.close();
  });

  it('shows a bundle page with its gates table, timing summary and loaded images', async () => {
    const page = await browser.newPage();
    await page.setViewport({ width: 1100, height: 800 });
    await page.goto(`${svc.base}/`);
    await Promise.all([page.waitForNavigation(), page.click('a[href^="/bundles/gtao-wall-receiver"]')]);
    const headers = await page.$$eval('table[aria-labelledby="gates"] thead th', (ths) => ths.map((t) => t.textContent));
    expect(headers).toEqual(['Gate', 'Metric', 'Value', 'Label', 'Threshold', 'Verdict']);
    const text = await page.evaluate(() => document.body.innerText);
    expect(text).toContain('taps-per-pixel');
    expect(text).toMatch(/36 depth taps \/ AO pixel/);
    expect(text).toContain('Integrity: verified');
    expect(text).toMatch(/delta-ao\s+ao − no-ao\s+[\d.]+ ms/);
    const images = await page.$$eval('img', (imgs) => imgs.map((i) => ({ ok: i.complete && i.naturalWidth > 0, alt: i.alt })));
    expect(images.length).toBeGreaterThanOrEqual(2);
    for (const img of images) expect(img.ok, img.alt).toBe(true);
    await page.screenshot({ path: path.join(ARTIFACTS, 'dashboard-bundle.png'), fullPage: true });
    await page.setViewport({ width: 390, height: 800 });
    await page.screenshot({ path: path.join(ARTIFACTS, 'dashboard-bundle-phone.png'), fullPage: true });
    await page.close();
  });
});
