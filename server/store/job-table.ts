import type Database from 'libsql';
import type { BundleSummary, JobState, JobStatus, WorkerInfo } from '../../schemas/api.js';
import type { BundleIndex } from './bundle-index.js';

export type EnqueueOutcome =
  | { outcome: 'created'; job: JobStatus }
  /** The same key with the same body: the job the first request created. */
  | { outcome: 'replayed'; job: JobStatus }
  /** The same key with a different body. */
  | { outcome: 'key-conflict'; job: JobStatus }
  | { outcome: 'full'; depth: number };

export type CancelOutcome =
  | { outcome: 'cancelled'; was: 'queued' | 'running'; job: JobStatus }
  | { outcome: 'finished'; job: JobStatus }
  | { outcome: 'missing' };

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
 * The embedded queue's tables: jobs, the attempts' pending bundle folders and the worker registry.
 * Every state change of a running job is conditional on its lease owner, so a worker that lost its
 * job (cancelled, or requeued after its lease expired) cannot write over what came after. A job's
 * success and its bundle's index row commit together: `index` lives on the same connection.
 */
export class JobTable {
  constructor(
    private readonly db: Database.Database,
    private readonly index: BundleIndex,
  ) {}

  /** Where attempts write their bundle folders (and where an uncommitted one is removed from). */
  get bundlesDir(): string {
    return this.index.bundlesDir;
  }

  /** Persist a job before it is acknowledged, unless its key was seen or the queue is full. */
  enqueue(req: NewJob): EnqueueOutcome {
    return this.db
      .transaction((): EnqueueOutcome => {
        if (req.idempotencyKey !== undefined) {
          const seen = this.db.prepare('SELECT id, request_digest FROM jobs WHERE idempotency_key = ?').get(req.idempotencyKey) as
            | { id: string; request_digest: string }
            | undefined;
          if (seen) return { outcome: seen.request_digest === req.requestDigest ? 'replayed' : 'key-conflict', job: this.job(seen.id)! };
        }
        const depth = this.depth();
        if (depth >= req.cap) return { outcome: 'full', depth };
        this.db
          .prepare(
            'INSERT INTO jobs (id, workload_id, state, manifest, created_at, idempotency_key, request_digest, lane) VALUES (?, ?, ?, ?, ?, ?, ?, ?)',
          )
          .run(
            req.id,
            req.workloadId,
            'queued',
            JSON.stringify(req.manifest),
            new Date().toISOString(),
            req.idempotencyKey ?? null,
            req.requestDigest,
            req.lane,
          );
        return { outcome: 'created', job: this.job(req.id)! };
      })
      .immediate();
  }

  job(id: string): JobStatus | undefined {
    const row = this.db.prepare('SELECT * FROM jobs WHERE id = ?').get(id) as JobRow | undefined;
    return row && toJob(row);
  }

  /** Newest first. */
  recent(limit = 100): JobStatus[] {
    return (this.db.prepare('SELECT * FROM jobs ORDER BY created_at DESC, rowid DESC LIMIT ?').all(limit) as JobRow[]).map(toJob);
  }

  /** Queued and running jobs, and those finished since `since` (ISO time): what a change watcher re-reads. */
  openOrFinishedSince(since: string): JobStatus[] {
    return (
      this.db
        .prepare("SELECT * FROM jobs WHERE state IN ('queued', 'running') OR finished_at >= ? ORDER BY created_at, rowid")
        .all(since) as JobRow[]
    ).map(toJob);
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
      .prepare(
        "SELECT AVG((julianday(finished_at) - julianday(started_at)) * 86400) AS s FROM (SELECT started_at, finished_at FROM jobs WHERE state = 'succeeded' ORDER BY finished_at DESC LIMIT 20)",
      )
      .get() as { s: number | null };
    return row.s ?? undefined;
  }

