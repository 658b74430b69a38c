import { existsSync } from 'node:fs';
import { readdir } from 'node:fs/promises';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { cheapAuroraJob, longSamplingJob, postJson } from '../helpers/cheap-workload.js';
import { startService, type TestService, waitForJob } from '../helpers/service.js';

const submit = async (svc: TestService, body: unknown) => {
  const res = await postJson(svc.base, body);
  expect(res.status).toBe(202);
  return (await res.json()) as { jobId: string; location: string };
};

/** Resolve once the job reports sampling progress on attempt `attempt` (progress is written to the store before each sampling block). */
async function whenSampling(svc: TestService, jobId: string, attempt: number): Promise<void> {
  const deadline = Date.now() + 60_000;
  while (Date.now() < deadline) {
    const job = svc.store.jobs.job(jobId)!;
    if (job.state === 'running' && job.attempts === attempt && job.message?.startsWith('sampling')) return;
    await new Promise((r) => setTimeout(r, 20));
  }
  throw new Error(`job ${jobId} never reached sampling on attempt ${attempt}`);
}

function killBrowser(svc: TestService): { pid: number; profileDir: string } {
  const browser = svc.runtime.browserProcess();
  if (!browser?.pid) throw new Error('no browser process to kill');
  process.kill(browser.pid, 'SIGKILL');
  return { pid: browser.pid, profileDir: browser.profileDir };
}

const leftovers = async (svc: TestService) => (await readdir(svc.store.index.bundlesDir)).filter((d) => d.startsWith('.tmp-'));

describe('Chromium killed in the middle of a job (real Chromium, SIGKILL by pid)', () => {
  let svc: TestService;
  beforeAll(async () => {
    svc = await startService();
  });
  afterAll(async () => svc.close());

  it('relaunches the browser and retries the job, which completes; the service keeps serving', async () => {
    const { jobId, location } = await submit(svc, longSamplingJob());
    await whenSampling(svc, jobId, 1);
    const killed = killBrowser(svc);
    expect((await fetch(`${svc.base}/healthz`)).status).toBe(200);
    const job = await waitForJob(svc.base, location);
    expect(job, String(job.error)).toMatchObject({ state: 'succeeded', attempts: 2 });
    expect(svc.runtime.browserProcess()!.pid).not.toBe(killed.pid);
    // The killed browser's profile folder went with it.
    expect(existsSync(killed.profileDir)).toBe(false);
    expect(await leftovers(svc)).toEqual([]);
    expect(svc.store.index.bundles().filter((b) => b.jobId === jobId)).toHaveLength(1);
  }, 120_000);

  it('fails the job with the reason when the browser dies again on its retry, and the next job runs', async () => {
    const { jobId, location } = await submit(svc, longSamplingJob());
    await whenSampling(svc, jobId, 1);
    killBrowser(svc);
    await whenSampling(svc, jobId, 2);
    killBrowser(svc);
    const job = await waitForJob(svc.base, location);
    expect(job).toMatchObject({ state: 'failed', attempts: 2, errorKind: 'browser-gone', bundleId: null });
    expect(job.error).toMatch(/^browser-gone on attempt 2 of 2: browser gone during page call/);
    expect(await leftovers(svc)).toEqual([]);
    const next = await waitForJob(svc.base, (await submit(svc, cheapAuroraJob())).location);
    expect(next.state, String(next.error)).toBe('succeeded');
  }, 120_000);
});

describe('WebGPU device lost during a job (test hook: harness.loseDevice() after build)', () => {
  let svc: TestService;
  beforeAll(async () => {
    svc = await startService({ testFault: { action: 'lose-device', times: 1 } });
  });
  afterAll(async () => svc.close());

  it('records the loss in the failed job, recreates the browser, and runs the next job', async () => {
    const lost = await waitForJob(svc.base, (await submit(svc, cheapAuroraJob())).location);
    expect(lost).toMatchObject({ state: 'failed', errorKind: 'device-lost', attempts: 1, bundleId: null });
    expect(lost.error).toMatch(/device lost/i);
    expect(svc.runtime.launches).toBe(1);
    const next = await waitForJob(svc.base, (await submit(svc, cheapAuroraJob())).location);
    expect(next.state, String(next.error)).toBe('succeeded');
    expect(svc.runtime.launches).toBe(2);
  }, 120_000);
});

describe('a page that never returns (test hook: endless loop on the page after build)', () => {
  let svc: TestService;
  beforeAll(async () => {
    svc = await startService({ pageCallTimeoutMs: 6_000, testFault: { action: 'hang-page', times: 1 } });
  });
  afterAll(async () => svc.close());

  it('hits the page-call timeout, kills the page, fails the job with "timeout", and runs the next job', async () => {
    const hung = await waitForJob(svc.base, (await submit(svc, cheapAuroraJob())).location);
    expect(hung).toMatchObject({ state: 'failed', errorKind: 'timeout', bundleId: null });
    expect(hung.error).toMatch(/^timeout: page call \w+ exceeded 6000 ms/);
    const next = await waitForJob(svc.base, (await submit(svc, cheapAuroraJob())).location);
    expect(next.state, String(next.error)).toBe('succeeded');
    expect(svc.runtime.launches).toBe(2);
  }, 120_000);
});

describe('browser lifecycle', () => {
  let svc: TestService;
  beforeAll(async () => {
    svc = await startService({ browserRecycleJobs: 2 });
  });
  afterAll(async () => svc.close());

  it('recycles Chromium every N jobs and removes each profile folder it launched with', async () => {
    const profiles = new Set<string>();
    for (let i = 0; i < 3; i++) {
      const job = await waitForJob(svc.base, (await submit(svc, cheapAuroraJob())).location);
      expect(job.state, String(job.error)).toBe('succeeded');
      profiles.add(svc.runtime.browserProcess()!.profileDir);
    }
    expect(svc.runtime.launches).toBe(2);
    const [first, second] = [...profiles];
    expect(existsSync(first!)).toBe(false);
    expect(existsSync(second!)).toBe(true);
    const health = (await (await fetch(`${svc.base}/healthz`)).json()) as {
      browser: { launches: number; jobsOnThisBrowser: number; recycleAfterJobs: number };
    };
    expect(health.browser).toMatchObject({ launches: 2, jobsOnThisBrowser: 1, recycleAfterJobs: 2 });
    await svc.runtime.close();
    expect(existsSync(second!)).toBe(false);
  }, 120_000);
});
