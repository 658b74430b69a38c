import { z } from 'zod';
import { ClaimVerdicts } from './evidence-manifest.js';
import { GateComparison } from './manifest.js';

/** Bodies the HTTP API returns; OpenAPI is generated from these. */

export const JobState = z.enum(['queued', 'running', 'succeeded', 'failed', 'cancelled']);
export type JobState = z.infer<typeof JobState>;

export const JobStatus = z.strictObject({
  id: z.string(),
  workloadId: z.string(),
  state: JobState,
  progress: z.number().min(0).max(1),
  message: z.string().nullable(),
  error: z.string().nullable(),
  errorKind: z.string().nullable(),
  bundleId: z.string().nullable(),
  attempts: z.number().int(),
  createdAt: z.string(),
  startedAt: z.string().nullable(),
  finishedAt: z.string().nullable(),
  /** The lane the job waits in, named by what it requires of a worker ('any' when nothing). */
  lane: z.string(),
  /** The worker that ran (or runs) its latest attempt. */
  workerId: z.string().nullable(),
});
export type JobStatus = z.infer<typeof JobStatus>;

export const Accepted = z.strictObject({ jobId: z.string(), state: JobState, location: z.string() });

export const GateCounts = z.strictObject({ passed: z.number().int(), failed: z.number().int(), insufficient: z.number().int() });

/** One gate of a bundle as the dashboard trends it: its metric's value and CI, and the verdict. */
export const GatePoint = z.strictObject({
  id: z.string(),
  metric: z.string(),
  unit: z.string(),
  label: z.string(),
  comparison: GateComparison,
  value: z.number().nullable(),
  low: z.number().optional(),
  high: z.number().optional(),
  verdict: z.enum(['PASS', 'FAIL', 'INSUFFICIENT_EVIDENCE']),
});
export type GatePoint = z.infer<typeof GatePoint>;

export const BundleSummary = z.strictObject({
  id: z.string(),
  workloadId: z.string(),
  skill: z.string(),
  title: z.string(),
  createdAt: z.string(),
  adapterClass: z.string(),
  adapter: z.string(),
  claimVerdicts: ClaimVerdicts,
  gates: GateCounts,
  gatePoints: z.array(GatePoint),
  /** The approved baseline of its workload (at most one per workload). */
  baseline: z.boolean(),
  jobId: z.string().nullable(),
  /** The worker that measured it (every arm of a bundle runs on one worker). */
  workerId: z.string().nullable(),
});
export type BundleSummary = z.infer<typeof BundleSummary>;

export const BaselineApproval = z.strictObject({ workloadId: z.string(), bundleId: z.string() });

export const BundleDetail = z.strictObject({
  summary: BundleSummary,
  /** True when a file no longer matches its envelope entry (altered, missing, escaping the folder). */
  corrupt: z.boolean(),
  integrity: z.strictObject({ ok: z.boolean(), problems: z.array(z.string()) }),
  files: z.array(z.string()),
});

/** The answer to a bundle upload: created, or already indexed with the same envelope (nothing changed). */
export const BundleUploaded = z.strictObject({ bundleId: z.string(), created: z.boolean(), location: z.string() });

/** An uploaded bundle that failed verification: each file that does not match its envelope, or why it cannot be indexed. */
export const BundleRefused = z.strictObject({ error: z.string(), problems: z.array(z.string()) });

export const ApiError = z.strictObject({
  error: z.string(),
  issues: z.array(z.strictObject({ path: z.string(), message: z.string() })).optional(),
});
export type ApiError = z.infer<typeof ApiError>;

export const Health = z.strictObject({
  status: z.enum(['ok', 'degraded']),
  browser: z.strictObject({
    launched: z.boolean(),
    connected: z.boolean(),
    version: z.string().optional(),
    sandboxed: z.boolean().optional(),
    flags: z.array(z.string()).optional(),
    /** Launches since the service started: crashes, device losses, timeouts and recycling add one each. */
    launches: z.number().int(),
    jobsOnThisBrowser: z.number().int(),
    recycleAfterJobs: z.number().int(),
  }),
  adapter: z.strictObject({ seen: z.boolean(), adapterClass: z.string().optional(), description: z.string().optional() }),
  /** Counts are null while the queue's store (Redis) cannot be reached. */
  queue: z.strictObject({
    backend: z.enum(['sqlite', 'redis']),
    reachable: z.boolean(),
    queued: z.number().int().nullable(),
    running: z.number().int().nullable(),
    cap: z.number().int(),
  }),
  /** This process's worker, or null for an API tier started with --no-worker. */
  worker: z.strictObject({ id: z.string(), state: z.string() }).nullable(),
  /** Workers whose heartbeat is current, across every host. */
  liveWorkers: z.number().int().nullable(),
});

/** What a worker can run on: jobs are routed to it by these. */
export const WorkerCapabilities = z.strictObject({
  adapterClass: z.enum(['hardware', 'software', 'unknown']),
  /** Digest of the adapter identity document, as bundles record it. */
  adapterIdentity: z.string(),
  adapter: z.string(),
  browser: z.string(),
  maxTextureDimension2D: z.number().int(),
});
export type WorkerCapabilities = z.infer<typeof WorkerCapabilities>;

export const WorkerInfo = z.strictObject({
  id: z.string(),
  host: z.string(),
  pid: z.number().int(),
  state: z.enum(['idle', 'busy', 'draining']),
  capabilities: WorkerCapabilities,
  /** The lanes it takes jobs from. */
  lanes: z.array(z.string()),
  currentJob: z.string().nullable(),
  jobsDone: z.number().int(),
  jobsFailed: z.number().int(),
  startedAt: z.string(),
  heartbeatAt: z.string(),
});
export type WorkerInfo = z.infer<typeof WorkerInfo>;
