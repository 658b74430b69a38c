import type { BundleSummary, JobStatus, WorkerInfo } from '../../schemas/api.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import type { ServiceConfig } from '../config.js';
import type { CancelOutcome, EnqueueOutcome } from '../store/job-table.js';

export interface QueueOptions {
  /** Queued plus running jobs past which submit answers 'full'. */
  queueCap: number;
  /** Starts a job gets before an interruption (browser crash, stalled worker) fails it. */
  maxAttempts: number;
  /** Lease (BullMQ: lock) of a running job; its worker renews it every third of this. */
  leaseMs: number;
  /** First retry delay after an interruption; doubles each retry. */
  retryBackoffMs: number;
}

export function queueOptionsFrom(config: ServiceConfig): QueueOptions {
  return { queueCap: config.queueCap, maxAttempts: config.maxAttempts, leaseMs: config.leaseMs, retryBackoffMs: config.retryBackoffMs };
}

/** The queue's store cannot be reached (Redis down): the HTTP tier answers 503 instead of waiting. */
export class QueueUnavailableError extends Error {}

/** Why a job stopped without succeeding, as the worker classified it. */
export interface JobFailure {
  kind: string;
  reason: string;
}

/**
 * A running job held by one worker. Every change is conditional on still holding it: a worker whose
 * job was cancelled or taken over (its lease expired) cannot write over what came after.
 */
export interface JobLease {
  readonly job: JobStatus;
  readonly manifest: unknown;
  /** The heartbeat: false when the job is no longer ours (cancelled, or taken after an expiry). */
  renew(): Promise<boolean>;
  progress(fraction: number, message: string): Promise<void>;
  /** Just before a bundle is renamed into place: false when the job is no longer ours to write. */
  markWriting(bundleId: string): Promise<boolean>;
  /** Commit the written bundle; false when the job stopped being ours first. */
  succeed(bundle: BundleSummary): Promise<boolean>;
  /** Retryable failures go back to the queue (with backoff) until `maxAttempts` starts; others fail now. */
  fail(failure: JobFailure, retryable: boolean): Promise<'requeued' | 'failed' | 'lost'>;
  /** Graceful shutdown: the job goes back to the queue for another worker. */
  release(): Promise<void>;
}

/**
 * The durable job queue, one interface over the embedded SQLite backend and BullMQ on Redis. Jobs
 * are persisted before `submit` resolves; a worker claims them under a lease it renews, and jobs of
 * a worker that died go back to the queue (stalled-job recovery) with bounded starts.
 */
export interface JobQueue {
  readonly backend: 'sqlite' | 'redis';
  readonly options: QueueOptions;
  submit(manifest: WorkloadManifest, idempotencyKey?: string): Promise<EnqueueOutcome>;
  job(id: string): Promise<JobStatus | undefined>;
  /** Newest first. */
  jobs(limit?: number): Promise<JobStatus[]>;
  /** Jobs waiting or being worked on: what the queue cap bounds. */
  counts(): Promise<{ queued: number; running: number }>;
  /** Mean seconds of recent succeeded jobs (for Retry-After). */
  typicalJobSeconds(): Promise<number | undefined>;
  /** Cancel a queued or running job; a running one's worker notices on its next heartbeat and writes no bundle. */
  cancel(id: string): Promise<CancelOutcome>;
  /** Hear every job change (the dashboard's live view). */
  onChange(listener: (job: JobStatus) => void): () => void;

  /** Claim the oldest job in the first of `lanes` that has one. */
  claim(workerId: string, lanes: string[]): Promise<JobLease | undefined>;
  /** Resolves when a job may have arrived in one of `lanes`, or after `ms`. */
  waitForWork(lanes: string[], ms: number): Promise<void>;
  /** A worker's heartbeat into the registry; it drops out when the heartbeats stop. */
  heartbeatWorker(info: WorkerInfo, ttlMs: number): Promise<void>;
  removeWorker(id: string): Promise<void>;
  /** Workers whose heartbeat is current. */
  workers(): Promise<WorkerInfo[]>;

  /** Recover stalled jobs and index finished bundles, now and periodically. */
  start(): Promise<void>;
  close(): Promise<void>;
}
