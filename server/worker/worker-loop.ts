import { randomUUID } from 'node:crypto';
import os from 'node:os';
import type { Logger } from 'pino';
import type { BundleSummary, WorkerCapabilities, WorkerInfo } from '../../schemas/api.js';
import { crashPoint } from '../fault-injection.js';
import { lanesServedBy } from '../lanes.js';
import type { JobFailure, JobLease, JobQueue } from '../queue/job-queue.js';

/** Why this worker stopped its own running job. */
type StopReason = 'cancelled' | 'shutdown' | 'lease-lost';

/** Thrown from the pre-write hook when the job stopped being ours while its bundle was built. */
export class JobNotOurs extends Error {}

/** What a job's work produced: the index row, and the folder to remove if the commit is refused. */
export interface ProcessedJob {
  summary: BundleSummary;
  dir: string;
}

/** Does one job's work; throws on failure. `classify` tells the loop whether another start may help. */
export interface JobProcessor {
  process(lease: JobLease, control: { signal: AbortSignal; workerId: string }): Promise<ProcessedJob>;
  classify(err: unknown): Promise<{ failure: JobFailure; retryable: boolean }>;
  /** Remove what a job wrote when its commit was refused. */
  discard(dir: string): Promise<void>;
}

export interface WorkerLoopOptions {
  /** How often an idle worker looks for work when nothing wakes it sooner. */
  idlePollMs: number;
  /** Wait before probing the adapter again after a probe failed. */
  probeRetryMs: number;
}

/**
 * One worker: claims a job from its lanes, runs it under a renewed lease, commits or fails it, one
 * at a time (one GPU, one render job). Heartbeats go to the queue's worker registry; a cancelled or
 * taken-over job is noticed on the next renewal and its page closed.
 */
export class WorkerLoop {
  readonly id = `${os.hostname()}-${process.pid}-${randomUUID().slice(0, 8)}`;
  private lanes: string[] = [];
  private capabilities: WorkerCapabilities | undefined;
  private stopping = false;
  private running: Promise<void> | undefined;
  private current: { id: string; abort: AbortController } | undefined;
  private wake: (() => void) | undefined;
  private registry: NodeJS.Timeout | undefined;
  private jobsDone = 0;
  private jobsFailed = 0;
  private readonly startedAt = new Date().toISOString();
  private readonly unsubscribe: () => void;

  constructor(
    private readonly queue: JobQueue,
    private readonly processor: JobProcessor,
    /** Asks the worker's browser for its adapter; until it answers the worker claims nothing. */
    private readonly probe: () => Promise<WorkerCapabilities>,
    private readonly log: Logger,
    private readonly options: WorkerLoopOptions = { idlePollMs: 500, probeRetryMs: 5000 },
  ) {
    // A cancel heard from the queue stops the page at once; the heartbeat catches the rest.
    this.unsubscribe = queue.onChange((job) => {
      if (job.state === 'cancelled' && this.current?.id === job.id) this.stopCurrent('cancelled');
    });
  }

  get state(): WorkerInfo['state'] | 'starting' {
    return this.stopping ? 'draining' : !this.capabilities ? 'starting' : this.current ? 'busy' : 'idle';
  }

  /** The registry entry; none until the adapter is known. */
  info(): WorkerInfo | undefined {
    const { state, capabilities } = this;
    if (!capabilities || state === 'starting') return undefined;
    return {
      id: this.id,
      host: os.hostname(),
      pid: process.pid,
      state,
      capabilities,
      lanes: this.lanes,
      currentJob: this.current?.id ?? null,
      jobsDone: this.jobsDone,
      jobsFailed: this.jobsFailed,
      startedAt: this.startedAt,
      heartbeatAt: new Date().toISOString(),
    };
  }

  /** How long a heartbeat vouches for this worker in the registry. */
  private get heartbeatMs(): number {
    return Math.min(1000, this.queue.options.leaseMs / 3);
  }

  start(): void {
    this.running = this.loop();
  }

  private beat(): void {
    const info = this.info();
    if (info)
      void this.queue
        .heartbeatWorker(info, this.heartbeatMs * 5)
        .catch((err: unknown) => this.log.warn({ err }, 'worker heartbeat failed'));
  }

