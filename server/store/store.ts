import Database from 'better-sqlite3';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import type { BundleSummary, JobState, JobStatus } from '../../schemas/api.js';

/** The embedded store: jobs and the bundle index in SQLite; bundle folders live beside it on disk. */
export class Store {
  private readonly db: Database.Database;
  readonly bundlesDir: string;

  constructor(readonly dataDir: string) {
    mkdirSync(dataDir, { recursive: true });
    this.bundlesDir = path.join(dataDir, 'bundles');
    mkdirSync(this.bundlesDir, { recursive: true });
    this.db = new Database(path.join(dataDir, 'render-evidence.sqlite'));
    this.db.pragma('journal_mode = WAL');
    this.db.pragma('synchronous = FULL');
    this.db.exec(`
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
    `);
  }

  insertJob(id: string, workloadId: string, manifest: unknown): JobStatus {
    this.db.prepare('INSERT INTO jobs (id, workload_id, state, manifest, created_at) VALUES (?, ?, ?, ?, ?)').run(id, workloadId, 'queued', JSON.stringify(manifest), new Date().toISOString());
    return this.job(id)!;
  }

  job(id: string): JobStatus | undefined {
    const row = this.db.prepare('SELECT * FROM jobs WHERE id = ?').get(id) as JobRow | undefined;
    return row && toJob(row);
  }

  jobs(limit = 100): JobStatus[] {
    return (this.db.prepare('SELECT * FROM jobs ORDER BY created_at DESC LIMIT ?').all(limit) as JobRow[]).map(toJob);
  }

  manifestOf(id: string): unknown {
    const row = this.db.prepare('SELECT manifest FROM jobs WHERE id = ?').get(id) as { manifest: string } | undefined;
    return row && (JSON.parse(row.manifest) as unknown);
  }

  countByState(state: JobState): number {
    return (this.db.prepare('SELECT COUNT(*) AS n FROM jobs WHERE state = ?').get(state) as { n: number }).n;
  }

  /** Claim the oldest queued job, atomically. */
  claimNext(): JobStatus | undefined {
    const claim = this.db.transaction(() => {
      const row = this.db.prepare("SELECT id FROM jobs WHERE state = 'queued' ORDER BY created_at, rowid LIMIT 1").get() as { id: string } | undefined;
      if (!row) return undefined;
      this.db.prepare("UPDATE jobs SET state = 'running', attempts = attempts + 1, started_at = ?, progress = 0 WHERE id = ?").run(new Date().toISOString(), row.id);
      return row.id;
    });
    const id = claim();
    return id ? this.job(id) : undefined;
  }

  progress(id: string, fraction: number, message: string): void {
    this.db.prepare('UPDATE jobs SET progress = ?, message = ? WHERE id = ?').run(fraction, message, id);
  }

  succeed(id: string, bundleId: string): void {
    this.db.prepare("UPDATE jobs SET state = 'succeeded', progress = 1, message = 'done', bundle_id = ?, finished_at = ? WHERE id = ?").run(bundleId, new Date().toISOString(), id);
  }

  fail(id: string, error: string, kind: string): void {
    this.db.prepare("UPDATE jobs SET state = 'failed', error = ?, error_kind = ?, finished_at = ? WHERE id = ?").run(error, kind, new Date().toISOString(), id);
  }

  /** After a restart, a job left running was interrupted: queue it again (its attempt count stays). */
  requeueInterrupted(): number {
    return this.db.prepare("UPDATE jobs SET state = 'queued', message = 'requeued after restart' WHERE state = 'running'").run().changes;
  }

  indexBundle(b: BundleSummary): void {
    this.db
      .prepare('INSERT OR REPLACE INTO bundles (id, workload_id, skill, title, created_at, adapter_class, adapter, verdicts, gates_passed, gates_failed, gates_insufficient, job_id) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)')
      .run(b.id, b.workloadId, b.skill, b.title, b.createdAt, b.adapterClass, b.adapter, JSON.stringify(b.claimVerdicts), b.gates.passed, b.gates.failed, b.gates.insufficient, b.jobId);
  }

  bundles(filter: { workloadId?: string; limit?: number } = {}): BundleSummary[] {
    const rows = filter.workloadId
      ? this.db.prepare('SELECT * FROM bundles WHERE workload_id = ? ORDER BY created_at DESC LIMIT ?').all(filter.workloadId, filter.limit ?? 500)
      : this.db.prepare('SELECT * FROM bundles ORDER BY created_at DESC LIMIT ?').all(filter.limit ?? 500);
    return (rows as BundleRow[]).map(toBundle);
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
  bundle_id: string | null; attempts: number; created_at: string; started_at: string | null; finished_at: string | null;
}
interface BundleRow {
  id: string; workload_id: string; skill: string; title: string; created_at: string; adapter_class: string; adapter: string; verdicts: string;
  gates_passed: number; gates_failed: number; gates_insufficient: number; job_id: string | null;
}

function toJob(r: JobRow): JobStatus {
  return {
    id: r.id, workloadId: r.workload_id, state: r.state, progress: r.progress, message: r.message, error: r.error, errorKind: r.error_kind,
    bundleId: r.bundle_id, attempts: r.attempts, createdAt: r.created_at, startedAt: r.started_at, finishedAt: r.finished_at,
  };
}

function toBundle(r: BundleRow): BundleSummary {
  return {
    id: r.id, workloadId: r.workload_id, skill: r.skill, title: r.title, createdAt: r.created_at, adapterClass: r.adapter_class, adapter: r.adapter,
    claimVerdicts: JSON.parse(r.verdicts) as BundleSummary['claimVerdicts'],
    gates: { passed: r.gates_passed, failed: r.gates_failed, insufficient: r.gates_insufficient }, jobId: r.job_id,
  };
}
