import { createHash, randomUUID } from 'node:crypto';
import { EventEmitter, once } from 'node:events';
import { type Job, Queue, QueueEvents, UnrecoverableError, Worker } from 'bullmq';
import { Redis } from 'ioredis';
import type { Logger } from 'pino';
import type { BundleSummary, JobState, JobStatus, WorkerInfo } from '../../schemas/api.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import { digestOf } from '../bundle/digest.js';
import { verifyBundle } from '../bundle/verify-bundle.js';
import { removeUncommittedBundle } from '../bundle/write-bundle.js';
import { crashPoint } from '../fault-injection.js';
import { laneOf } from '../lanes.js';
import type { BundleIndex } from '../store/bundle-index.js';
import type { CancelOutcome, EnqueueOutcome } from '../store/job-table.js';
import { type JobFailure, type JobLease, type JobQueue, type QueueOptions, QueueUnavailableError } from './job-queue.js';

/** What the job index keeps beside BullMQ's own job: its lane (which queue holds it) and the request digest. */
interface JobMeta {
  lane: string;
  requestDigest: string;
  workloadId: string;
}

/** A running job's progress as this backend stores it: the worker rides along so status can name it. */
interface Progress {
  fraction: number;
  message: string;
  workerId: string;
}

/**
 * A bundle folder an attempt may have written (field: the bundle id), recorded before the write: once
 * its job no longer runs it is removed unless that attempt committed it, whichever step the writer died at.
 */
interface PendingBundle {
  jobId: string;
}

type BullJob = Job<{ manifest: unknown } & JobMeta, BundleSummary>;

const QUEUED: ReadonlySet<string> = new Set(['waiting', 'delayed', 'prioritized', 'waiting-children', 'paused']);
const FAILURE_TEXT = /^\[([a-z-]+)\] ([\s\S]*)$/;
/** The submit lock: held for one count-and-add (milliseconds), waited for at most a few seconds. */
const LOCK_TTL_MS = 5000;
const LOCK_WAIT_MS = 5000;
const RELEASE_LOCK = "if redis.call('get', KEYS[1]) == ARGV[1] then return redis.call('del', KEYS[1]) else return 0 end";
/** ioredis's messages for a command lost with its connection. */
const CONNECTION_LOST = /Connection is closed|Stream isn't writeable|ECONNREFUSED|ECONNRESET|EPIPE/;
/** How long a request waits for a (re)connecting Redis before it is answered 503. */
const READY_WAIT_MS = 2000;

/** An idempotency key names one job on every API instance: its id is derived from the key (UUID v8 layout). */
function keyedJobId(key: string): string {
  const h = createHash('sha256').update(`idempotency-key:${key}`).digest('hex');
  return `${h.slice(0, 8)}-${h.slice(8, 12)}-8${h.slice(13, 16)}-${((parseInt(h[16]!, 16) & 0x3) | 0x8).toString(16)}${h.slice(17, 20)}-${h.slice(20, 32)}`;
}

/**
 * BullMQ on Redis: one BullMQ queue per lane, so a worker fetches only jobs it can honour. Workers
 * fetch manually (one job at a time across their lanes) and hold BullMQ's lock, which they extend
 * as their heartbeat; BullMQ's stalled-job checker returns a dead worker's job to the queue, and
 * retries use BullMQ's attempts and exponential backoff. The API tier (the instance given `index`)
 * hears completions and indexes each verified bundle into its store.
 */
export class BullmqQueue implements JobQueue {
  readonly backend = 'redis' as const;
  private readonly redis: Redis;
  /** BullMQ's fetchers and event readers block: they get their own connection that never gives up. */
  private readonly blocking: Redis;
  private readonly queues = new Map<string, Queue>();
  private readonly claimers = new Map<string, Worker>();
  private readonly listeners = new Map<string, QueueEvents>();
  private readonly events = new EventEmitter();
  private readonly key: (name: string) => string;
  private timer: NodeJS.Timeout | undefined;

