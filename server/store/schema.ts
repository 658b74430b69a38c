import type Database from 'libsql';

/**
 * Tables of the embedded store. A running job holds a lease (owner + expiry) renewed by its worker's
 * heartbeat; an expired lease means the worker died or hung, and the job goes back to the queue.
 */
const TABLES = `
  CREATE TABLE IF NOT EXISTS jobs (
    id TEXT PRIMARY KEY, workload_id TEXT NOT NULL, state TEXT NOT NULL, manifest TEXT NOT NULL,
    progress REAL NOT NULL DEFAULT 0, message TEXT, error TEXT, error_kind TEXT, bundle_id TEXT,
    attempts INTEGER NOT NULL DEFAULT 0, created_at TEXT NOT NULL, started_at TEXT, finished_at TEXT);
  CREATE INDEX IF NOT EXISTS jobs_state ON jobs (state, created_at);
  CREATE TABLE IF NOT EXISTS bundles (
    id TEXT PRIMARY KEY, workload_id TEXT NOT NULL, skill TEXT NOT NULL, title TEXT NOT NULL,
    created_at TEXT NOT NULL, adapter_class TEXT NOT NULL, adapter TEXT NOT NULL, verdicts TEXT NOT NULL,
    gates_passed INTEGER NOT NULL, gates_failed INTEGER NOT NULL, gates_insufficient INTEGER NOT NULL, job_id TEXT);
  CREATE INDEX IF NOT EXISTS bundles_workload ON bundles (workload_id, created_at);
  CREATE TABLE IF NOT EXISTS workers (id TEXT PRIMARY KEY, info TEXT NOT NULL, expires_at INTEGER NOT NULL);
  CREATE TABLE IF NOT EXISTS pending_bundles (bundle_id TEXT PRIMARY KEY, job_id TEXT NOT NULL, attempt INTEGER NOT NULL);
`;

/** Columns added after the first release; a data folder written by it gains them on open. */
const ADDED_JOB_COLUMNS: Record<string, string> = {
  lease_owner: 'TEXT',
  /** Epoch milliseconds. */
  lease_expires_at: 'INTEGER',
  idempotency_key: 'TEXT',
  /** Digest of the canonical JSON of the accepted manifest, to tell a replay from a reused key. */
  request_digest: 'TEXT',
  /** What the job requires of a worker (see server/lanes.ts). */
  lane: "TEXT NOT NULL DEFAULT 'any'",
  /** The worker of the latest attempt; unlike lease_owner it stays after the job finishes. */
  worker_id: 'TEXT',
  /** Epoch milliseconds before which a retried job is not claimed (backoff). */
  not_before: 'INTEGER',
};

/** Bundle columns added later: each gate's value/CI/verdict for trends, and the approved-baseline flag. */
const ADDED_BUNDLE_COLUMNS: Record<string, string> = {
  gate_points: "TEXT NOT NULL DEFAULT '[]'",
  baseline: 'INTEGER NOT NULL DEFAULT 0',
  worker_id: 'TEXT',
};

const INDEXES = `
  CREATE UNIQUE INDEX IF NOT EXISTS jobs_idempotency ON jobs (idempotency_key) WHERE idempotency_key IS NOT NULL;
  CREATE INDEX IF NOT EXISTS jobs_bundle ON bundles (job_id);
`;

export function migrate(db: Database.Database): void {
  db.exec(TABLES);
  const have = new Set((db.prepare('PRAGMA table_info(jobs)').all() as { name: string }[]).map((c) => c.name));
  for (const [name, type] of Object.entries(ADDED_JOB_COLUMNS)) if (!have.has(name)) db.exec(`ALTER TABLE jobs ADD COLUMN ${name} ${type}`);
  const bundleColumns = new Set((db.prepare('PRAGMA table_info(bundles)').all() as { name: string }[]).map((c) => c.name));
  for (const [name, type] of Object.entries(ADDED_BUNDLE_COLUMNS))
    if (!bundleColumns.has(name)) db.exec(`ALTER TABLE bundles ADD COLUMN ${name} ${type}`);
  db.exec(INDEXES);
  // A single pending bundle per job let a retry's write hide the folder a dead attempt left: one row
  // per attempt in pending_bundles now (bundle folders an attempt may have written, see JobTable.markWriting).
  if (have.has('pending_bundle_id')) {
    db.transaction(() => {
      db.exec(
        'INSERT OR IGNORE INTO pending_bundles (bundle_id, job_id, attempt) SELECT pending_bundle_id, id, attempts FROM jobs WHERE pending_bundle_id IS NOT NULL',
      );
      db.exec('ALTER TABLE jobs DROP COLUMN pending_bundle_id');
    })();
  }
}