  /** Claim the oldest ready job of the first of `lanes` that has one, for `owner` with a lease of `leaseMs`, atomically. */
  claimNext(owner: string, leaseMs: number, lanes: string[]): ClaimedJob | undefined {
    return this.db
      .transaction((): ClaimedJob | undefined => {
        const now = Date.now();
        const pick = this.db.prepare(
          "SELECT id, manifest FROM jobs WHERE state = 'queued' AND lane = ? AND (not_before IS NULL OR not_before <= ?) ORDER BY created_at, rowid LIMIT 1",
        );
        const row = lanes.map((lane) => pick.get(lane, now) as { id: string; manifest: string } | undefined).find(Boolean);
        if (!row) return undefined;
        this.db
          .prepare(
            "UPDATE jobs SET state = 'running', attempts = attempts + 1, started_at = ?, progress = 0, message = 'started', lease_owner = ?, worker_id = ?, lease_expires_at = ?, not_before = NULL WHERE id = ?",
          )
          .run(new Date().toISOString(), owner, owner, now + leaseMs, row.id);
        return { job: this.job(row.id)!, manifest: JSON.parse(row.manifest) as unknown };
      })
      .immediate();
  }

  /** When the next delayed retry of `lanes` becomes ready (epoch ms), if one waits. */
  nextRetryAt(lanes: string[]): number | undefined {
    const row = this.db
      .prepare(
        `SELECT MIN(not_before) AS t FROM jobs WHERE state = 'queued' AND not_before IS NOT NULL AND lane IN (${lanes.map(() => '?').join(',')})`,
      )
      .get(...lanes) as { t: number | null };
    return row.t ?? undefined;
  }

