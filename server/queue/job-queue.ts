import { randomUUID } from 'node:crypto';
import { rm } from 'node:fs/promises';
import type { Logger } from 'pino';
import type { JobStatus } from '../../schemas/api.js';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { digestOf } from '../bundle/digest.js';
import { summarizeBundle } from '../bundle/bundle-summary.js';
import { failureOf, leavesBrowserInDoubt } from '../run/failure.js';
import type { RenderRuntime } from '../run/render-runtime.js';
import { runWorkload } from '../run/run-workload.js';
import type { CancelOutcome, ClaimedJob, EnqueueOutcome, Store } from '../store/store.js';
import type { ServiceConfig } from '../config.js';

export interface QueueOptions {
  /** Queued plus running jobs past which submit answers 'full'. */
  queueCap: number;
  /** Starts a job gets before an interruption (browser crash, expired lease) fails it. */
  maxAttempts: number;
  /** Lease of a running job; the heartbeat renews it every third of this. */
  leaseMs: number;
  /** False: recover and accept jobs, but run none (tests that exercise only the API). */
  autostart: boolean;
}

export function queueOptionsFrom(config: ServiceConfig, autostart = true): QueueOptions {
  return { queueCap: config.queueCap, maxAttempts: config.maxAttempts, leaseMs: config.leaseMs, autostart };
}

/** Why this worker stopped its own running job. */
type StopReason = 'cancelled' | 'shutdown' | 'lease-lost';

/** Thrown from the pre-write hook when the job stopped being ours while its bundle was built. */
class JobNotOurs extends Error {}

/**
 * A durable queue over the store, one job at a time (one GPU, one render job). Jobs are persisted
 * before they are acknowledged; a running job holds a lease renewed by a heartbeat, and jobs whose
 * lease expired (their process died) are requeued at start and periodically, as BullMQ does with
 * stalled jobs. Listeners hear about every state change (the dashboard's live view uses them).
 */
export class JobQueue {
  /** This process's lease owner id. */
  readonly workerId = randomUUID();
  private readonly paused: boolean;
  private stopping = false;
  private draining: Promise<void> | null = null;
  private current: { id: string; abort: AbortController } | undefined;
  private sweeper: NodeJS.Timeout | undefined;
  private readonly listeners = new Set<(job: JobStatus) => void>();

  constructor(
    private readonly store: Store,
    private readonly runtime: RenderRuntime,
    private readonly log: Logger,
    readonly options: QueueOptions,
  ) {
    this.paused = !options.autostart;
  }

  /** Recover stalled jobs now and every half lease, then drain (unless paused). */
  start(): void {
    const sweep = () => void this.sweep().catch((err: unknown) => this.log.error({ err }, 'stalled-job sweep failed'));
    sweep();
    this.sweeper = setInterval(sweep, this.options.leaseMs / 2);
    this.sweeper.unref();
  }

  get isPaused(): boolean {
    return this.paused;
  }

  submit(manifest: WorkloadManifest, idempotencyKey?: string): EnqueueOutcome {
    const outcome = this.store.enqueue({ id: randomUUID(), workloadId: manifest.id, manifest, requestDigest: digestOf(manifest), idempotencyKey, cap: this.options.queueCap });
    if (outcome.outcome === 'created') {
      this.emit(outcome.job);
      this.kick();
    }
    return outcome;
  }

  /** Cancel a queued or running job; a running one here has its page closed and writes no bundle. */
  cancel(id: string): CancelOutcome {
    const outcome = this.store.cancel(id);
    if (outcome.outcome === 'cancelled') {
      if (this.current?.id === id) this.stopCurrent('cancelled');
      this.emit(outcome.job);
    }
    return outcome;
  }

  onChange(listener: (job: JobStatus) => void): () => void {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }

  /** Resolves when nothing is queued or running (tests and the CLI wait on it). */
  async idle(): Promise<void> {
    while (this.draining) await this.draining;
  }

  /**
   * Stop taking jobs. The running one gets `graceMs` to finish; after that it is stopped and requeued
   * (its start given back) for the next process to run.
   */
  async stop(graceMs = Number.POSITIVE_INFINITY): Promise<void> {
    this.stopping = true;
    clearInterval(this.sweeper);
    if (!this.draining) return;
    const finished = this.draining;
    let timer: NodeJS.Timeout | undefined;
    if (Number.isFinite(graceMs)) timer = setTimeout(() => this.stopCurrent('shutdown'), graceMs);
    await finished;
    clearTimeout(timer);
  }

