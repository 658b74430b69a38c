import path from 'node:path';
import type Database from 'libsql';
import type { BundleSummary } from '../../schemas/api.js';

/** The bundle index: one row per committed bundle (what lists, trends and the dashboard read), and where the bundle folders lie. */
export class BundleIndex {
  /** `bundlesDir` may be a shared filesystem path that workers on other hosts write into. */
  constructor(
    private readonly db: Database.Database,
    readonly bundlesDir: string,
  ) {}

  indexBundle(b: BundleSummary): void {
    this.db
      .prepare(
        'INSERT OR REPLACE INTO bundles (id, workload_id, skill, title, created_at, adapter_class, adapter, verdicts, gates_passed, gates_failed, gates_insufficient, job_id, gate_points, baseline, worker_id) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)',
      )
      .run(
        b.id,
        b.workloadId,
        b.skill,
        b.title,
        b.createdAt,
        b.adapterClass,
        b.adapter,
        JSON.stringify(b.claimVerdicts),
        b.gates.passed,
        b.gates.failed,
        b.gates.insufficient,
        b.jobId,
        JSON.stringify(b.gatePoints),
        b.baseline ? 1 : 0,
        b.workerId,
      );
  }

  bundles(filter: { workloadId?: string | undefined; limit?: number } = {}): BundleSummary[] {
    const rows = filter.workloadId
      ? this.db
          .prepare('SELECT * FROM bundles WHERE workload_id = ? ORDER BY created_at DESC LIMIT ?')
          .all(filter.workloadId, filter.limit ?? 500)
      : this.db.prepare('SELECT * FROM bundles ORDER BY created_at DESC LIMIT ?').all(filter.limit ?? 500);
    return (rows as BundleRow[]).map(toBundle);
  }

  /** Every workload's latest `perWorkload` bundles, newest first within each, workloads by their latest run. */
  workloadHistories(perWorkload: number): BundleSummary[][] {
    const rows = this.db
      .prepare(
        'SELECT * FROM (SELECT *, ROW_NUMBER() OVER (PARTITION BY workload_id ORDER BY created_at DESC) AS n FROM bundles) WHERE n <= ? ORDER BY workload_id, created_at DESC',
      )
      .all(perWorkload) as BundleRow[];
    const byWorkload = new Map<string, BundleSummary[]>();
    for (const r of rows) {
      const list = byWorkload.get(r.workload_id) ?? [];
      list.push(toBundle(r));
      byWorkload.set(r.workload_id, list);
    }
    return [...byWorkload.values()].sort((a, b) => b[0]!.createdAt.localeCompare(a[0]!.createdAt));
  }

  /** Mark one bundle the approved baseline of its workload (clearing any other); false when there is no such bundle. */
  approveBaseline(workloadId: string, bundleId: string): boolean {
    return this.db.transaction(() => {
      const row = this.db.prepare('SELECT 1 FROM bundles WHERE id = ? AND workload_id = ?').get(bundleId, workloadId);
      if (!row) return false;
      this.db.prepare('UPDATE bundles SET baseline = 0 WHERE workload_id = ? AND baseline = 1').run(workloadId);
      this.db.prepare('UPDATE bundles SET baseline = 1 WHERE id = ?').run(bundleId);
      return true;
    })();
  }

  /** Every workload's approved baseline, however old. */
  baselines(): Map<string, BundleSummary> {
    const rows = this.db.prepare('SELECT * FROM bundles WHERE baseline = 1').all() as BundleRow[];
    return new Map(rows.map((r) => [r.workload_id, toBundle(r)]));
  }

  baselineOf(workloadId: string): BundleSummary | undefined {
    const row = this.db.prepare('SELECT * FROM bundles WHERE workload_id = ? AND baseline = 1').get(workloadId) as BundleRow | undefined;
    return row && toBundle(row);
  }

  bundle(id: string): BundleSummary | undefined {
    const row = this.db.prepare('SELECT * FROM bundles WHERE id = ?').get(id) as BundleRow | undefined;
    return row && toBundle(row);
  }

  bundleDir(id: string): string {
    return path.join(this.bundlesDir, id);
  }
}

interface BundleRow {
  id: string;
  workload_id: string;
  skill: string;
  title: string;
  created_at: string;
  adapter_class: string;
  adapter: string;
  verdicts: string;
  gates_passed: number;
  gates_failed: number;
  gates_insufficient: number;
  job_id: string | null;
  gate_points: string;
  baseline: number;
  worker_id: string | null;
}

function toBundle(r: BundleRow): BundleSummary {
  return {
    id: r.id,
    workloadId: r.workload_id,
    skill: r.skill,
    title: r.title,
    createdAt: r.created_at,
    adapterClass: r.adapter_class,
    adapter: r.adapter,
    claimVerdicts: JSON.parse(r.verdicts) as BundleSummary['claimVerdicts'],
    gates: { passed: r.gates_passed, failed: r.gates_failed, insufficient: r.gates_insufficient },
    gatePoints: JSON.parse(r.gate_points) as BundleSummary['gatePoints'],
    baseline: r.baseline === 1,
    jobId: r.job_id,
    workerId: r.worker_id,
  };
}
