import { randomUUID } from 'node:crypto';
import { EventEmitter } from 'node:events';
import type { Logger } from 'pino';
import type { BundleSummary, JobStatus, WorkerInfo } from '../../schemas/api.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import { digestOf } from '../bundle/digest.js';
import { removeUncommittedBundle } from '../bundle/write-bundle.js';
import { crashPoint } from '../fault-injection.js';
import { laneOf } from '../lanes.js';
import type { CancelOutcome, EnqueueOutcome, JobTable } from '../store/job-table.js';
import type { JobFailure, JobLease, JobQueue, QueueOptions } from './job-queue.js';

/** How often changes made by other processes are looked for. */
const WATCH_MS = 1000;

/**
 * The embedded backend: jobs in the store's job table (its SQLite file). Workers in this process and in other
 * processes on the same data folder claim jobs in transactions; a lease renewed by the worker's
 * heartbeat marks a job alive, and jobs whose lease expired are requeued, as BullMQ does with stalled jobs.
 */
export class SqliteQueue implements JobQueue {
  readonly backend = 'sqlite' as const;
  private readonly events = new EventEmitter();
  /** Workers of this process: their jobs are known to be alive, whatever their lease says. */
  private readonly localWorkers = new Set<string>();
  private sweeper: NodeJS.Timeout | undefined;
  private watcher: NodeJS.Timeout | undefined;
  /** The last state emitted per job, so a change is heard once whichever process made it. */
  private readonly heard = new Map<string, string>();

  constructor(
    private readonly table: JobTable,
    private readonly log: Logger,
    readonly options: QueueOptions,
  ) {
    this.events.setMaxListeners(0);
  }

  async start(): Promise<void> {
    const sweep = () => void this.sweep().catch((err: unknown) => this.log.error({ err }, 'stalled-job sweep failed'));
    sweep();
    this.sweeper = setInterval(sweep, this.options.leaseMs / 2);
    this.sweeper.unref();
    // Workers in other processes on this data folder change jobs too: re-read the open ones.
    let since = new Date().toISOString();
    this.watcher = setInterval(() => {
      try {
        const now = new Date().toISOString();
        const current = this.table.openOrFinishedSince(since);
        for (const job of current) this.emit(job);
        // Jobs that finished before `since` are not read again: forget them.
        const ids = new Set(current.map((j) => j.id));
        for (const id of this.heard.keys()) if (!ids.has(id)) this.heard.delete(id);
        since = now;
      } catch (err) {
        this.log.warn({ err }, 'could not re-read jobs (the database is busy); trying again');
      }
    }, WATCH_MS);
    this.watcher.unref();
  }

  async close(): Promise<void> {
    clearInterval(this.sweeper);
    clearInterval(this.watcher);
  }

  async submit(manifest: WorkloadManifest, idempotencyKey?: string): Promise<EnqueueOutcome> {
    const outcome = this.table.enqueue({
      id: randomUUID(),
      workloadId: manifest.id,
      manifest,
      requestDigest: digestOf(manifest),
      idempotencyKey,
      lane: laneOf(manifest.requires),
      cap: this.options.queueCap,
    });
    if (outcome.outcome === 'created') {
      crashPoint('submit-persisted');
      this.emit(outcome.job);
      this.events.emit('work');
    }
    return outcome;
  }

  async job(id: string): Promise<JobStatus | undefined> {
    return this.table.job(id);
  }

  async jobs(limit = 100): Promise<JobStatus[]> {
    return this.table.recent(limit);
  }

  async counts(): Promise<{ queued: number; running: number }> {
    return { queued: this.table.countByState('queued'), running: this.table.countByState('running') };
  }

  async typicalJobSeconds(): Promise<number | undefined> {
    return this.table.typicalJobSeconds();
  }

  async cancel(id: string): Promise<CancelOutcome> {
    const outcome = this.table.cancel(id);
    if (outcome.outcome === 'cancelled') this.emit(outcome.job);
    return outcome;
  }

  onChange(listener: (job: JobStatus) => void): () => void {
    this.events.on('job', listener);
    return () => this.events.off('job', listener);
  }