  constructor(
    url: string,
    private readonly prefix: string,
    private readonly log: Logger,
    readonly options: QueueOptions,
    /** The API tier's bundle index; workers leave it out. */
    private readonly index?: BundleIndex,
  ) {
    // Requests fail at once while Redis is away (the API answers 503), rather than queueing in memory.
    this.redis = new Redis(url, { enableOfflineQueue: false, maxRetriesPerRequest: 1 });
    // Reconnect attempts repeat the same error: say it once per outage, and when it is over.
    let down = false;
    this.redis.on('error', (err) => {
      if (!down) this.log.warn({ err: err.message }, 'lost the Redis connection; reconnecting');
      down = true;
    });
    this.redis.on('ready', () => {
      if (down) this.log.info('Redis connection back');
      down = false;
    });
    this.blocking = new Redis(url, { maxRetriesPerRequest: null });
    this.blocking.on('error', () => undefined);
    this.key = (name) => `${prefix}:re:${name}`;
    this.events.setMaxListeners(0);
  }

  private queue(lane: string): Queue {
    let q = this.queues.get(lane);
    if (!q) {
      q = new Queue(lane, { connection: this.redis, prefix: this.prefix });
      // Connection trouble is reported once by the connection's own listener.
      q.on('error', () => undefined);
      this.queues.set(lane, q);
    }
    return q;
  }

  private async lanes(): Promise<string[]> {
    return this.redis.smembers(this.key('lanes'));
  }

  async submit(manifest: WorkloadManifest, idempotencyKey?: string): Promise<EnqueueOutcome> {
    return this.available('queueing a job', async () => {
      const id = idempotencyKey === undefined ? randomUUID() : keyedJobId(idempotencyKey);
      const meta: JobMeta = { lane: laneOf(manifest.requires), requestDigest: digestOf(manifest), workloadId: manifest.id };
      const replay = async (): Promise<EnqueueOutcome | undefined> => {
        const seen = await this.meta(id);
        const job = seen && (await this.job(id));
        if (seen && job) return { outcome: seen.requestDigest === meta.requestDigest ? 'replayed' : 'key-conflict', job };
        return undefined;
      };
      if (idempotencyKey !== undefined) {
        const replayed = await replay();
        if (replayed) return replayed;
      }
      // One submitter at a time across every API instance, so the cap holds between the count and the add.
      const added = await this.exclusively('submit', async (): Promise<EnqueueOutcome | undefined> => {
        const { queued, running } = await this.counts();
        if (queued + running >= this.options.queueCap) return { outcome: 'full', depth: queued + running };
        // The key was used meanwhile: answer as a replay. An index entry without its job is what a
        // submitter that died between the two writes leaves; this request adds the job.
        if ((await this.redis.hsetnx(this.key('jobs'), id, JSON.stringify(meta))) === 0) {
          const replayed = await replay();
          if (replayed) return replayed;
        }
        await this.redis.multi().sadd(this.key('lanes'), meta.lane).zadd(this.key('jobs-by-time'), Date.now(), id).exec();
        crashPoint('submit-recorded');
        await this.queue(meta.lane).add(
          manifest.id,
          { manifest, ...meta },
          {
            jobId: id,
            attempts: this.options.maxAttempts,
            backoff: { type: 'exponential', delay: this.options.retryBackoffMs },
            removeOnComplete: false,
            removeOnFail: false,
          },
        );
        crashPoint('submit-persisted');
        return undefined;
      });
      if (added) return added;
      const job = (await this.job(id))!;
      this.events.emit('job', job);
      return { outcome: 'created', job };
    });
  }

  /** Run `fn` holding a Redis lock shared by every instance on this prefix (released by its token only). */
  private async exclusively<T>(name: string, fn: () => Promise<T>): Promise<T> {
    const lock = this.key(`lock:${name}`);
    const token = randomUUID();
    for (const deadline = Date.now() + LOCK_WAIT_MS; (await this.redis.set(lock, token, 'PX', LOCK_TTL_MS, 'NX')) !== 'OK'; ) {
      if (Date.now() > deadline) throw new QueueUnavailableError(`another instance held the ${name} lock for over ${LOCK_WAIT_MS} ms`);
      await new Promise((r) => setTimeout(r, 5));
    }
    try {
      return await fn();
    } finally {
      await this.redis.eval(RELEASE_LOCK, 1, lock, token);
    }
  }

  private async meta(id: string): Promise<JobMeta | undefined> {
    const raw = await this.redis.hget(this.key('jobs'), id);
    return raw ? (JSON.parse(raw) as JobMeta) : undefined;
  }

