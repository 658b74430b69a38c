import { readdir } from 'node:fs/promises';
import path from 'node:path';
import type { BundleSummary, JobStatus } from '../../schemas/api.js';
import { verifyBundle } from '../../server/bundle/verify-bundle.js';

const FINISHED = new Set(['succeeded', 'failed', 'cancelled']);

/**
 * What "nothing lost, nothing half-written" means, read through the service's own API: every
 * accepted job finished exactly once (succeeded, or failed with a reason), no job exists that was
 * not accepted, each succeeded job has exactly one indexed bundle that verifies on disk, and the
 * bundle folder holds exactly the indexed bundles (no orphan, no temporary folder). Returns the
 * problems found; none means consistent.
 */
export async function consistencyProblems(
  base: string,
  bundlesDir: string,
  accepted: string[],
  allowFailed: RegExp | undefined = undefined,
): Promise<string[]> {
  const problems: string[] = [];
  const jobs = (await (await fetch(`${base}/v1/jobs`)).json()) as JobStatus[];
  const bundles = (await (await fetch(`${base}/v1/bundles`)).json()) as BundleSummary[];
  const extra = jobs.filter((j) => !accepted.includes(j.id));
  if (extra.length > 0) problems.push(`jobs never accepted: ${extra.map((j) => j.id).join(', ')}`);
  for (const id of accepted) {
    const job = jobs.find((j) => j.id === id);
    if (!job) {
      problems.push(`accepted job ${id} is lost`);
      continue;
    }
    if (!FINISHED.has(job.state)) problems.push(`job ${id} is still ${job.state} (${job.message})`);
    if (job.state === 'failed' && !(allowFailed?.test(job.error ?? '') ?? false))
      problems.push(`job ${id} failed: ${job.errorKind}: ${job.error}`);
    const own = bundles.filter((b) => b.jobId === id);
    if (job.state === 'succeeded') {
      if (own.length !== 1 || own[0]!.id !== job.bundleId)
        problems.push(`succeeded job ${id} has bundle ${job.bundleId} and indexed ${JSON.stringify(own.map((b) => b.id))}`);
    } else if (own.length > 0) problems.push(`${job.state} job ${id} has indexed bundles ${own.map((b) => b.id).join(', ')}`);
  }
  for (const b of bundles) {
    const check = await verifyBundle(path.join(bundlesDir, b.id));
    if (!check.ok) problems.push(`bundle ${b.id} does not verify: ${check.problems.slice(0, 3).join('; ')}`);
  }
  const folders = (await readdir(bundlesDir)).sort();
  const indexed = bundles.map((b) => b.id).sort();
  const orphans = folders.filter((f) => !indexed.includes(f));
  const missing = indexed.filter((b) => !folders.includes(b));
  if (orphans.length > 0) problems.push(`folders no job committed: ${orphans.join(', ')}`);
  if (missing.length > 0) problems.push(`indexed bundles without a folder: ${missing.join(', ')}`);
  return problems;
}

/** Poll until the service is consistent (recovery runs on timers), or fail with what is still wrong. */
export async function expectConsistent(
  base: string,
  bundlesDir: string,
  accepted: string[],
  ms = 60_000,
  allowFailed?: RegExp,
): Promise<void> {
  let problems: string[] = [];
  for (const deadline = Date.now() + ms; Date.now() < deadline; await new Promise((r) => setTimeout(r, 250))) {
    problems = await consistencyProblems(base, bundlesDir, accepted, allowFailed);
    if (problems.length === 0) return;
  }
  throw new Error(`not consistent after ${ms} ms:\n${problems.join('\n')}`);
}
