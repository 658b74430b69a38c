import Database from 'better-sqlite3';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import type { BundleSummary, JobState, JobStatus, WorkerInfo } from '../../schemas/api.js';
import type { CancelOutcome, EnqueueOutcome } from '../queue/job-queue.js';
import { migrate } from './schema.js';

export interface NewJob {
  id: string;
  workloadId: string;
  manifest: unknown;
  requestDigest: string;
  idempotencyKey?: string | undefined;
  lane: string;
  /** Queued plus running jobs at which the queue counts as full. */
  cap: number;
}

export interface ClaimedJob {
  job: JobStatus;
  manifest: unknown;
}

/**
 * The embedded store: a durable job queue and the bundle index in SQLite; bundle folders live beside
 * it on disk. Every state change of a running job is conditional on its lease owner, so a worker that
 * lost its job (cancelled, or requeued after its lease expired) cannot write over what came after.
 */
export class Store {
  private readonly db: Database.Database;
  readonly bundlesDir: string;

  /** `bundlesDir` may be a shared filesystem path that workers on other hosts write into. */
  constructor(
    readonly dataDir: string,
    bundlesDir = path.join(dataDir, 'bundles'),
  ) {
    mkdirSync(dataDir, { recursive: true });
    this.bundlesDir = bundlesDir;
    mkdirSync(this.bundlesDir, { recursive: true });
    this.db = new Database(path.join(dataDir, 'render-evidence.sqlite'));
    this.db.pragma('journal_mode = WAL');
    this.db.pragma('synchronous = FULL');
    // Another process on the same data folder waits for the write lock instead of failing.
    this.db.pragma('busy_timeout = 5000');
    migrate(this.db);
  }

  /** Persist a job before it is acknowledged, unless its key was seen or the queue is full. */
  enqueue(req: NewJob): EnqueueOutcome {
    return this.db
      .transaction((): EnqueueOutcome => {
        if (req.idempotencyKey !== undefined) {
          const seen = this.db.prepare('SELECT id, request_digest FROM jobs WHERE idempotency_key = ?').get(req.idempotencyKey) as { id: string; request_digest: string } | undefined;
          if (seen) return { outcome: seen.request_digest === req.requestDigest ? 'replayed' : 'key-conflict', job: this.job(seen.id)! };
        }
        const depth = this.depth();
        if (depth >= req.cap) return { outcome: 'full', depth };
        this.db
          .prepare('INSERT INTO jobs (id, workload_id, state, manifest, created_at, idempotency_key, request_digest, lane) VALUES (?, ?, ?, ?, ?, ?, ?, ?)')
          .run(req.id, req.workloadId, 'queued', JSON.stringify(req.manifest), new Date().toISOString(), req.idempotencyKey ?? null, req.requestDigest, req.lane);
        return { outcome: 'created', job: this.job(req.id)! };
      })
      .immediate();
  }

  job(id: string): JobStatus | undefined {
    const row = this.db.prepare('SELECT * FROM jobs WHERE id = ?').get(id) as JobRow | undefined;
    return row && toJob(row);
  }

  jobs(limit = 100): JobStatus[] {
    return (this.db.prepare('SELECT * FROM jobs ORDER BY created_at DESC, rowid DESC LIMIT ?').all(limit) as JobRow[]).map(toJob);
  }

  /** Queued and running jobs, and those finished since `since` (ISO time): what a change watcher re-reads. */
  openOrFinishedSince(since: string): JobStatus[] {
    return (this.db.prepare("SELECT * FROM jobs WHERE state IN ('queued', 'running') OR finished_at >= ? ORDER BY created_at, rowid").all(since) as JobRow[]).map(toJob);
  }

  countByState(state: JobState): number {
    return (this.db.prepare('SELECT COUNT(*) AS n FROM jobs WHERE state = ?').get(state) as { n: number }).n;
  }

