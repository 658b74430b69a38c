import { readFile, stat } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import type { CaptureSessionDocument, JobPhase, PerformanceEnvelope } from '../schemas/bundle-files.js';
import { WorkloadManifest } from '../schemas/manifest.js';
import { readBundleFile } from '../server/bundle/bundle-file.js';
import type { PhaseEntry } from '../server/measurement.js';
import type { RenderRuntime } from '../server/run/render-runtime.js';
import { type RunControl, runWorkload } from '../server/run/run-workload.js';

/** Phases spent inside the page (its calls) rather than in the driver, the browser launch or the disk. */
export const IN_PAGE: readonly JobPhase[] = ['renderer-init', 'graph-build', 'warm-up', 'sampling', 'readback', 'references', 'extremes'];

export const loadManifest = async (file: string, over: Record<string, unknown> = {}) =>
  WorkloadManifest.parse({ ...JSON.parse(await readFile(file, 'utf8')), ...over });

/** Bytes a bundle keeps on disk: every file the envelope lists, and the envelope. */
export async function bundleBytes(dir: string): Promise<number> {
  const envelope = await readBundleFile(dir, 'evidence-manifest.json');
  const listed = envelope.files.reduce((s, f) => s + ('byteLength' in f ? f.byteLength : 0), 0);
  return listed + (await stat(path.join(dir, 'evidence-manifest.json'))).size;
}

/**
 * The 1-minute load average of this machine when a figure was taken: on a software adapter the
 * "GPU" is CPU threads, so every figure here moves with what else runs on the cores.
 */
export const loadAverage = () => `load ${os.loadavg()[0]!.toFixed(1)} on ${os.cpus().length} cores`;

export const phaseLine = (phases: { phase: string; ms: number }[]) =>
  phases.map((p) => `${p.phase} ${p.ms >= 1000 ? `${(p.ms / 1000).toFixed(1)} s` : `${p.ms.toFixed(0)} ms`}`).join(', ');
export const sumPhases = (phases: { phase: string; ms: number }[], which: readonly string[]) =>
  phases.filter((p) => which.includes(p.phase)).reduce((s, p) => s + p.ms, 0);
export const phasesOf = (doc: CaptureSessionDocument) => doc.phases.map((p) => ({ phase: p.phase, ms: p.ms.value, detail: p.detail }));

export interface JobFigures {
  phases: PhaseEntry[];
  perf: PerformanceEnvelope;
  bytes: number;
  wallMs: number;
}

/** One job through runWorkload, with what the bench prints about it. */
export async function benchJob(
  runtime: RenderRuntime,
  manifest: WorkloadManifest,
  out: string,
  control: RunControl = {},
): Promise<JobFigures> {
  const t0 = performance.now();
  const run = await runWorkload(runtime, manifest, out, undefined, control);
  const wallMs = performance.now() - t0;
  return {
    phases: run.phases,
    perf: await readBundleFile(run.dir, 'performance-envelope.json'),
    bytes: await bundleBytes(run.dir),
    wallMs,
  };
}

/** The harness figures of one job: frames, GPU and wall time of sampling, efficiency and overhead per frame. */
export function harnessLine(f: JobFigures): string {
  const h = f.perf.harness;
  const frames = f.perf.stop.samples.value;
  return `frames ${String(frames).padStart(4)} in ${String(h.blocks.value).padStart(3)} call(s)  gpu ${h.gpuMsSum.value.toFixed(0).padStart(6)} ms  wall ${h.wallMsSampling.value.toFixed(0).padStart(6)} ms  efficiency ${h.efficiency?.value.toFixed(3) ?? 'n/a'}  overhead ${h.overheadMsPerFrame?.value.toFixed(2) ?? 'n/a'} ms/frame`;
}