  /** BullMQ's own job, found in the lane the index keeps for it. */
  private async bullJob(id: string): Promise<BullJob | undefined> {
    const meta = await this.meta(id);
    return meta && ((await this.queue(meta.lane).getJob(id)) as BullJob | undefined);
  }

  async job(id: string): Promise<JobStatus | undefined> {
    return this.available('reading a job', async () => {
      const cancelled = await this.redis.hget(this.key('cancelled'), id);
      if (cancelled) return JSON.parse(cancelled) as JobStatus;
      const meta = await this.meta(id);
      if (!meta) return undefined;
      const queue = this.queue(meta.lane);
      // The state before the job's data: moveToCompleted writes the return value and the state in one
      // script, so a job read as completed is then read with its bundle. Read the other way round, a
      // job completing between the two reads showed as succeeded with no bundle.
      const state = await queue.getJobState(id);
      const job = (await queue.getJob(id)) as BullJob | undefined;
      return job && statusOf(job, state);
    });
  }

  async jobs(limit = 100): Promise<JobStatus[]> {
    return this.available('listing jobs', async () => {
      const ids = await this.redis.zrevrange(this.key('jobs-by-time'), 0, limit - 1);
      return (await Promise.all(ids.map((id) => this.job(id)))).filter((j): j is JobStatus => j !== undefined);
    });
  }

  /** Give a connection that is (re)connecting a moment to become ready. */
  private async connected(): Promise<void> {
    if (this.redis.status === 'ready') return;
    // The signal takes the listeners off again: requests during a long outage must not pile them up.
    await once(this.redis, 'ready', { signal: AbortSignal.timeout(READY_WAIT_MS) }).catch(() => undefined);
  }

  /** Redis errors while it is unreachable become QueueUnavailableError; others stay what they are. */
  private async available<T>(what: string, run: () => Promise<T>): Promise<T> {
    await this.connected();
    try {
      return await run();
    } catch (err) {
      // A connection that dropped mid-command can fail it before its status leaves 'ready'.
      if (this.redis.status !== 'ready' || CONNECTION_LOST.test((err as Error).message ?? '')) {
        throw new QueueUnavailableError(`the queue's Redis is unreachable (connection ${this.redis.status}) while ${what}`);
      }
      throw err;
    }
  }

  async counts(): Promise<{ queued: number; running: number }> {
    return this.available('counting jobs', async () => {
      let queued = 0;
      let running = 0;
      for (const lane of await this.lanes()) {
        const c = await this.queue(lane).getJobCounts('waiting', 'delayed', 'prioritized', 'active');
        queued += (c.waiting ?? 0) + (c.delayed ?? 0) + (c.prioritized ?? 0);
        running += c.active ?? 0;
      }
      return { queued, running };
    });
  }

  async typicalJobSeconds(): Promise<number | undefined> {
    return this.available('timing recent jobs', async () => {
      const done: number[] = [];
      for (const lane of await this.lanes()) {
        for (const j of await this.queue(lane).getJobs(['completed'], 0, 19))
          if (j.finishedOn && j.processedOn) done.push((j.finishedOn - j.processedOn) / 1000);
      }
      return done.length > 0 ? done.reduce((a, b) => a + b, 0) / done.length : undefined;
    });
  }

  async cancel(id: string): Promise<CancelOutcome> {
    return this.available('cancelling a job', async () => {
      const job = await this.bullJob(id);
      if (!job) return { outcome: 'missing' };
      const current = (await this.job(id))!;
      if (current.state !== 'queued' && current.state !== 'running') return { outcome: 'finished', job: current };
      let was: 'queued' | 'running' = current.state;
      // A waiting job is removed so it frees its slot; one that got locked meanwhile is stopped by its worker.
      if (was === 'queued') await job.remove().catch(() => (was = 'running'));
      const cancelled: JobStatus = {
        ...current,
        state: 'cancelled',
        error: 'cancelled by request',
        errorKind: 'cancelled',
        finishedAt: new Date().toISOString(),
      };
      await this.redis.hset(this.key('cancelled'), id, JSON.stringify(cancelled));
      this.events.emit('job', cancelled);
      return { outcome: 'cancelled', was, job: cancelled };
    });
  }

  onChange(listener: (job: JobStatus) => void): () => void {
    this.events.on('job', listener);
    return () => this.events.off('job', listener);
  }