  /** Jobs waiting or being worked on: what the queue cap bounds. */
  depth(): number {
    return (this.db.prepare("SELECT COUNT(*) AS n FROM jobs WHERE state IN ('queued', 'running')").get() as { n: number }).n;
  }

  /** Mean seconds of the last succeeded jobs: how long until the queue frees a slot (Retry-After). */
  typicalJobSeconds(): number | undefined {
    const row = this.db
      .prepare("SELECT AVG((julianday(finished_at) - julianday(started_at)) * 86400) AS s FROM (SELECT started_at, finished_at FROM jobs WHERE state = 'succeeded' ORDER BY finished_at DESC LIMIT 20)")
      .get() as { s: number | null };
    return row.s ?? undefined;
  }

  /** Claim the oldest ready job of the first of `lanes` that has one, for `owner` with a lease of `leaseMs`, atomically. */
  claimNext(owner: string, leaseMs: number, lanes: string[]): ClaimedJob | undefined {
    return this.db
      .transaction((): ClaimedJob | undefined => {
        const now = Date.now();
        const pick = this.db.prepare("SELECT id, manifest FROM jobs WHERE state = 'queued' AND lane = ? AND (not_before IS NULL OR not_before <= ?) ORDER BY created_at, rowid LIMIT 1");
        const row = lanes.map((lane) => pick.get(lane, now) as { id: string; manifest: string } | undefined).find(Boolean);
        if (!row) return undefined;
        this.db
          .prepare("UPDATE jobs SET state = 'running', attempts = attempts + 1, started_at = ?, progress = 0, message = 'started', lease_owner = ?, worker_id = ?, lease_expires_at = ?, not_before = NULL WHERE id = ?")
          .run(new Date().toISOString(), owner, owner, now + leaseMs, row.id);
        return { job: this.job(row.id)!, manifest: JSON.parse(row.manifest) as unknown };
      })
      .immediate();
  }

  /** When the next delayed retry of `lanes` becomes ready (epoch ms), if one waits. */
  nextRetryAt(lanes: string[]): number | undefined {
    const row = this.db.prepare(`SELECT MIN(not_before) AS t FROM jobs WHERE state = 'queued' AND not_before IS NOT NULL AND lane IN (${lanes.map(() => '?').join(',')})`).get(...lanes) as { t: number | null };
    return row.t ?? undefined;
  }

  /** The heartbeat: false when the job is no longer ours (cancelled, or taken after an expiry). */
  renewLease(id: string, owner: string, leaseMs: number): boolean {
    return this.db.prepare("UPDATE jobs SET lease_expires_at = ? WHERE id = ? AND state = 'running' AND lease_owner = ?").run(Date.now() + leaseMs, id, owner).changes === 1;
  }

  /**
   * Running jobs whose lease expired (their worker died or hung) go back to the queue with their
   * attempt count, or fail once they have had `maxAttempts` starts. `exceptOwners` are the caller's
   * own workers, which know first-hand whether their jobs are alive.
   */
  requeueExpired(maxAttempts: number, exceptOwners: string[] = [], now = Date.now()): { requeued: string[]; failed: string[] } {
    return this.db
      .transaction(() => {
        const stalled = this.db
          .prepare("SELECT id, attempts, lease_owner AS owner FROM jobs WHERE state = 'running' AND (lease_expires_at IS NULL OR lease_expires_at < ?)")
          .all(now)
          .filter((r) => !exceptOwners.includes((r as { owner: string | null }).owner ?? '')) as { id: string; attempts: number }[];
        const requeued: string[] = [];
        const failed: string[] = [];
        for (const { id, attempts } of stalled) {
          const what = `its lease expired during attempt ${attempts} of ${maxAttempts} (the worker died or hung)`;
          if (attempts >= maxAttempts) {
            this.finish(id, 'failed', { error: `stalled: ${what}`, kind: 'stalled' });
            failed.push(id);
          } else {
            this.db.prepare("UPDATE jobs SET state = 'queued', message = ?, lease_owner = NULL, lease_expires_at = NULL WHERE id = ?").run(`requeued: ${what}`, id);
            requeued.push(id);
          }
        }
        return { requeued, failed };
      })
      .immediate();
  }