  async claim(workerId: string, lanes: string[]): Promise<JobLease | undefined> {
    const claimed = this.table.claimNext(workerId, this.options.leaseMs, lanes);
    if (!claimed) return undefined;
    this.emit(claimed.job);
    return new SqliteLease(this, this.table, workerId, claimed.job, claimed.manifest);
  }

  async waitForWork(lanes: string[], ms: number): Promise<void> {
    const retryAt = this.table.nextRetryAt(lanes);
    const wait = retryAt === undefined ? ms : Math.max(0, Math.min(ms, retryAt - Date.now()));
    await new Promise<void>((resolve) => {
      const done = () => {
        clearTimeout(timer);
        this.events.off('work', done);
        resolve();
      };
      const timer = setTimeout(done, wait);
      this.events.on('work', done);
    });
  }

  async heartbeatWorker(info: WorkerInfo, ttlMs: number): Promise<void> {
    if (info.pid === process.pid) this.localWorkers.add(info.id);
    this.table.heartbeatWorker(info, ttlMs);
  }

  async removeWorker(id: string): Promise<void> {
    this.localWorkers.delete(id);
    this.table.removeWorker(id);
  }

  async workers(): Promise<WorkerInfo[]> {
    return this.table.liveWorkers();
  }

  emit(job: JobStatus | undefined): void {
    if (!job) return;
    const state = `${job.state} ${job.attempts} ${job.progress} ${job.message}`;
    if (this.heard.get(job.id) === state) return;
    this.heard.set(job.id, state);
    this.events.emit('job', job);
  }

  private async sweep(): Promise<void> {
    const { requeued, failed } = this.table.requeueExpired(this.options.maxAttempts, [...this.localWorkers]);
    if (requeued.length > 0 || failed.length > 0) this.log.warn({ requeued, failed }, 'recovered jobs whose lease expired');
    for (const id of [...requeued, ...failed]) this.emit(this.table.job(id));
    if (requeued.length > 0) this.events.emit('work');
    // An attempt that died (or was stopped) while writing its bundle left an unacknowledged folder.
    for (const { jobId, bundleId } of this.table.uncommittedBundles()) {
      if (await removeUncommittedBundle(this.table.bundlesDir, bundleId))
        this.log.warn({ job: jobId, bundle: bundleId }, 'removed a bundle its job never committed');
      this.table.forgetUncommittedBundle(bundleId);
    }
  }
}

class SqliteLease implements JobLease {
  private lastEmit = 0;

  constructor(
    private readonly queue: SqliteQueue,
    private readonly table: JobTable,
    private readonly owner: string,
    readonly job: JobStatus,
    readonly manifest: unknown,
  ) {}

  async renew(): Promise<boolean> {
    return this.table.renewLease(this.job.id, this.owner, this.queue.options.leaseMs);
  }

  async progress(fraction: number, message: string): Promise<void> {
    this.table.progress(this.job.id, this.owner, fraction, message);
    if (Date.now() - this.lastEmit > 250) {
      this.lastEmit = Date.now();
      this.queue.emit(this.table.job(this.job.id));
    }
  }

  async markWriting(bundleId: string): Promise<boolean> {
    return this.table.markWriting(this.job.id, this.owner, bundleId);
  }

  async succeed(bundle: BundleSummary): Promise<boolean> {
    const ok = this.table.succeed(this.job.id, this.owner, bundle);
    this.queue.emit(this.table.job(this.job.id));
    return ok;
  }

  async fail(failure: JobFailure, retryable: boolean): Promise<'requeued' | 'failed' | 'lost'> {
    const { maxAttempts, retryBackoffMs } = this.queue.options;
    const outcome = retryable
      ? this.table.retryOrFail(this.job.id, this.owner, maxAttempts, failure, retryBackoffMs)
      : this.table.fail(this.job.id, this.owner, failure.reason, failure.kind)
        ? 'failed'
        : 'lost';
    this.queue.emit(this.table.job(this.job.id));
    return outcome;
  }

  async release(): Promise<void> {
    this.table.release(this.job.id, this.owner);
    this.queue.emit(this.table.job(this.job.id));
  }
}
