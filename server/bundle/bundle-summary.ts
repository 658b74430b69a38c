import type { BundleSummary } from '../../schemas/api.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import { gatePoint } from '../gates/baseline-regressions.js';
import type { RunResult } from '../run/run-workload.js';

/** The index row of a bundle: what lists and the dashboard show without opening it. */
export function summarizeBundle(run: RunResult, manifest: WorkloadManifest, jobId: string | null, workerId: string | null = null): BundleSummary {
  const count = (v: string) => run.gates.filter((g) => g.verdict === v).length;
  return {
    id: run.bundleId,
    workloadId: manifest.id,
    skill: manifest.skill,
    title: manifest.title,
    createdAt: run.envelope.captureSessions[0]?.finishedAt ?? new Date().toISOString(),
    adapterClass: run.envelope.captureSessions[0]?.adapterClass ?? 'unknown',
    adapter: run.adapter,
    claimVerdicts: run.envelope.claimVerdicts,
    gates: { passed: count('PASS'), failed: count('FAIL'), insufficient: count('INSUFFICIENT_EVIDENCE') },
    gatePoints: run.gates.map(gatePoint),
    baseline: false,
    jobId,
    workerId,
  };
}