  /** After an interruption that was not the job's fault: run it again, or fail it once it had `maxAttempts` starts. */
  retryOrFail(id: string, owner: string, maxAttempts: number, failure: { kind: string; reason: string }, backoffMs = 0): 'requeued' | 'failed' | 'lost' {
    return this.db.transaction(() => {
      const row = this.db.prepare("SELECT attempts FROM jobs WHERE id = ? AND state = 'running' AND lease_owner = ?").get(id, owner) as { attempts: number } | undefined;
      if (!row) return 'lost';
      const what = `${failure.kind} on attempt ${row.attempts} of ${maxAttempts}: ${failure.reason}`;
      if (row.attempts >= maxAttempts) {
        this.finish(id, 'failed', { error: what, kind: failure.kind });
        return 'failed';
      }
      // Exponential backoff: the first retry waits backoffMs, each later one twice the last.
      const delay = backoffMs * 2 ** (row.attempts - 1);
      this.db.prepare("UPDATE jobs SET state = 'queued', message = ?, lease_owner = NULL, lease_expires_at = NULL, not_before = ? WHERE id = ?").run(`requeued after ${what} (retry in ${delay} ms)`, Date.now() + delay, id);
      return 'requeued';
    })();
  }

  /** Graceful shutdown: the service stopped the job on purpose, so that start is given back. */
  release(id: string, owner: string): boolean {
    return (
      this.db
        .prepare("UPDATE jobs SET state = 'queued', attempts = attempts - 1, message = 'requeued: the service stopped before the job finished', lease_owner = NULL, lease_expires_at = NULL WHERE id = ? AND state = 'running' AND lease_owner = ?")
        .run(id, owner).changes === 1
    );
  }

  /**
   * Just before an attempt writes its bundle (temporary folder, then the rename into place): record
   * the folder it may leave, so that it is removed if the attempt never commits. False when the job is
   * no longer ours to write.
   */
  markWriting(id: string, owner: string, bundleId: string): boolean {
    return (
      this.db
        .prepare("INSERT INTO pending_bundles (bundle_id, job_id, attempt) SELECT ?, id, attempts FROM jobs WHERE id = ? AND state = 'running' AND lease_owner = ?")
        .run(bundleId, id, owner).changes === 1
    );
  }

  /**
   * Bundles written by attempts that will never commit them: the job finished or moved on to a later
   * attempt (the writer died, was cancelled or was taken over). Never acknowledged: the caller removes
   * their folders, then forgets them.
   */
  uncommittedBundles(): { jobId: string; bundleId: string }[] {
    return this.db
      .prepare(
        "SELECT p.job_id AS jobId, p.bundle_id AS bundleId FROM pending_bundles p LEFT JOIN jobs j ON j.id = p.job_id WHERE (j.id IS NULL OR j.state != 'running' OR j.attempts != p.attempt) AND p.bundle_id NOT IN (SELECT id FROM bundles)",
      )
      .all() as { jobId: string; bundleId: string }[];
  }

  forgetUncommittedBundle(bundleId: string): void {
    this.db.prepare('DELETE FROM pending_bundles WHERE bundle_id = ?').run(bundleId);
  }

  /** Commit a written bundle: index it and mark the job succeeded, or neither when the job is no longer ours. */
  succeed(id: string, owner: string, bundle: BundleSummary): boolean {
    return this.db.transaction(() => {
      const changed = this.db
        .prepare("UPDATE jobs SET state = 'succeeded', progress = 1, message = 'done', bundle_id = ?, finished_at = ?, lease_owner = NULL, lease_expires_at = NULL WHERE id = ? AND state = 'running' AND lease_owner = ?")
        .run(bundle.id, new Date().toISOString(), id, owner).changes;
      if (changed === 1) {
        this.indexBundle(bundle);
        this.forgetUncommittedBundle(bundle.id);
      }
      return changed === 1;
    })();
  }