  /** The fetcher of one lane; it also runs BullMQ's stalled-job checker for that lane. */
  private claimer(lane: string): Worker {
    let w = this.claimers.get(lane);
    if (!w) {
      const { leaseMs, maxAttempts } = this.options;
      w = new Worker(lane, null, {
        connection: this.blocking,
        prefix: this.prefix,
        autorun: false,
        lockDuration: leaseMs,
        stalledInterval: Math.max(100, leaseMs / 2),
        maxStalledCount: maxAttempts - 1,
      });
      w.on('error', (err) => this.redis.status === 'ready' && this.log.warn({ err, lane }, 'BullMQ worker error'));
      void w.startStalledCheckTimer().catch((err: unknown) => this.log.warn({ err, lane }, 'stalled-job checker stopped'));
      this.claimers.set(lane, w);
    }
    return w;
  }

  async claim(workerId: string, lanes: string[]): Promise<JobLease | undefined> {
    await this.connected();
    for (const lane of lanes) {
      const token = `${workerId}:${randomUUID()}`;
      const job = (await this.claimer(lane).getNextJob(token, { block: false })) as BullJob | undefined;
      if (!job) continue;
      if (await this.redis.hexists(this.key('cancelled'), job.id!)) {
        await job.moveToFailed(new UnrecoverableError('[cancelled] cancelled by request'), token).catch(() => undefined);
        continue;
      }
      // BullMQ marks a job that stalled past maxStalledCount and leaves failing it to the next fetch.
      if (job.deferredFailure) {
        const what = `its worker stopped renewing the lock on each of its ${this.options.maxAttempts} start(s) (BullMQ: ${job.deferredFailure})`;
        await job.moveToFailed(new UnrecoverableError(`[stalled] ${what}`), token).catch(() => undefined);
        this.emit(job.id!);
        continue;
      }
      const lease = new BullLease(this, this.redis, this.key, job, token, workerId);
      await lease.progress(0, 'started');
      return lease;
    }
    return undefined;
  }

  async waitForWork(_lanes: string[], ms: number): Promise<void> {
    await new Promise((r) => setTimeout(r, ms));
  }

  async heartbeatWorker(info: WorkerInfo, ttlMs: number): Promise<void> {
    await this.connected();
    await this.redis
      .multi()
      .hset(this.key('workers'), info.id, JSON.stringify(info))
      .zadd(this.key('worker-beats'), Date.now() + ttlMs, info.id)
      .exec();
  }

  async removeWorker(id: string): Promise<void> {
    await this.connected();
    await this.redis.multi().hdel(this.key('workers'), id).zrem(this.key('worker-beats'), id).exec();
  }

  async workers(): Promise<WorkerInfo[]> {
    return this.available('listing workers', async () => {
      const now = Date.now();
      const gone = await this.redis.zrangebyscore(this.key('worker-beats'), '-inf', now);
      if (gone.length > 0)
        await this.redis
          .multi()
          .hdel(this.key('workers'), ...gone)
          .zrem(this.key('worker-beats'), ...gone)
          .exec();
      const live = await this.redis.zrangebyscore(this.key('worker-beats'), now, '+inf');
      if (live.length === 0) return [];
      const infos = await this.redis.hmget(this.key('workers'), ...live);
      return infos
        .filter((i): i is string => i !== null)
        .map((i) => JSON.parse(i) as WorkerInfo)
        .sort((a, b) => a.id.localeCompare(b.id));
    });
  }

  emit(id: string): void {
    this.job(id).then(
      (job) => job && this.events.emit('job', job),
      () => undefined,
    );
  }

  /** API tier: hear every lane's job events, index completed bundles, clean up after dead writers. */
  async start(): Promise<void> {
    await this.connected();
    if (this.redis.status !== 'ready')
      this.log.warn({ status: this.redis.status }, 'Redis is not reachable yet: requests are answered 503 until it is');
    else await this.checkPersistence();
    if (!this.index) return;
    // While Redis is away the connection's listener has said so once; the next tick after it is back catches up.
    const tick = () =>
      void (this.redis.status === 'ready' ? this.reconcile() : Promise.resolve()).catch(
        (err: unknown) => this.redis.status === 'ready' && this.log.error({ err }, 'queue reconcile failed'),
      );
    tick();
    this.timer = setInterval(tick, Math.min(2000, this.options.leaseMs / 2));
    this.timer.unref();
  }

