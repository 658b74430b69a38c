import Database from 'better-sqlite3';
import { mkdtempSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { afterEach, describe, expect, it } from 'vitest';
import type { BundleSummary } from '../../schemas/api.js';
import { Store } from '../../server/store/store.js';

const opened: Store[] = [];
const fresh = (dir = mkdtempSync(path.join(os.tmpdir(), 're-store-'))) => {
  const s = new Store(dir);
  opened.push(s);
  return s;
};
// Closing twice is harmless in better-sqlite3; some tests close early to reopen the folder.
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
  id, workloadId: 'w', skill: 's', title: 't', createdAt: new Date().toISOString(), adapterClass: 'software', adapter: 'a',
  claimVerdicts: {} as BundleSummary['claimVerdicts'], gates: { passed: 0, failed: 0, insufficient: 0 }, gatePoints: [], baseline: false, jobId, workerId: null,
});

describe('Store as a durable queue', () => {
  it('keeps queued jobs across a reopen of the same data folder, in order', () => {
    const a = fresh();
    const first = a.enqueue(job());
    const second = a.enqueue(job());
    a.close();
    const b = fresh(a.dataDir);
    expect(b.countByState('queued')).toBe(2);
    expect(b.claimNext('w1', 1000, ['any'])!.job.id).toBe(first.outcome === 'created' ? first.job.id : '');
    expect(b.claimNext('w1', 1000, ['any'])!.job.id).toBe(second.outcome === 'created' ? second.job.id : '');
  });

  it('replays a key with the same body, refuses it with another, and does not count replays against the cap', () => {
    const s = fresh();
    const created = s.enqueue(job({ key: 'k1', cap: 1 }));
    expect(created.outcome).toBe('created');
    const replay = s.enqueue(job({ key: 'k1', cap: 1 }));
    expect(replay).toMatchObject({ outcome: 'replayed', job: { id: created.outcome === 'created' ? created.job.id : '' } });
    expect(s.enqueue(job({ key: 'k1', digest: 'sha256:b', cap: 1 })).outcome).toBe('key-conflict');
    expect(s.enqueue(job({ key: 'k2', cap: 1 }))).toEqual({ outcome: 'full', depth: 1 });
    expect(s.jobs()).toHaveLength(1);
  });

  it('requeues a job whose lease expired with its attempt count, then fails it at the bound', () => {
    const s = fresh();
    s.enqueue(job());
    const { job: j } = s.claimNext('dead-worker', 1, ['any'])!;
    expect(s.requeueExpired(2, ['me'], Date.now() + 10)).toEqual({ requeued: [j.id], failed: [] });
    expect(s.job(j.id)).toMatchObject({ state: 'queued', attempts: 1, message: expect.stringMatching(/lease expired during attempt 1 of 2/) });
    s.claimNext('dead-again', 1, ['any']);
    expect(s.requeueExpired(2, ['me'], Date.now() + 10)).toEqual({ requeued: [], failed: [j.id] });
    expect(s.job(j.id)).toMatchObject({ state: 'failed', attempts: 2, errorKind: 'stalled', error: expect.stringMatching(/^stalled: .*attempt 2 of 2/) });
  });

  it("leaves a live lease and the caller's own jobs alone", () => {
    const s = fresh();
    s.enqueue(job());
    s.enqueue(job());
    const live = s.claimNext('other', 60_000, ['any'])!.job;
    const mine = s.claimNext('me', 1, ['any'])!.job;
    expect(s.requeueExpired(2, ['me'], Date.now() + 10)).toEqual({ requeued: [], failed: [] });
    expect(s.renewLease(live.id, 'other', 1000)).toBe(true);
    expect(s.renewLease(live.id, 'me', 1000)).toBe(false);
    expect(s.job(mine.id)!.state).toBe('running');
  });

  it('retries an interrupted job once, then fails it with the reason', () => {
    const s = fresh();
    s.enqueue(job());
    const { job: j } = s.claimNext('w', 1000, ['any'])!;
    const crash = { kind: 'browser-gone', reason: 'Target closed' };
    expect(s.retryOrFail(j.id, 'w', 2, crash)).toBe('requeued');
    s.claimNext('w', 1000, ['any']);
    expect(s.retryOrFail(j.id, 'w', 2, crash)).toBe('failed');
    expect(s.job(j.id)).toMatchObject({ state: 'failed', attempts: 2, errorKind: 'browser-gone', error: 'browser-gone on attempt 2 of 2: Target closed' });
  });

  it('does not let a cancelled job commit, and gives back the start of a released one', () => {
    const s = fresh();
    s.enqueue(job());
    s.enqueue(job());
    const a = s.claimNext('w', 1000, ['any'])!.job;
    expect(s.cancel(a.id)).toMatchObject({ outcome: 'cancelled', was: 'running', job: { state: 'cancelled' } });
    expect(s.markWriting(a.id, 'w', 'b1')).toBe(false);
    expect(s.succeed(a.id, 'w', summary('b1', a.id))).toBe(false);
    expect(s.bundles()).toEqual([]);
    expect(s.cancel(a.id).outcome).toBe('finished');
    expect(s.cancel('00000000-0000-4000-8000-999999999999').outcome).toBe('missing');
    const b = s.claimNext('w', 1000, ['any'])!.job;
    expect(s.release(b.id, 'w')).toBe(true);
    expect(s.job(b.id)).toMatchObject({ state: 'queued', attempts: 0 });
  });

  it('lists a bundle renamed into place but never committed once its job is no longer running', () => {
    const s = fresh();
    s.enqueue(job());
    const j = s.claimNext('dead', 1, ['any'])!.job;
    expect(s.markWriting(j.id, 'dead', 'orphan')).toBe(true);
    expect(s.uncommittedBundles()).toEqual([]);
    s.requeueExpired(2, ['me'], Date.now() + 10);
    expect(s.uncommittedBundles()).toEqual([{ jobId: j.id, bundleId: 'orphan' }]);
    s.forgetUncommittedBundle('orphan');
    expect(s.uncommittedBundles()).toEqual([]);
  });

  it('keeps listing a dead attempt’s bundle after the retry claimed the job and wrote its own, until the retry commits', () => {
    const s = fresh();
    s.enqueue(job());
    const j = s.claimNext('dead', 1, ['any'])!.job;
    s.markWriting(j.id, 'dead', 'first-attempt');
    s.requeueExpired(2, [], Date.now() + 10);
    // The retry is claimed before any sweep removed the first attempt's folder.
    s.claimNext('live', 60_000, ['any']);
    expect(s.markWriting(j.id, 'live', 'second-attempt')).toBe(true);
    expect(s.uncommittedBundles()).toEqual([{ jobId: j.id, bundleId: 'first-attempt' }]);
    expect(s.succeed(j.id, 'live', summary('second-attempt', j.id))).toBe(true);
    expect(s.uncommittedBundles()).toEqual([{ jobId: j.id, bundleId: 'first-attempt' }]);
  });

  it('opens a data folder of the first release and recovers its interrupted jobs', () => {
    const dir = mkdtempSync(path.join(os.tmpdir(), 're-store-old-'));
    const old = new Database(path.join(dir, 'render-evidence.sqlite'));
    old.exec(`CREATE TABLE jobs (id TEXT PRIMARY KEY, workload_id TEXT NOT NULL, state TEXT NOT NULL, manifest TEXT NOT NULL,
      progress REAL NOT NULL DEFAULT 0, message TEXT, error TEXT, error_kind TEXT, bundle_id TEXT,
      attempts INTEGER NOT NULL DEFAULT 0, created_at TEXT NOT NULL, started_at TEXT, finished_at TEXT)`);
    old.prepare("INSERT INTO jobs (id, workload_id, state, manifest, attempts, created_at) VALUES ('j1', 'w', 'running', '{}', 1, '2026-01-01T00:00:00Z')").run();
    old.close();
    const s = fresh(dir);
    expect(s.requeueExpired(3, ['me'])).toEqual({ requeued: ['j1'], failed: [] });
    expect(s.job('j1')).toMatchObject({ state: 'queued', attempts: 1 });
  });

  it('carries a pending bundle recorded in the older one-per-job column over to the per-attempt list', () => {
    const dir = mkdtempSync(path.join(os.tmpdir(), 're-store-pending-'));
    const before = fresh(dir);
    before.close();
    const old = new Database(path.join(dir, 'render-evidence.sqlite'));
    old.exec('ALTER TABLE jobs ADD COLUMN pending_bundle_id TEXT');
    old.prepare("INSERT INTO jobs (id, workload_id, state, manifest, attempts, created_at, pending_bundle_id) VALUES ('j1', 'w', 'failed', '{}', 1, '2026-01-01T00:00:00Z', 'left-behind')").run();
    old.close();
    const s = fresh(dir);
    expect(s.uncommittedBundles()).toEqual([{ jobId: 'j1', bundleId: 'left-behind' }]);
  });
});

describe('Store baselines and histories', () => {
  it('keeps one baseline per workload, found however far back it lies, and histories capped per workload', () => {
    const s = fresh();
    for (let i = 0; i < 5; i++) s.indexBundle({ ...summary(`b${i}`, 'j'), createdAt: new Date(Date.UTC(2026, 0, 1, 0, i)).toISOString() });
    expect(s.approveBaseline('w', 'b0')).toBe(true);
    expect(s.approveBaseline('w', 'nope')).toBe(false);
    expect(s.approveBaseline('other', 'b1')).toBe(false);
    const histories = s.workloadHistories(2);
    expect(histories.map((h) => h.map((b) => b.id))).toEqual([['b4', 'b3']]);
    expect(s.baselines().get('w')?.id).toBe('b0');
    expect(s.approveBaseline('w', 'b3')).toBe(true);
    expect([...s.baselines().values()].map((b) => b.id)).toEqual(['b3']);
    expect(s.baselineOf('w')?.baseline).toBe(true);
  });
});
