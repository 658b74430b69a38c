import { spawn, spawnSync } from 'node:child_process';
import { randomUUID } from 'node:crypto';
import { existsSync } from 'node:fs';
import { mkdir, mkdtemp, readdir, readFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { describe, expect, it } from 'vitest';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { Store } from '../../server/store/store.js';
import { cheapAuroraJob, longSamplingJob, postJson } from '../helpers/cheap-workload.js';
import { startService, type TestService, waitForJob } from '../helpers/service.js';

const manifest = (framePolicy: Record<string, number> = {}) => WorkloadManifest.parse(cheapAuroraJob(framePolicy));

/** Every job finished exactly once: one succeeded job per id, one indexed bundle and one folder per job, no temp folders. */
async function expectEachEndedOnce(svc: TestService, ids: string[]) {
  for (const id of ids) {
    const job = await waitForJob(svc.base, `/v1/jobs/${id}`);
    expect(job.state, `${id}: ${String(job.error)}`).toBe('succeeded');
    expect(
      svc.store.index.bundles().filter((b) => b.jobId === id),
      id,
    ).toHaveLength(1);
  }
  expect(svc.store.jobs.recent()).toHaveLength(ids.length);
  const folders = await readdir(svc.store.index.bundlesDir);
  expect(folders.filter((f) => f.startsWith('.tmp-'))).toEqual([]);
  expect(folders.sort()).toEqual(
    svc.store.index
      .bundles()
      .map((b) => b.id)
      .sort(),
  );
}

async function whenRunning(svc: TestService, id: string): Promise<void> {
  for (const deadline = Date.now() + 60_000; Date.now() < deadline; await new Promise((r) => setTimeout(r, 20))) {
    if (svc.store.jobs.job(id)?.message?.startsWith('sampling')) return;
  }
  throw new Error(`job ${id} never started sampling`);
}

describe('restarting the service with queued and running jobs (real Chromium)', () => {
  it('recovers a job whose worker died (expired lease) and runs the queued ones: none lost, each once, attempts counted', async () => {
    const dataDir = await mkdtemp(path.join(os.tmpdir(), 're-restart-'));
    // The state a killed process leaves: one job running under a lease nobody renews, two queued,
    // and a bundle folder the dead attempt renamed into place but never committed.
    const before = new Store(dataDir);
    const ids = [0, 1, 2].map(() => {
      const r = before.jobs.enqueue({
        id: randomUUID(),
        workloadId: 'aurora-slab',
        manifest: manifest(),
        requestDigest: 'sha256:x',
        lane: 'any',
        cap: 10,
      });
      return r.outcome === 'created' ? r.job.id : '';
    });
    const interrupted = before.jobs.claimNext('worker-of-a-dead-process', 1, ['any'])!.job;
    before.jobs.markWriting(interrupted.id, 'worker-of-a-dead-process', 'never-committed');
    await mkdir(path.join(before.index.bundlesDir, 'never-committed'));
    before.close();

    const svc = await startService({ dataDir });
    try {
      await expectEachEndedOnce(svc, ids);
      expect(svc.store.jobs.job(interrupted.id)!.attempts).toBe(2);
      for (const id of ids.filter((i) => i !== interrupted.id)) expect(svc.store.jobs.job(id)!.attempts).toBe(1);
      expect(existsSync(path.join(svc.store.index.bundlesDir, 'never-committed'))).toBe(false);
    } finally {
      await svc.close();
    }
  }, 120_000);

  it('requeues the running job on shutdown and a second service on the same data folder finishes all of them', async () => {
    const first = await startService();
    const ids: string[] = [];
    for (const body of [longSamplingJob(), cheapAuroraJob(), cheapAuroraJob()]) {
      const res = await postJson(first.base, body);
      ids.push(((await res.json()) as { jobId: string }).jobId);
    }
    await whenRunning(first, ids[0]!);
    // No grace: the running job is stopped at once and given back to the queue.
    await first.close(0);
    const stopped = new Store(first.dataDir);
    expect(stopped.jobs.recent().map((j) => j.state)).toEqual(['queued', 'queued', 'queued']);
    expect(stopped.jobs.job(ids[0]!)).toMatchObject({ attempts: 0, message: expect.stringMatching(/service stopped/) });
    stopped.close();

    const second = await startService({ dataDir: first.dataDir });
    try {
      await expectEachEndedOnce(second, ids);
      for (const id of ids) expect(second.store.jobs.job(id)!.attempts).toBe(1);
    } finally {
      await second.close();
    }
  }, 120_000);
});

describe('leases between two services on one data folder', () => {
  it("keeps a live worker's job: its heartbeat renews the lease while the other service's sweeper runs", async () => {
    // The heartbeat renews every leaseMs/3, so the job survives event-loop stalls of up to 2/3 of a
    // lease (1 s): a loaded 2-core machine stalls a 300 ms lease's worker past its 200 ms margin.
    const leaseMs = 1500;
    const worker = await startService({ leaseMs });
    // The second service sweeps for expired leases every leaseMs/2 but runs nothing itself.
    const watcher = await startService({ dataDir: worker.dataDir, leaseMs, worker: false });
    try {
      // Sampling (6 s) outlasts the wait below: two leases, so the first lease expired and was renewed.
      const { jobId } = (await (await postJson(worker.base, longSamplingJob(6))).json()) as { jobId: string };
      await whenRunning(worker, jobId);
      await new Promise((r) => setTimeout(r, 2 * leaseMs));
      expect(watcher.store.jobs.job(jobId)).toMatchObject({ state: 'running', attempts: 1 });
      const job = await waitForJob(worker.base, `/v1/jobs/${jobId}`);
      expect(job, String(job.error)).toMatchObject({ state: 'succeeded', attempts: 1 });
    } finally {
      await watcher.close();
      await worker.close();
    }
  }, 60_000);
});

/** The Chromium profile folders named on the command lines of processes, by pid. */
async function chromiumProfiles(): Promise<Map<number, string>> {
  const found = new Map<number, string>();
  for (const pid of (await readdir('/proc')).filter((e) => /^\d+$/.test(e))) {
    const cmdline = await readFile(`/proc/${pid}/cmdline`, 'utf8').catch(() => '');
    const dir = /--user-data-dir=([^\0]*re-chromium-profile-[^\0]*)/.exec(cmdline)?.[1];
    if (dir) found.set(Number(pid), dir);
  }
  return found;
}

/** The profile folder a launcher leaves when it is SIGKILLed after creating it (no close, no cleanup). */
function profileOfKilledLauncher(): string {
  const script = `import('./dist/server/browser/profile-folders.js').then((m) => m.createProfile()).then((dir) => {
    process.stdout.write(dir, () => process.kill(process.pid, 'SIGKILL'));
  });`;
  const run = spawnSync(process.execPath, ['-e', script], { encoding: 'utf8' });
  expect(run.signal).toBe('SIGKILL');
  return run.stdout;
}

describe('render-evidence serve on SIGTERM', () => {
  it("requeues the running job after the grace period, exits 0, closes Chromium and removes its profile, and a killed launcher's", async () => {
    const dataDir = await mkdtemp(path.join(os.tmpdir(), 're-serve-'));
    const orphan = profileOfKilledLauncher();
    expect(existsSync(orphan)).toBe(true);
    const before = new Set((await chromiumProfiles()).values());
    const child = spawn(process.execPath, [path.resolve('bin/render-evidence.js'), 'serve', '--port', '0', '--data', dataDir], {
      env: { ...process.env, RENDER_EVIDENCE_SHUTDOWN_GRACE_MS: '0' },
      stdio: ['ignore', 'pipe', 'pipe'],
    });
    const exited = new Promise<number | null>((resolve) => child.on('close', resolve));
    let log = '';
    const base = await new Promise<string>((resolve, reject) => {
      child.stdout.on('data', (d: Buffer) => {
        log += d.toString();
        const at = /Server listening at (http:\/\/127\.0\.0\.1:\d+)/.exec(log)?.[1];
        if (at) resolve(at);
      });
      child.on('close', () => reject(new Error(`serve exited early: ${log}`)));
    });
    const { jobId } = (await (await postJson(base, longSamplingJob())).json()) as { jobId: string };
    let profile: string | undefined;
    for (let i = 0; i < 300 && !profile; i++) {
      const job = (await (await fetch(`${base}/v1/jobs/${jobId}`)).json()) as { message: string | null };
      if (job.message?.startsWith('sampling')) profile = [...(await chromiumProfiles()).values()].find((d) => !before.has(d));
      else await new Promise((r) => setTimeout(r, 50));
    }
    expect(profile, 'the job never reached sampling in a browser of its own').toBeDefined();
    child.kill('SIGTERM');
    expect(await exited).toBe(0);
    expect(log).toMatch(/"why":"shutdown"/);
    expect([...(await chromiumProfiles()).values()]).not.toContain(profile);
    expect(existsSync(profile!)).toBe(false);
    // Its first launch removed the folder the killed launcher could not.
    expect(existsSync(orphan)).toBe(false);
    const store = new Store(dataDir);
    expect(store.jobs.job(jobId)).toMatchObject({ state: 'queued', attempts: 0, message: expect.stringMatching(/service stopped/) });
    store.close();
  }, 60_000);
});

describe('cancelling jobs', () => {
  it('cancels a queued job (it never runs) and a running one (page closed, no bundle), and the next job runs', async () => {
    const svc = await startService();
    try {
      const running = (await (await postJson(svc.base, longSamplingJob())).json()) as { jobId: string; location: string };
      const queued = (await (await postJson(svc.base, cheapAuroraJob())).json()) as { jobId: string; location: string };
      await whenRunning(svc, running.jobId);
      for (const { jobId } of [queued, running]) {
        const res = await fetch(`${svc.base}/v1/jobs/${jobId}`, { method: 'DELETE' });
        expect(res.status).toBe(200);
        expect(await res.json()).toMatchObject({ id: jobId, state: 'cancelled', errorKind: 'cancelled' });
      }
      const next = await waitForJob(
        svc.base,
        ((await (await postJson(svc.base, cheapAuroraJob())).json()) as { location: string }).location,
      );
      expect(next.state, String(next.error)).toBe('succeeded');
      for (const { jobId } of [queued, running]) expect(svc.store.jobs.job(jobId)).toMatchObject({ state: 'cancelled', bundleId: null });
      expect(svc.store.jobs.job(queued.jobId)!.attempts).toBe(0);
      expect(svc.store.index.bundles().map((b) => b.jobId)).toEqual([next.id]);
      expect((await readdir(svc.store.index.bundlesDir)).filter((f) => f.startsWith('.tmp-'))).toEqual([]);
      expect((await fetch(`${svc.base}/v1/jobs/${running.jobId}`, { method: 'DELETE' })).status).toBe(409);
      expect((await fetch(`${svc.base}/v1/jobs/${randomUUID()}`, { method: 'DELETE' })).status).toBe(404);
    } finally {
      await svc.close();
    }
  }, 120_000);
});