  /** A 202 promises the job survives: say so when this Redis would lose it on a restart. */
  private async checkPersistence(): Promise<void> {
    try {
      const [, aof] = (await this.redis.config('GET', 'appendonly')) as string[];
      const [, fsync] = (await this.redis.config('GET', 'appendfsync')) as string[];
      if (aof !== 'yes')
        this.log.warn(
          'Redis runs without the append-only file: jobs accepted since its last snapshot are lost if it restarts (run it with --appendonly yes)',
        );
      else if (fsync !== 'always')
        this.log.info(
          { appendfsync: fsync },
          'Redis fsyncs its append-only file less than every write: a power loss can drop the last second of accepted jobs',
        );
    } catch {
      // Managed Redis often refuses CONFIG: nothing to say then.
    }
  }

  private async reconcile(): Promise<void> {
    const index = this.index!;
    for (const lane of await this.lanes()) {
      if (!this.listeners.has(lane)) {
        const events = new QueueEvents(lane, { connection: this.blocking, prefix: this.prefix });
        events.on('error', () => undefined);
        for (const name of ['waiting', 'active', 'progress', 'stalled', 'failed', 'removed', 'retries-exhausted'] as const)
          events.on(name, ({ jobId }: { jobId: string }) => this.emit(jobId));
        events.on('completed', ({ jobId }) => {
          this.bullJob(jobId)
            .then((job) => job && this.indexCompleted(job))
            .catch((err: unknown) => this.log.error({ err, job: jobId }, 'could not index a completed job'))
            .finally(() => this.emit(jobId));
        });
        this.listeners.set(lane, events);
      }
      // Completions this instance missed (it was down, or the event was lost) are indexed here.
      for (const job of (await this.queue(lane).getJobs(['completed'], 0, 199)) as BullJob[]) await this.indexCompleted(job);
    }
    // An attempt that died (or was stopped) while writing its bundle left a folder no job acknowledges.
    for (const [bundleId, raw] of Object.entries(await this.redis.hgetall(this.key('pending')))) {
      const { jobId } = JSON.parse(raw) as PendingBundle;
      const status = await this.job(jobId);
      // While the job runs its live attempt may be writing this very folder (BullMQ's start count can
      // move past the attempt's own, e.g. a stalled fetch): a dead attempt's folder waits until it ends.
      if (status?.state === 'running') continue;
      // Committed (the writer died before it cleared this entry): kept, and indexed above.
      if (status?.state !== 'succeeded' || status.bundleId !== bundleId) {
        if (await removeUncommittedBundle(index.bundlesDir, bundleId))
          this.log.warn({ job: jobId, bundle: bundleId }, 'removed a bundle its job never committed');
      }
      await this.redis.hdel(this.key('pending'), bundleId);
    }
  }

  /** Index a completed job's bundle once its folder on the shared path verifies. */
  private async indexCompleted(job: BullJob): Promise<void> {
    const index = this.index!;
    const summary = job.returnvalue;
    if (!summary || index.bundle(summary.id)) return;
    // A job cancelled as it committed was never acknowledged: its bundle is not indexed.
    if ((await job.getState()) !== 'completed' || (await this.redis.hexists(this.key('cancelled'), job.id!))) return;
    const check = await verifyBundle(index.bundleDir(summary.id));
    if (!check.ok) {
      this.log.error(
        { job: job.id, bundle: summary.id, problems: check.problems.slice(0, 5) },
        'a worker reported a bundle this API cannot verify on the bundle path: not indexed',
      );
      return;
    }
    crashPoint('index-verified');
    index.indexBundle(summary);
    crashPoint('indexed');
  }

  async close(): Promise<void> {
    clearInterval(this.timer);
    await Promise.all([...this.listeners.values()].map((e) => e.close()));
    await Promise.all([...this.claimers.values()].map((w) => w.close(true)));
    await Promise.all([...this.queues.values()].map((q) => q.close()));
    await Promise.all([this.redis.quit().catch(() => undefined), this.blocking.quit().catch(() => undefined)]);
  }
}

class BullLease implements JobLease {
  readonly job: JobStatus;
  readonly manifest: unknown;

