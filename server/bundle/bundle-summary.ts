import type { BundleSummary } from '../../schemas/api.js';
import type { GateResult } from '../../schemas/bundle-files.js';
import type { EvidenceManifest } from '../../schemas/evidence-manifest.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import { gatePoint } from '../gates/baseline-regressions.js';
import type { RunResult } from '../measurement.js';
import { adapterLabel } from './adapter-class.js';
import type { BundleContents } from './read-bundle.js';

interface SummaryParts {
  bundleId: string;
  manifest: Pick<WorkloadManifest, 'id' | 'skill' | 'title'>;
  envelope: EvidenceManifest;
  gates: GateResult[];
  adapter: string;
  jobId: string | null;
  workerId: string | null;
}

function summaryOf(p: SummaryParts): BundleSummary {
  const count = (v: string) => p.gates.filter((g) => g.verdict === v).length;
  return {
    id: p.bundleId,
    workloadId: p.manifest.id,
    skill: p.manifest.skill,
    title: p.manifest.title,
    createdAt: p.envelope.captureSessions[0]?.finishedAt ?? new Date().toISOString(),
    adapterClass: p.envelope.captureSessions[0]?.adapterClass ?? 'unknown',
    adapter: p.adapter,
    claimVerdicts: p.envelope.claimVerdicts,
    gates: { passed: count('PASS'), failed: count('FAIL'), insufficient: count('INSUFFICIENT_EVIDENCE') },
    gatePoints: p.gates.map(gatePoint),
    baseline: false,
    jobId: p.jobId,
    workerId: p.workerId,
  };
}

/** The index row of a bundle: what lists and the dashboard show without opening it. */
export function summarizeBundle(
  run: RunResult,
  manifest: WorkloadManifest,
  jobId: string | null,
  workerId: string | null = null,
): BundleSummary {
  return summaryOf({ bundleId: run.bundleId, manifest, envelope: run.envelope, gates: run.gates, adapter: run.adapter, jobId, workerId });
}

/** The index row of a bundle read back from its folder (a CI run's upload, a static report), measured by the producer it records. */
export function summarizeBundleContents(b: BundleContents, jobId: string | null = null): BundleSummary {
  return summaryOf({
    bundleId: b.envelope.bundleId,
    manifest: b.workload,
    envelope: b.envelope,
    gates: b.gates.gates,
    adapter: adapterLabel(b.renderer),
    jobId,
    workerId: b.session.producer.workerId,
  });
}
