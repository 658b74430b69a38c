import path from 'node:path';
import { parseArgs } from 'node:util';
import type { CalibrationReport } from '../../schemas/calibration.js';
import { resolveFramePolicy, type WorkloadManifest } from '../../schemas/manifest.js';
import { configFromEnv } from '../config.js';
import { calibrationBundleId, calibrationReport, writeCalibration } from '../run/calibration-bundle.js';
import { RenderRuntime, runtimeOptionsFrom } from '../run/render-runtime.js';
import { runCalibration } from '../run/run-calibration.js';
import { loadManifest } from './manifest-files.js';

export const CALIBRATE_USAGE = 'render-evidence calibrate [<manifest>] [--runs N] [--out ./calibration] [--hardware-gpu]';
const DEFAULT_MANIFEST = 'workloads/ao/gtao-wall-receiver.json';
const DEFAULT_RUNS = 20;

/** The lines a person reads: decided count against what the confidence allows, position effect, MDE per frame count. */
export function calibrationLines(r: CalibrationReport, dir: string): string[] {
  const f = r.falseDecisions;
  const pct = (v: number) => `${(v * 100).toFixed(1)}%`;
  return [
    `A/A self-check of ${r.workload} on ${r.adapter} (${r.adapterClass}): ${dir}`,
    `false decisions: ${f.count.value} of ${r.runs.value} runs (${pct(f.rate.value)}, ${pct(f.interval.confidence.value)} interval ${pct(f.interval.low.value)}-${pct(f.interval.high.value)}; at most ${pct(f.nominal.value)} expected)`,
    `position effect (ms over the round median, by place in the round): ${r.positionEffect.map((p) => `${p.position.value}: ${p.ms.value >= 0 ? '+' : ''}${p.ms.value.toFixed(3)}`).join('  ') || 'none measured'}`,
    `minimum detectable effect (${pct(r.minimumDetectableEffect.power.value)} power, ${pct(r.minimumDetectableEffect.confidence.value)} confidence): ${r.minimumDetectableEffect.atFrames.map((a) => `${a.framesPerArm.value} frames/arm ${a.ms ? `${a.ms.value.toFixed(3)} ms` : 'none decidable'}`).join(', ')}`,
  ];
}

/**
 * `render-evidence calibrate`: identical arms of a workload measured N times on this adapter
 * through the real stop rule, written as a calibration folder that `verify` checks.
 */
export async function calibrateCommand(args: string[]): Promise<number> {
  const { values, positionals } = parseArgs({
    args,
    allowPositionals: true,
    options: { runs: { type: 'string' }, out: { type: 'string' }, 'hardware-gpu': { type: 'boolean', default: false } },
  });
  if (positionals.length > 1) throw new Error(`calibrate takes one manifest, got ${positionals.length}\nusage: ${CALIBRATE_USAGE}`);
  const file = positionals[0] ?? DEFAULT_MANIFEST;
  const loaded = await loadManifest(file);
  if ('error' in loaded) {
    process.stderr.write(`render-evidence calibrate: invalid manifest ${file}: ${loaded.error}\n`);
    return 2;
  }
  const { manifest } = loaded;
  const runs = values.runs !== undefined ? Number(values.runs) : (manifest.calibration?.runs ?? DEFAULT_RUNS);
  if (!Number.isInteger(runs) || runs < 2 || runs > 200)
    throw new Error(`--runs must be an integer 2-200, got ${values.runs}\nusage: ${CALIBRATE_USAGE}`);
  const config = configFromEnv(values['hardware-gpu'] ? { hardwareGpu: true } : {});
  const runtime = new RenderRuntime(runtimeOptionsFrom(config));
  const tty = process.stderr.isTTY === true;
  try {
    const { dir, report } = await calibrate(runtime, manifest, runs, path.resolve(values.out ?? 'calibration'), (i, message) => {
      if (tty) process.stderr.write(`\r\x1b[2K[${i + 1}/${runs}] ${message}`);
    });
    if (tty) process.stderr.write('\r\x1b[2K');
    process.stdout.write(`${calibrationLines(report, dir).join('\n')}\n`);
    return 0;
  } finally {
    await runtime.close();
  }
}

/** Run and write one calibration; the folder it returns has verified. */
export async function calibrate(
  runtime: RenderRuntime,
  manifest: WorkloadManifest,
  runs: number,
  out: string,
  progress?: (run: number, message: string) => void,
): Promise<{ dir: string; report: CalibrationReport }> {
  const bundleId = calibrationBundleId(manifest, new Date());
  let report: CalibrationReport | undefined;
  const dir = await writeCalibration(out, bundleId, async (runsDir) => {
    const done = await runCalibration(runtime, manifest, runs, runsDir, progress);
    report = calibrationReport({ bundleId, manifest, policy: resolveFramePolicy(manifest.framePolicy), ...done });
    return report;
  });
  return { dir, report: report! };
}
