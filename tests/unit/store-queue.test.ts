import { mkdtempSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import Database from 'libsql';
import { afterEach, describe, expect, it } from 'vitest';
import type { BundleSummary } from '../../schemas/api.js';
import { Store } from '../../server/store/store.js';

const opened: Store[] = [];
const fresh = (dir = mkdtempSync(path.join(os.tmpdir(), 're-store-'))) => {
  const s = new Store(dir);
  opened.push(s);
  return s;
};
// Closing twice is harmless; some tests close early to reopen the folder.
afterEach(() => {
  for (const s of opened.splice(0)) s.close();
});

let n = 0;
const job = (over: Partial<{ key: string; digest: string; cap: number }> = {}) => ({
  id: `00000000-0000-4000-8000-${String(++n).padStart(12, '0')}`,
  workloadId: 'w',
  manifest: { n },
  requestDigest: over.digest ?? 'sha256:a',
  idempotencyKey: over.key,
  cap: over.cap ?? 100,
  lane: 'any',
});
const summary = (id: string, jobId: string): BundleSummary => ({
  id,
  workloadId: 'w',
  skill: 's',
  title: 't',
  createdAt: new Date().toISOString(),
  adapterClass: 'software',
  adapter: 'a',
  claimVerdicts: {} as BundleSummary['claimVerdicts'],
  gates: { passed: 0, failed: 0, insufficient: 0 },
  gatePoints: [],
  baseline: false,
  jobId,
  workerId: null,
});

describe('the job table as a durable queue', () => {
  it('keeps queued jobs across a reopen of the same data folder, in order', () => {
    const a = fresh();
    const first = a.jobs.enqueue(job());
    const second = a.jobs.enqueue(job());
    a.close();
    const b = fresh(a.dataDir);
    expect(b.jobs.countByState('queued')).toBe(2);
    expect(b.jobs.claimNext('w1', 1000, ['any'])!.job.id).toBe(first.outcome === 'created' ? first.job.id : '');
    expect(b.jobs.claimNext('w1', 1000, ['any'])!.job.id).toBe(second.outcome === 'created' ? second.job.id : '');
  });

  it('replays a key with the same body, refuses it with another, and does not count replays against the cap', () => {
    const s = fresh();
    const created = s.jobs.enqueue(job({ key: 'k1', cap: 1 }));
    expect(created.outcome).toBe('created');
    const replay = s.jobs.enqueue(job({ key: 'k1', cap: 1 }));
    expect(replay).toMatchObject({ outcome: 'replayed', job: { id: created.outcome === 'created' ? created.job.id : '' } });
    expect(s.jobs.enqueue(job({ key: 'k1', digest: 'sha256:b', cap: 1 })).outcome).toBe('key-conflict');
    expect(s.jobs.enqueue(job({ key: 'k2', cap: 1 }))).toEqual({ outcome: 'full', depth: 1 });
    expect(s.jobs.recent()).toHaveLength(1);
  });

  it('requeues a job whose lease expired with its attempt count, then fails it at the bound', () => {
    const s = fresh();
    s.jobs.enqueue(job());
    const { job: j } = s.jobs.claimNext('dead-worker', 1, ['any'])!;
    expect(s.jobs.requeueExpired(2, ['me'], Date.now() + 10)).toEqual({ requeued: [j.id], failed: [] });
    expect(s.jobs.job(j.id)).toMatchObject({
      state: 'queued',
      attempts: 1,
      message: expect.stringMatching(/lease expired during attempt 1 of 2/),
    });
    s.jobs.claimNext('dead-again', 1, ['any']);
    expect(s.jobs.requeueExpired(2, ['me'], Date.now() + 10)).toEqual({ requeued: [], failed: [j.id] });
    expect(s.jobs.job(j.id)).toMatchObject({
      state: 'failed',
      attempts: 2,
      errorKind: 'stalled',
      error: expect.stringMatching(/^stalled: .*attempt 2 of 2/),
    });
  });

  it("leaves a live lease and the caller's own jobs alone", () => {
    const s = fresh();
    s.jobs.enqueue(job());
    s.jobs.enqueue(job());
    const live = s.jobs.claimNext('other', 60_000, ['any'])!.job;
    const mine = s.jobs.claimNext('me', 1, ['any'])!.job;
    expect(s.jobs.requeueExpired(2, ['me'], Date.now() + 10)).toEqual({ requeued: [], failed: [] });
    expect(s.jobs.renewLease(live.id, 'other', 1000)).toBe(true);
    expect(s.jobs.renewLease(live.id, 'me', 1000)).toBe(false);
    expect(s.jobs.job(mine.id)!.state).toBe('running');
  });

  it('retries an interrupted job once, then fails it with the reason', () => {
    const s = fresh();
    s.jobs.enqueue(job());
    const { job: j } = s.jobs.claimNext('w', 1000, ['any'])!;
    const crash = { kind: 'browser-gone', reason: 'Target closed' };
    expect(s.jobs.retryOrFail(j.id, 'w', 2, crash)).toBe('requeued');
    s.jobs.claimNext('w', 1000, ['any']);
    expect(s.jobs.retryOrFail(j.id, 'w', 2, crash)).toBe('failed');
    expect(s.jobs.job(j.id)).toMatchObject({
      state: 'failed',
      attempts: 2,
      errorKind: 'browser-gone',
      error: 'browser-gone on attempt 2 of 2: Target closed',
    });
  });

  it('does not let a cancelled job commit, and gives back the start of a released one', () => {
    const s = fresh();
    s.jobs.enqueue(job());
    s.jobs.enqueue(job());
    const a = s.jobs.claimNext('w', 1000, ['any'])!.job;
    expect(s.jobs.cancel(a.id)).toMatchObject({ outcome: 'cancelled', was: 'running', job: { state: 'cancelled' } });
    expect(s.jobs.markWriting(a.id, 'w', 'b1')).toBe(false);
    expect(s.jobs.succeed(a.id, 'w', summary('b1', a.id))).toBe(false);
    expect(s.index.bundles()).toEqual([]);
    expect(s.jobs.cancel(a.id).outcome).toBe('finished');
    expect(s.jobs.cancel('00000000-0000-4000-8000-999999999999').outcome).toBe('missing');
    const b = s.jobs.claimNext('w', 1000, ['any'])!.job;
    expect(s.jobs.release(b.id, 'w')).toBe(true);
    expect(s.jobs.job(b.id)).toMatchObject({ state: 'queued', attempts: 0 });
  });

  it('lists a bundle renamed into place but never committed once its job is no longer running', () => {
    const s = fresh();
    s.jobs.enqueue(job());
    const j = s.jobs.claimNext('dead', 1, ['any'])!.job;
    expect(s.jobs.markWriting(j.id, 'dead', 'orphan')).toBe(true);
    expect(s.jobs.uncommittedBundles()).toEqual([]);
    s.jobs.requeueExpired(2, ['me'], Date.now() + 10);
    expect(s.jobs.uncommittedBundles()).toEqual([{ jobId: j.id, bundleId: 'orphan' }]);
    s.jobs.forgetUncommittedBundle('orphan');
    expect(s.jobs.uncommittedBundles()).toEqual([]);
  });

  it('keeps listing a dead attempt’s bundle after the retry claimed the job and wrote its own, until the retry commits', () => {
    const s = fresh();
    s.jobs.enqueue(job());
    const j = s.jobs.claimNext('dead', 1, ['any'])!.job;
    s.jobs.markWriting(j.id, 'dead', 'first-attempt');
    s.jobs.requeueExpired(2, [], Date.now() + 10);
    // The retry is claimed before any sweep removed the first attempt's folder.
    s.jobs.claimNext('live', 60_000, ['any']);
    expect(s.jobs.markWriting(j.id, 'live', 'second-attempt')).toBe(true);
    expect(s.jobs.uncommittedBundles()).toEqual([{ jobId: j.id, bundleId: 'first-attempt' }]);
    expect(s.jobs.succeed(j.id, 'live', summary('second-attempt', j.id))).toBe(true);
    expect(s.jobs.uncommittedBundles()).toEqual([{ jobId: j.id, bundleId: 'first-attempt' }]);
  });

  it('opens a data folder of the first release and recovers its interrupted jobs', () => {
    const dir = mkdtempSync(path.join(os.tmpdir(), 're-store-old-'));
    const old = new Database(path.join(dir, 'render-evidence.sqlite'));
    old.exec(`CREATE TABLE jobs (id TEXT PRIMARY KEY, workload_id TEXT NOT NULL, state TEXT NOT NULL, manifest TEXT NOT NULL,
      progress REAL NOT NULL DEFAULT 0, message TEXT, error TEXT, error_kind TEXT, bundle_id TEXT,
      attempts INTEGER NOT NULL DEFAULT 0, created_at TEXT NOT NULL, started_at TEXT, finished_at TEXT)`);
    old
      .prepare(
        "INSERT INTO jobs (id, workload_id, state, manifest, attempts, created_at) VALUES ('j1', 'w', 'running', '{}', 1, '2026-01-01T00:00:00Z')",
      )
      .run();
    old.close();
    const s = fresh(dir);
    expect(s.jobs.requeueExpired(3, ['me'])).toEqual({ requeued: ['j1'], failed: [] });
    expect(s.jobs.job('j1')).toMatchObject({ state: 'queued', attempts: 1 });
  });

  it('carries a pending bundle recorded in the older one-per-job column over to the per-attempt list', () => {
    const dir = mkdtempSync(path.join(os.tmpdir(), 're-store-pending-'));
    const before = fresh(dir);
    before.close();
    const old = new Database(path.join(dir, 'render-evidence.sqlite'));
    old.exec('ALTER TABLE jobs ADD COLUMN pending_bundle_id TEXT');
    old
      .prepare(
        "INSERT INTO jobs (id, workload_id, state, manifest, attempts, created_at, pending_bundle_id) VALUES ('j1', 'w', 'failed', '{}', 1, '2026-01-01T00:00:00Z', 'left-behind')",
      )
      .run();
    old.close();
    const s = fresh(dir);
    expect(s.jobs.uncommittedBundles()).toEqual([{ jobId: 'j1', bundleId: 'left-behind' }]);
  });
});

describe('the bundle index: baselines and histories', () => {
  it('keeps one baseline per workload, found however far back it lies, and histories capped per workload', () => {
    const s = fresh();
    for (let i = 0; i < 5; i++)
      s.index.indexBundle({ ...summary(`b${i}`, 'j'), createdAt: new Date(Date.UTC(2026, 0, 1, 0, i)).toISOString() });
    expect(s.index.approveBaseline('w', 'b0')).toBe(true);
    expect(s.index.approveBaseline('w', 'nope')).toBe(false);
    expect(s.index.approveBaseline('other', 'b1')).toBe(false);
    const histories = s.index.workloadHistories(2);
    expect(histories.map((h) => h.map((b) => b.id))).toEqual([['b4', 'b3']]);
    expect(s.index.baselines().get('w')?.id).toBe('b0');
    expect(s.index.approveBaseline('w', 'b3')).toBe(true);
    expect([...s.index.baselines().values()].map((b) => b.id)).toEqual(['b3']);
    expect(s.index.baselineOf('w')?.baseline).toBe(true);
  });
});