  private stopCurrent(reason: StopReason): void {
    if (this.current && !this.current.abort.signal.aborted) this.current.abort.abort(reason);
  }

  private emit(job: JobStatus | undefined): void {
    if (job) for (const l of this.listeners) l(job);
  }

  private async sweep(): Promise<void> {
    const { requeued, failed } = this.store.requeueExpired(this.options.maxAttempts, this.workerId);
    if (requeued.length > 0 || failed.length > 0) this.log.warn({ requeued, failed }, 'recovered jobs whose lease expired');
    for (const id of [...requeued, ...failed]) this.emit(this.store.job(id));
    await this.discardUncommittedBundles();
    this.kick();
  }

  /** A process that died between renaming a bundle into place and committing it left an unacknowledged folder. */
  private async discardUncommittedBundles(): Promise<void> {
    for (const { jobId, bundleId } of this.store.uncommittedBundles()) {
      await rm(this.store.bundleDir(bundleId), { recursive: true, force: true });
      this.store.forgetUncommittedBundle(jobId);
      this.log.warn({ job: jobId, bundle: bundleId }, 'removed a bundle its job never committed');
    }
  }

  private kick(): void {
    if (this.draining || this.stopping || this.paused) return;
    this.draining = this.drain().finally(() => {
      this.draining = null;
      if (this.store.countByState('queued') > 0) this.kick();
    });
  }

  private async drain(): Promise<void> {
    while (!this.stopping && !this.paused) {
      const claimed = this.store.claimNext(this.workerId, this.options.leaseMs);
      if (!claimed) return;
      this.emit(claimed.job);
      await this.execute(claimed);
    }
  }

  private async execute({ job, manifest: stored }: ClaimedJob): Promise<void> {
    const { id } = job;
    const owner = this.workerId;
    const log = this.log.child({ job: id, workload: job.workloadId, attempt: job.attempts });
    const abort = new AbortController();
    this.current = { id, abort };
    const heartbeat = setInterval(() => {
      if (!this.store.renewLease(id, owner, this.options.leaseMs)) this.stopCurrent('lease-lost');
    }, this.options.leaseMs / 3);
    let lastEmit = 0;
    try {
      const manifest = WorkloadManifest.parse(stored);
      const run = await runWorkload(
        this.runtime,
        manifest,
        this.store.bundlesDir,
        (fraction, message) => {
          this.store.progress(id, owner, fraction, message);
          if (Date.now() - lastEmit > 250) {
            lastEmit = Date.now();
            this.emit(this.store.job(id));
          }
        },
        {
          signal: abort.signal,
          beforeWrite: (bundleId) => {
            if (!this.store.markWriting(id, owner, bundleId)) throw new JobNotOurs('the job was cancelled or taken over while its bundle was built');
          },
        },
      );
      if (this.store.succeed(id, owner, summarizeBundle(run, manifest, id))) log.info({ bundle: run.bundleId, verdicts: run.envelope.claimVerdicts }, 'bundle written');
      else {
        // Cancelled between the pre-write check and the commit: the bundle was never acknowledged.
        await rm(run.dir, { recursive: true, force: true });
        log.warn({ bundle: run.bundleId }, 'job stopped being ours while its bundle was written: bundle removed');
      }
    } catch (err) {
      await this.settleFailure(id, err, abort.signal, log);
    } finally {
      clearInterval(heartbeat);
      this.current = undefined;
    }
    this.emit(this.store.job(id));
  }

  private async settleFailure(id: string, err: unknown, signal: AbortSignal, log: Logger): Promise<void> {
    const owner = this.workerId;
    if (signal.aborted || err instanceof JobNotOurs) {
      const why = (signal.reason as StopReason | undefined) ?? 'lease-lost';
      if (why === 'shutdown') this.store.release(id, owner);
      log.warn({ why }, 'job stopped before it finished');
      return;
    }
    const failure = failureOf(err);
    if (leavesBrowserInDoubt(failure.kind)) await this.runtime.restartBrowser();
    // A crashed browser is the machine's fault, not the manifest's: the job gets another start.
    if (failure.kind === 'browser-gone') {
      const outcome = this.store.retryOrFail(id, owner, this.options.maxAttempts, failure);
      log.error({ ...failure, outcome }, 'browser gone during the job');
    } else {
      this.store.fail(id, owner, failure.reason, failure.kind);
      log.error(failure, 'job failed');
    }
  }
}