  constructor(
    private readonly owner: BullmqQueue,
    private readonly redis: Redis,
    private readonly key: (name: string) => string,
    private readonly bull: BullJob,
    private readonly token: string,
    private readonly workerId: string,
  ) {
    this.manifest = bull.data.manifest;
    this.job = { ...statusOf(bull, 'active'), workerId };
  }

  async renew(): Promise<boolean> {
    if (await this.redis.hexists(this.key('cancelled'), this.bull.id!)) return false;
    return (await this.bull.extendLock(this.token, this.owner.options.leaseMs)) === 1;
  }

  async progress(fraction: number, message: string): Promise<void> {
    const p: Progress = { fraction, message, workerId: this.workerId };
    await this.bull.updateProgress(p).catch(() => undefined);
  }

  async markWriting(bundleId: string): Promise<boolean> {
    if (!(await this.renew())) return false;
    const pending: PendingBundle = { jobId: this.bull.id! };
    await this.redis.hset(this.key('pending'), bundleId, JSON.stringify(pending));
    return true;
  }

  async succeed(bundle: BundleSummary): Promise<boolean> {
    if (await this.redis.hexists(this.key('cancelled'), this.bull.id!)) return false;
    try {
      await this.bull.moveToCompleted(bundle, this.token, false);
    } catch {
      // A commit whose reply was lost (the connection dropped and the resent command was refused) has
      // still run: the job's own state says whether this bundle is the one it completed with.
      const status = await this.owner.job(this.bull.id!).catch(() => undefined);
      if (status?.state !== 'succeeded' || status.bundleId !== bundle.id) return false;
    }
    await this.redis.hdel(this.key('pending'), bundle.id);
    return true;
  }

  async fail(failure: JobFailure, retryable: boolean): Promise<'requeued' | 'failed' | 'lost'> {
    const text = `[${failure.kind}] ${failure.reason}`;
    try {
      await this.bull.moveToFailed(retryable ? new Error(text) : new UnrecoverableError(text), this.token);
    } catch {
      return 'lost';
    }
    return (await this.bull.getState()) === 'failed' ? 'failed' : 'requeued';
  }

  async release(): Promise<void> {
    await this.bull.moveToWait(this.token).catch(() => undefined);
    this.owner.emit(this.bull.id!);
  }
}

function statusOf(job: BullJob, bullState: string): JobStatus {
  const state: JobState =
    bullState === 'active' ? 'running' : bullState === 'completed' ? 'succeeded' : bullState === 'failed' ? 'failed' : 'queued';
  const progress = typeof job.progress === 'object' && job.progress !== null ? (job.progress as Partial<Progress>) : {};
  const failure = job.failedReason
    ? (FAILURE_TEXT.exec(job.failedReason) ?? [job.failedReason, job.stalledCounter > 0 ? 'stalled' : 'internal', job.failedReason])
    : undefined;
  let message: string | null = progress.message ?? null;
  if (state === 'queued') {
    if (job.stalledCounter > 0 && !failure)
      message = `requeued: its worker stopped renewing the lock (stalled ${job.stalledCounter} time(s))`;
    else if (failure) message = `requeued after ${failure[1]} on attempt ${job.attemptsMade} of ${job.opts.attempts ?? 1}: ${failure[2]}`;
    else message = QUEUED.has(bullState) && job.attemptsStarted === 0 ? 'queued' : message;
  }
  if (state === 'succeeded') message = 'done';
  return {
    id: job.id!,
    workloadId: job.data.workloadId,
    state,
    progress: state === 'succeeded' ? 1 : Math.min(1, Math.max(0, progress.fraction ?? 0)),
    message,
    error: state === 'failed' ? (failure?.[2] ?? null) : null,
    errorKind: state === 'failed' ? (failure?.[1] ?? null) : null,
    bundleId: state === 'succeeded' ? (job.returnvalue?.id ?? null) : null,
    attempts: job.attemptsStarted,
    createdAt: new Date(job.timestamp).toISOString(),
    startedAt: job.processedOn ? new Date(job.processedOn).toISOString() : null,
    finishedAt: job.finishedOn ? new Date(job.finishedOn).toISOString() : null,
    lane: job.data.lane,
    workerId: progress.workerId ?? job.returnvalue?.workerId ?? null,
  };
}
