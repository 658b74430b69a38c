import { randomUUID } from 'node:crypto';
import type { Logger } from 'pino';
import type { JobStatus } from '../../schemas/api.js';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { summarizeBundle } from '../bundle/bundle-summary.js';
import { failureOf } from '../run/failure.js';
import type { RenderRuntime } from '../run/render-runtime.js';
import { runWorkload } from '../run/run-workload.js';
import type { Store } from '../store/store.js';

/**
 * Jobs are persisted before they are acknowledged and run one at a time: one GPU, one render job.
 * Listeners hear about every state change (the dashboard's live view uses them).
 */
export class JobQueue {
  private running: Promise<void> | null = null;
  private stopped = false;
  private readonly listeners = new Set<(job: JobStatus) => void>();

  constructor(
    private readonly store: Store,
    private readonly runtime: RenderRuntime,
    private readonly log: Logger,
  ) {}

  /** Resume after a restart: jobs that were running are queued again, then the queue drains. */
  start(): void {
    const requeued = this.store.requeueInterrupted();
    if (requeued > 0) this.log.warn({ requeued }, 'requeued jobs interrupted by a restart');
    this.kick();
  }

  submit(manifest: WorkloadManifest): JobStatus {
    const job = this.store.insertJob(randomUUID(), manifest.id, manifest);
    this.emit(job);
    this.kick();
    return job;
  }

  onChange(listener: (job: JobStatus) => void): () => void {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }

  /** Resolves when nothing is queued or running (tests and the CLI wait on it). */
  async idle(): Promise<void> {
    while (this.running) await this.running;
  }

  async stop(): Promise<void> {
    this.stopped = true;
    await this.idle();
  }

  private emit(job: JobStatus | undefined): void {
    if (job) for (const l of this.listeners) l(job);
  }

  private kick(): void {
    if (this.running || this.stopped) return;
    this.running = this.drain().finally(() => {
      this.running = null;
      if (!this.stopped && this.store.countByState('queued') > 0) this.kick();
    });
  }

  private async drain(): Promise<void> {
    for (let job = this.store.claimNext(); job && !this.stopped; job = this.store.claimNext()) {
      this.emit(job);
      await this.execute(job);
    }
  }

  private async execute(job: JobStatus): Promise<void> {
    const id = job.id;
    const log = this.log.child({ job: id, workload: job.workloadId });
    const manifest = WorkloadManifest.parse(this.store.manifestOf(id));
    let lastEmit = 0;
    try {
      const run = await runWorkload(this.runtime, manifest, this.store.bundlesDir, (fraction, message) => {
        this.store.progress(id, fraction, message);
        if (Date.now() - lastEmit > 250) {
          lastEmit = Date.now();
          this.emit(this.store.job(id));
        }
      });
      this.store.indexBundle(summarizeBundle(run, manifest, id));
      this.store.succeed(id, run.bundleId);
      log.info({ bundle: run.bundleId, verdicts: run.envelope.claimVerdicts }, 'bundle written');
    } catch (err) {
      const { kind, reason } = failureOf(err);
      if (kind === 'browser-gone' || kind === 'device-lost') await this.runtime.restartBrowser();
      this.store.fail(id, reason, kind);
      log.error({ kind, reason }, 'job failed');
    }
    this.emit(this.store.job(id));
  }
}