  fail(id: string, owner: string, error: string, kind: string): boolean {
    const owned = this.db.prepare("SELECT 1 FROM jobs WHERE id = ? AND state = 'running' AND lease_owner = ?").get(id, owner);
    if (!owned) return false;
    this.finish(id, 'failed', { error, kind });
    return true;
  }

  /** Cancel a queued or running job; a running one's worker notices (directly or by its heartbeat) and stops. */
  cancel(id: string): CancelOutcome {
    return this.db
      .transaction((): CancelOutcome => {
        const job = this.job(id);
        if (!job) return { outcome: 'missing' };
        if (job.state !== 'queued' && job.state !== 'running') return { outcome: 'finished', job };
        this.finish(id, 'cancelled', { error: 'cancelled by request', kind: 'cancelled' });
        return { outcome: 'cancelled', was: job.state, job: this.job(id)! };
      })
      .immediate();
  }

  progress(id: string, owner: string, fraction: number, message: string): void {
    this.db.prepare("UPDATE jobs SET progress = ?, message = ? WHERE id = ? AND state = 'running' AND lease_owner = ?").run(fraction, message, id, owner);
  }

  private finish(id: string, state: 'failed' | 'cancelled', why: { error: string; kind: string }): void {
    this.db
      .prepare('UPDATE jobs SET state = ?, error = ?, error_kind = ?, finished_at = ?, lease_owner = NULL, lease_expires_at = NULL WHERE id = ?')
      .run(state, why.error, why.kind, new Date().toISOString(), id);
  }

  /** A worker's heartbeat: its row lives until `ttlMs` after the last one. */
  heartbeatWorker(info: WorkerInfo, ttlMs: number): void {
    this.db.prepare('INSERT OR REPLACE INTO workers (id, info, expires_at) VALUES (?, ?, ?)').run(info.id, JSON.stringify(info), Date.now() + ttlMs);
  }

  removeWorker(id: string): void {
    this.db.prepare('DELETE FROM workers WHERE id = ?').run(id);
  }

  liveWorkers(now = Date.now()): WorkerInfo[] {
    return (this.db.prepare('SELECT info FROM workers WHERE expires_at >= ? ORDER BY id').all(now) as { info: string }[]).map((r) => JSON.parse(r.info) as WorkerInfo);
  }

  indexBundle(b: BundleSummary): void {
    this.db
      .prepare('INSERT OR REPLACE INTO bundles (id, workload_id, skill, title, created_at, adapter_class, adapter, verdicts, gates_passed, gates_failed, gates_insufficient, job_id, gate_points, baseline, worker_id) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)')
      .run(b.id, b.workloadId, b.skill, b.title, b.createdAt, b.adapterClass, b.adapter, JSON.stringify(b.claimVerdicts), b.gates.passed, b.gates.failed, b.gates.insufficient, b.jobId, JSON.stringify(b.gatePoints), b.baseline ? 1 : 0, b.workerId);
  }

  bundles(filter: { workloadId?: string | undefined; limit?: number } = {}): BundleSummary[] {
    const rows = filter.workloadId
      ? this.db.prepare('SELECT * FROM bundles WHERE workload_id = ? ORDER BY created_at DESC LIMIT ?').all(filter.workloadId, filter.limit ?? 500)
      : this.db.prepare('SELECT * FROM bundles ORDER BY created_at DESC LIMIT ?').all(filter.limit ?? 500);
    return (rows as BundleRow[]).map(toBundle);
  }

