import { randomBytes } from 'node:crypto';
import { mkdir, readFile, rename, rm, writeFile } from 'node:fs/promises';
import path from 'node:path';
import type { AdapterClass } from '../../schemas/bundle-files.js';
import type { BundleFileName } from '../../schemas/bundle-layout.js';
import { CalibrationReport } from '../../schemas/calibration.js';
import type { ResolvedFramePolicy, WorkloadManifest } from '../../schemas/manifest.js';
import { BundleFileError, readBundleFile } from '../bundle/bundle-file.js';
import { json, measured as M, num } from '../bundle/labels.js';
import { verifyBundle } from '../bundle/verify-bundle.js';
import { MDE_POWER } from '../measurement.js';
import { AA_GROUP, type AaRun, calibrationSummary, readAaRun } from './calibration.js';

export const CALIBRATION_FILE = 'calibration.json' satisfies BundleFileName;

/** calibration.json for A/A runs already written under `runs/` of the calibration folder. */
export function calibrationReport(input: {
  bundleId: string;
  manifest: WorkloadManifest;
  policy: ResolvedFramePolicy;
  adapter: string;
  adapterClass: AdapterClass;
  runs: AaRun[];
}): CalibrationReport {
  const s = calibrationSummary(input.runs, input.policy);
  const confidence = num(input.policy.confidence, 'probability', 'Authored', 'manifest framePolicy confidence');
  const src = `${s.runs} A/A runs of ${input.manifest.id} (identical arms ${AA_GROUP.baseline} and ${AA_GROUP.candidate}), ${input.adapter}`;
  return CalibrationReport.parse({
    schemaVersion: 2,
    bundleId: input.bundleId,
    kind: 'aa-calibration',
    workload: input.manifest.id,
    adapter: input.adapter,
    adapterClass: input.adapterClass,
    createdAt: new Date().toISOString(),
    framePolicy: input.runs[0]!.framePolicy,
    runs: num(s.runs, 'runs', 'Authored', 'calibrate --runs, else the manifest calibration.runs'),
    falseDecisions: {
      count: M(s.falseDecisions, 'runs', `runs whose reported confidence sequence excluded 0, ${src}`),
      rate: M(s.rate, 'ratio', `false decisions / runs, ${src}`),
      nominal: num(s.nominal, 'ratio', 'Derived', '1 - framePolicy confidence: the most a time-uniform confidence sequence allows'),
      interval: {
        low: M(s.interval.low, 'ratio', 'Clopper-Pearson exact binomial interval'),
        high: M(s.interval.high, 'ratio', 'Clopper-Pearson exact binomial interval'),
        confidence,
      },
    },
    positionEffect: s.positionEffectMs.map((p) => ({
      position: num(p.position, 'index', 'Measured', 'place of the frame in its round'),
      ms: M(p.ms, 'ms', `median over runs of each run's position effect, ${src}`),
    })),
    minimumDetectableEffect: {
      power: num(MDE_POWER, 'probability', 'Authored', 'conventional 80% power (Cohen 1988)'),
      confidence,
      atFrames: s.mde.map((d) => ({
        framesPerArm: num(d.framesPerArm, 'frames', 'Authored', 'frame counts doubling from framePolicy.minSamples, and the cap'),
        ...(Number.isFinite(d.ms)
          ? {
              ms: M(
                d.ms,
                'ms',
                `smallest shift decided with ${MDE_POWER * 100}% power at this frame count, from every run's round deltas about its own median, ${src}`,
              ),
            }
          : {}),
      })),
    },
    runBundles: input.runs.map((r) => ({
      bundleId: r.bundleId,
      path: `runs/${r.bundleId}`,
      envelopeSha256: r.envelopeSha256,
      decided: r.decided,
      stop: r.stop,
      framesPerArm: M(r.framesPerArm, 'frames', 'frames per arm this run sampled'),
      ...(r.estimate !== undefined ? { estimate: M(r.estimate, 'ms', 'median round delta b - a of this run') } : {}),
    })),
  });
}

export function calibrationBundleId(manifest: WorkloadManifest, at: Date): string {
  const stamp = at
    .toISOString()
    .replace(/[-:]/g, '')
    .replace(/\.\d+Z$/, 'Z');
  return `${manifest.id}-aa-calibration.${stamp}.${randomBytes(4).toString('hex')}`;
}

/**
 * A calibration folder is whole or absent: runs are written into a temporary sibling, the report
 * beside them, the folder verified there and then renamed into place.
 */
export async function writeCalibration(
  outDir: string,
  bundleId: string,
  fill: (runsDir: string) => Promise<CalibrationReport>,
): Promise<string> {
  const finalDir = path.join(outDir, bundleId);
  const tempDir = path.join(outDir, `.tmp-${bundleId}`);
  await mkdir(path.join(tempDir, 'runs'), { recursive: true });
  try {
    const report = await fill(path.join(tempDir, 'runs'));
    await writeFile(path.join(tempDir, CALIBRATION_FILE), json(report));
    const check = await verifyCalibration(tempDir);
    if (!check.ok) throw new Error(`calibration failed verification after writing: ${check.problems.join('; ')}`);
    await rename(tempDir, finalDir);
    return finalDir;
  } catch (err) {
    await rm(tempDir, { recursive: true, force: true });
    throw err;
  }
}

/**
 * Validate calibration.json, verify every run bundle and its envelope hash, and re-derive the
 * false-decision count from the runs' own performance envelopes.
 */
export async function verifyCalibration(dir: string): Promise<{ ok: boolean; problems: string[] }> {
  let report: CalibrationReport;
  try {
    report = await readBundleFile(dir, CALIBRATION_FILE);
  } catch (err) {
    if (err instanceof BundleFileError) return { ok: false, problems: err.problems };
    throw err;
  }
  const problems: string[] = [];
  let decided = 0;
  for (const r of report.runBundles) {
    const runDir = path.join(dir, r.path);
    const v = await verifyBundle(runDir);
    problems.push(...v.problems.map((p) => `${r.path}: ${p}`));
    if (!v.ok) continue;
    const again = await readAaRun(runDir);
    if (again.envelopeSha256 !== r.envelopeSha256)
      problems.push(`${r.path}: evidence-manifest.json sha256 differs from ${CALIBRATION_FILE}`);
    if (again.decided !== r.decided)
      problems.push(`${r.path}: decided is ${again.decided} in its performance envelope, ${r.decided} in ${CALIBRATION_FILE}`);
    if (again.decided) decided++;
  }
  if (problems.length === 0 && decided !== report.falseDecisions.count.value)
    problems.push(`falseDecisions.count: ${report.falseDecisions.count.value} in ${CALIBRATION_FILE}, ${decided} in the run bundles`);
  if (report.runs.value !== report.runBundles.length)
    problems.push(`runs: ${report.runs.value}, but ${report.runBundles.length} run bundles are listed`);
  return { ok: problems.length === 0, problems };
}

/** `render-evidence verify` on either kind of folder: a calibration (calibration.json) or an evidence bundle. */
export async function verifyFolder(dir: string): Promise<{ ok: boolean; problems: string[] }> {
  const isCalibration = await readFile(path.join(dir, CALIBRATION_FILE)).then(
    () => true,
    () => false,
  );
  return isCalibration ? verifyCalibration(dir) : verifyBundle(dir);
}
