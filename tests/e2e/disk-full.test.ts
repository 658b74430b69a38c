import { execFileSync } from 'node:child_process';
import { mkdtemp, readdir, rm, statfs, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { cheapAuroraJob, postJson } from '../helpers/cheap-workload.js';
import { expectConsistent } from '../helpers/consistency.js';
import { startService, type TestService, waitForJob } from '../helpers/service.js';

/**
 * The bundle path on a small tmpfs that the test fills up. Mounting needs root (tests run as root
 * here and in CI); elsewhere the test is skipped and says why.
 */
let mountDir: string | undefined;
let cannotMount: string | undefined;
let svc: TestService;

beforeAll(async () => {
  if (process.getuid?.() !== 0) {
    cannotMount = 'not root: mounting a small tmpfs for the bundle path needs root';
    return;
  }
  const dir = await mkdtemp(path.join(os.tmpdir(), 're-disk-full-'));
  try {
    execFileSync('mount', ['-t', 'tmpfs', '-o', 'size=4m', 'tmpfs', dir], { stdio: 'pipe' });
    mountDir = dir;
  } catch (err) {
    cannotMount = `mount -t tmpfs failed (${(err as { stderr?: Buffer }).stderr?.toString().trim() || String(err)}): no small filesystem to fill`;
    return;
  }
  svc = await startService({ bundlesDir: path.join(mountDir, 'bundles') });
});

afterAll(async () => {
  await svc?.close();
  if (mountDir) execFileSync('umount', [mountDir]);
  if (mountDir) await rm(mountDir, { recursive: true, force: true });
});

const submit = async (seed: number) => {
  const res = await postJson(svc.base, { ...cheapAuroraJob(), seed });
  expect(res.status).toBe(202);
  return (await res.json()) as { jobId: string; location: string };
};

describe('the bundle path runs out of space (tmpfs, real Chromium)', () => {
  it('fails the job naming "no space left", removes the partial bundle, keeps queue and index consistent, and keeps serving', async (ctx) => {
    if (cannotMount) ctx.skip(cannotMount);
    const bundlesDir = path.join(mountDir!, 'bundles');
    const first = await submit(1);
    const written = await waitForJob(svc.base, first.location);
    expect(written.state, String(written.error)).toBe('succeeded');

    // Leave less room than a bundle needs.
    const fs = await statfs(mountDir!);
    const filler = path.join(mountDir!, 'filler');
    await writeFile(filler, Buffer.alloc(Math.max(0, fs.bavail * fs.bsize - 32 * 1024)));
    const full = await submit(2);
    const failed = await waitForJob(svc.base, full.location);
    expect(failed).toMatchObject({ state: 'failed', errorKind: 'no-space', bundleId: null, attempts: 1 });
    expect(failed.error).toMatch(/^no space left on the bundle path: ENOSPC/);
    expect((await readdir(bundlesDir)).sort()).toEqual([written.bundleId]);

    // Reads go on: the index, the bundle written before (re-verified), health, the dashboard.
    expect(((await (await fetch(`${svc.base}/v1/bundles`)).json()) as { id: string }[]).map((b) => b.id)).toEqual([written.bundleId]);
    const detail = await fetch(`${svc.base}/v1/bundles/${String(written.bundleId)}`);
    expect(detail.status).toBe(200);
    expect(((await detail.json()) as { corrupt: boolean }).corrupt).toBe(false);
    expect((await fetch(`${svc.base}/healthz`)).status).toBe(200);
    expect((await fetch(`${svc.base}/`)).status).toBe(200);

    // Space back: the next job succeeds without a restart.
    await rm(filler);
    const after = await waitForJob(svc.base, (await submit(3)).location);
    expect(after.state, String(after.error)).toBe('succeeded');
    await expectConsistent(svc.base, bundlesDir, [first.jobId, full.jobId, String(after.id)], 10_000, /^no space left/);
  }, 120_000);
});