  /** Every workload's latest `perWorkload` bundles, newest first within each, workloads by their latest run. */
  workloadHistories(perWorkload: number): BundleSummary[][] {
    const rows = this.db
      .prepare('SELECT * FROM (SELECT *, ROW_NUMBER() OVER (PARTITION BY workload_id ORDER BY created_at DESC) AS n FROM bundles) WHERE n <= ? ORDER BY workload_id, created_at DESC')
      .all(perWorkload) as BundleRow[];
    const byWorkload = new Map<string, BundleSummary[]>();
    for (const r of rows) {
      const list = byWorkload.get(r.workload_id) ?? [];
      list.push(toBundle(r));
      byWorkload.set(r.workload_id, list);
    }
    return [...byWorkload.values()].sort((a, b) => b[0]!.createdAt.localeCompare(a[0]!.createdAt));
  }

  /** Mark one bundle the approved baseline of its workload (clearing any other); false when there is no such bundle. */
  approveBaseline(workloadId: string, bundleId: string): boolean {
    return this.db.transaction(() => {
      const row = this.db.prepare('SELECT 1 FROM bundles WHERE id = ? AND workload_id = ?').get(bundleId, workloadId);
      if (!row) return false;
      this.db.prepare('UPDATE bundles SET baseline = 0 WHERE workload_id = ? AND baseline = 1').run(workloadId);
      this.db.prepare('UPDATE bundles SET baseline = 1 WHERE id = ?').run(bundleId);
      return true;
    })();
  }

  /** Every workload's approved baseline, however old. */
  baselines(): Map<string, BundleSummary> {
    const rows = this.db.prepare('SELECT * FROM bundles WHERE baseline = 1').all() as BundleRow[];
    return new Map(rows.map((r) => [r.workload_id, toBundle(r)]));
  }

  baselineOf(workloadId: string): BundleSummary | undefined {
    const row = this.db.prepare('SELECT * FROM bundles WHERE workload_id = ? AND baseline = 1').get(workloadId) as BundleRow | undefined;
    return row && toBundle(row);
  }

  bundle(id: string): BundleSummary | undefined {
    const row = this.db.prepare('SELECT * FROM bundles WHERE id = ?').get(id) as BundleRow | undefined;
    return row && toBundle(row);
  }

  bundleDir(id: string): string {
    return path.join(this.bundlesDir, id);
  }

  close(): void {
    this.db.close();
  }
}

interface JobRow {
  id: string; workload_id: string; state: JobState; progress: number; message: string | null; error: string | null; error_kind: string | null;
  bundle_id: string | null; attempts: number; created_at: string; started_at: string | null; finished_at: string | null; lane: string; worker_id: string | null;
}
interface BundleRow {
  id: string; workload_id: string; skill: string; title: string; created_at: string; adapter_class: string; adapter: string; verdicts: string;
  gates_passed: number; gates_failed: number; gates_insufficient: number; job_id: string | null; gate_points: string; baseline: number; worker_id: string | null;
}

function toJob(r: JobRow): JobStatus {
  return {
    id: r.id, workloadId: r.workload_id, state: r.state, progress: r.progress, message: r.message, error: r.error, errorKind: r.error_kind,
    bundleId: r.bundle_id, attempts: r.attempts, createdAt: r.created_at, startedAt: r.started_at, finishedAt: r.finished_at, lane: r.lane, workerId: r.worker_id,
  };
}

function toBundle(r: BundleRow): BundleSummary {
  return {
    id: r.id, workloadId: r.workload_id, skill: r.skill, title: r.title, createdAt: r.created_at, adapterClass: r.adapter_class, adapter: r.adapter,
    claimVerdicts: JSON.parse(r.verdicts) as BundleSummary['claimVerdicts'],
    gates: { passed: r.gates_passed, failed: r.gates_failed, insufficient: r.gates_insufficient },
    gatePoints: JSON.parse(r.gate_points) as BundleSummary['gatePoints'], baseline: r.baseline === 1, jobId: r.job_id, workerId: r.worker_id,
  };
}