  /** Learn the adapter (retrying while the browser cannot start), then register. */
  private async register(): Promise<void> {
    while (!this.stopping && !this.capabilities) {
      try {
        this.capabilities = await this.probe();
        this.lanes = lanesServedBy(this.capabilities);
        this.log.info({ worker: this.id, capabilities: this.capabilities, lanes: this.lanes }, 'worker ready');
      } catch (err) {
        this.log.error({ err, worker: this.id }, `could not probe the adapter; retrying in ${this.options.probeRetryMs} ms`);
        await this.pause(this.options.probeRetryMs);
      }
    }
    this.beat();
    this.registry = setInterval(() => this.beat(), this.heartbeatMs);
    this.registry.unref();
  }

  private pause(ms: number): Promise<void> {
    return new Promise<void>((resolve) => {
      const timer = setTimeout(resolve, ms);
      this.wake = () => {
        clearTimeout(timer);
        resolve();
      };
    });
  }

  /**
   * Drain: take no more jobs. The running one gets `graceMs` to finish; after that it is stopped and
   * released to the queue for another worker.
   */
  async stop(graceMs = Number.POSITIVE_INFINITY): Promise<void> {
    this.stopping = true;
    this.wake?.();
    this.beat();
    let timer: NodeJS.Timeout | undefined;
    if (Number.isFinite(graceMs)) timer = setTimeout(() => this.stopCurrent('shutdown'), graceMs);
    await this.running;
    clearTimeout(timer);
    clearInterval(this.registry);
    this.unsubscribe();
    await this.queue.removeWorker(this.id).catch(() => undefined);
  }

  private async loop(): Promise<void> {
    await this.register();
    let failing = false;
    while (!this.stopping) {
      let lease: JobLease | undefined;
      try {
        lease = await this.queue.claim(this.id, this.lanes);
        if (failing) this.log.info('claiming jobs again');
        failing = false;
      } catch (err) {
        // Once per outage (the queue's store is away), not every poll.
        if (!failing) this.log.error({ err }, 'could not claim a job; retrying');
        failing = true;
      }
      if (lease) {
        crashPoint('claimed');
        await this.execute(lease);
      } else await Promise.race([this.queue.waitForWork(this.lanes, this.options.idlePollMs), this.pause(this.options.idlePollMs)]);
    }
  }

  private stopCurrent(reason: StopReason): void {
    if (this.current && !this.current.abort.signal.aborted) this.current.abort.abort(reason);
  }

  private async execute(lease: JobLease): Promise<void> {
    const { job } = lease;
    const log = this.log.child({ job: job.id, workload: job.workloadId, attempt: job.attempts, worker: this.id });
    const abort = new AbortController();
    this.current = { id: job.id, abort };
    const heartbeat = setInterval(() => {
      lease.renew().then(
        (ours) => ours || this.stopCurrent('lease-lost'),
        (err: unknown) => log.warn({ err }, 'lease renewal failed'),
      );
    }, this.heartbeatMs);
    try {
      const done = await this.processor.process(lease, { signal: abort.signal, workerId: this.id });
      if (await lease.succeed(done.summary)) {
        crashPoint('committed');
        this.jobsDone++;
        log.info({ bundle: done.summary.id, verdicts: done.summary.claimVerdicts }, 'bundle written');
      } else {
        // Cancelled or taken over between the pre-write check and the commit: never acknowledged.
        await this.processor.discard(done.dir);
        log.warn({ bundle: done.summary.id }, 'job stopped being ours while its bundle was written: bundle removed');
      }
    } catch (err) {
      // The queue's store can be away too (Redis down): the job is then left to lapse and be recovered.
      await this.settleFailure(lease, err, abort.signal, log).catch((settleErr: unknown) =>
        log.error(
          { err: settleErr, cause: err instanceof Error ? err.message : String(err) },
          'could not settle the job; it goes back to the queue when its lease lapses',
        ),
      );
    } finally {
      clearInterval(heartbeat);
      this.current = undefined;
    }
  }

  private async settleFailure(lease: JobLease, err: unknown, signal: AbortSignal, log: Logger): Promise<void> {
    if (signal.aborted || err instanceof JobNotOurs) {
      const why = (signal.reason as StopReason | undefined) ?? 'lease-lost';
      // Shutdown gives the job back. Otherwise settle it as cancelled where it is still ours (on BullMQ
      // a cancelled job would else hold its lock until it lapsed); a job taken over refuses this.
      if (why === 'shutdown') await lease.release();
      else await lease.fail({ kind: 'cancelled', reason: `stopped: ${why}` }, false);
      log.warn({ why }, 'job stopped before it finished');
      return;
    }
    const { failure, retryable } = await this.processor.classify(err);
    const outcome = await lease.fail(failure, retryable);
    if (outcome === 'failed') this.jobsFailed++;
    log.error({ ...failure, outcome }, 'job did not finish');
  }
}