  /** The heartbeat: false when the job is no longer ours (cancelled, or taken after an expiry). */
  renewLease(id: string, owner: string, leaseMs: number): boolean {
    return (
      this.db
        .prepare("UPDATE jobs SET lease_expires_at = ? WHERE id = ? AND state = 'running' AND lease_owner = ?")
        .run(Date.now() + leaseMs, id, owner).changes === 1
    );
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
          .prepare(
            "SELECT id, attempts, lease_owner AS owner FROM jobs WHERE state = 'running' AND (lease_expires_at IS NULL OR lease_expires_at < ?)",
          )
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
            this.db
              .prepare("UPDATE jobs SET state = 'queued', message = ?, lease_owner = NULL, lease_expires_at = NULL WHERE id = ?")
              .run(`requeued: ${what}`, id);
            requeued.push(id);
          }
        }
        return { requeued, failed };
      })
      .immediate();
  }

  /** After an interruption that was not the job's fault: run it again, or fail it once it had `maxAttempts` starts. */
  retryOrFail(
    id: string,
    owner: string,
    maxAttempts: number,
    failure: { kind: string; reason: string },
    backoffMs = 0,
  ): 'requeued' | 'failed' | 'lost' {
    return this.db.transaction(() => {
      const row = this.db.prepare("SELECT attempts FROM jobs WHERE id = ? AND state = 'running' AND lease_owner = ?").get(id, owner) as
        | { attempts: number }
        | undefined;
      if (!row) return 'lost';
      const what = `${failure.kind} on attempt ${row.attempts} of ${maxAttempts}: ${failure.reason}`;
      if (row.attempts >= maxAttempts) {
        this.finish(id, 'failed', { error: what, kind: failure.kind });
        return 'failed';
      }
      // Exponential backoff: the first retry waits backoffMs, each later one twice the last.
      const delay = backoffMs * 2 ** (row.attempts - 1);
      this.db
        .prepare("UPDATE jobs SET state = 'queued', message = ?, lease_owner = NULL, lease_expires_at = NULL, not_before = ? WHERE id = ?")
        .run(`requeued after ${what} (retry in ${delay} ms)`, Date.now() + delay, id);
      return 'requeued';
    })();
  }

  /** Graceful shutdown: the service stopped the job on purpose, so that start is given back. */
  release(id: string, owner: string): boolean {
    return (
      this.db
        .prepare(
          "UPDATE jobs SET state = 'queued', attempts = attempts - 1, message = 'requeued: the service stopped before the job finished', lease_owner = NULL, lease_expires_at = NULL WHERE id = ? AND state = 'running' AND lease_owner = ?",
        )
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
        .prepare(
          "INSERT INTO pending_bundles (bundle_id, job_id, attempt) SELECT ?, id, attempts FROM jobs WHERE id = ? AND state = 'running' AND lease_owner = ?",
        )
        .run(bundleId, id, owner).changes === 1
    );
  }

  /**
   * Bundles written by attempts that will never commit them: the job finished or moved on to a later
   * attempt (the writer died, was cancelled or was taken over). Never acknowledged: the caller removes
   * their folders, then forgets them.
   */
  uncommittedBundles(): { jobId: string; bundleId: string }[] {
    const stale = this.db
      .prepare(
        "SELECT p.job_id AS jobId, p.bundle_id AS bundleId FROM pending_bundles p LEFT JOIN jobs j ON j.id = p.job_id WHERE j.id IS NULL OR j.state != 'running' OR j.attempts != p.attempt",
      )
      .all() as { jobId: string; bundleId: string }[];
    return stale.filter((p) => !this.index.bundle(p.bundleId));
  }

  forgetUncommittedBundle(bundleId: string): void {
    this.db.prepare('DELETE FROM pending_bundles WHERE bundle_id = ?').run(bundleId);
  }

  /** Commit a written bundle: index it and mark the job succeeded, or neither when the job is no longer ours. */
  succeed(id: string, owner: string, bundle: BundleSummary): boolean {
    return this.db.transaction(() => {
      const changed = this.db
        .prepare(
          "UPDATE jobs SET state = 'succeeded', progress = 1, message = 'done', bundle_id = ?, finished_at = ?, lease_owner = NULL, lease_expires_at = NULL WHERE id = ? AND state = 'running' AND lease_owner = ?",
        )
        .run(bundle.id, new Date().toISOString(), id, owner).changes;
      if (changed === 1) {
        this.index.indexBundle(bundle);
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
    this.db
      .prepare("UPDATE jobs SET progress = ?, message = ? WHERE id = ? AND state = 'running' AND lease_owner = ?")
      .run(fraction, message, id, owner);
  }

  private finish(id: string, state: 'failed' | 'cancelled', why: { error: string; kind: string }): void {
    this.db
      .prepare(
        'UPDATE jobs SET state = ?, error = ?, error_kind = ?, finished_at = ?, lease_owner = NULL, lease_expires_at = NULL WHERE id = ?',
      )
      .run(state, why.error, why.kind, new Date().toISOString(), id);
  }

  /** A worker's heartbeat: its row lives until `ttlMs` after the last one. */
  heartbeatWorker(info: WorkerInfo, ttlMs: number): void {
    this.db
      .prepare('INSERT OR REPLACE INTO workers (id, info, expires_at) VALUES (?, ?, ?)')
      .run(info.id, JSON.stringify(info), Date.now() + ttlMs);
  }

  removeWorker(id: string): void {
    this.db.prepare('DELETE FROM workers WHERE id = ?').run(id);
  }

  liveWorkers(now = Date.now()): WorkerInfo[] {
    return (this.db.prepare('SELECT info FROM workers WHERE expires_at >= ? ORDER BY id').all(now) as { info: string }[]).map(
      (r) => JSON.parse(r.info) as WorkerInfo,
    );
  }
}

interface JobRow {
  id: string;
  workload_id: string;
  state: JobState;
  progress: number;
  message: string | null;
  error: string | null;
  error_kind: string | null;
  bundle_id: string | null;
  attempts: number;
  created_at: string;
  started_at: string | null;
  finished_at: string | null;
  lane: string;
  worker_id: string | null;
}

function toJob(r: JobRow): JobStatus {
  return {
    id: r.id,
    workloadId: r.workload_id,
    state: r.state,
    progress: r.progress,
    message: r.message,
    error: r.error,
    errorKind: r.error_kind,
    bundleId: r.bundle_id,
    attempts: r.attempts,
    createdAt: r.created_at,
    startedAt: r.started_at,
    finishedAt: r.finished_at,
    lane: r.lane,
    workerId: r.worker_id,
  };
}
