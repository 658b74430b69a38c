import type { WorkloadManifest } from '../../schemas/manifest.js';
import { devicePixelSize } from '../../schemas/manifest.js';
import { PageBuildResult, PageReadback, PageRendererInfo, PageSample } from '../../schemas/page-protocol.js';
import { z } from 'zod';
import type { PageSession } from '../browser/browser-driver.js';
import { PageCallError } from '../browser/browser-driver.js';
import type { HarnessServer } from '../harness/harness-server.js';
import { decideStop, roundOrder, targetValues, type StopReason, type TimedSample } from './sampling-plan.js';

export interface ReadbackBytes extends PageReadback {
  bytes: Uint8Array;
}

export interface Measurement {
  info: PageRendererInfo;
  build: PageBuildResult;
  samples: (PageSample & { round: number })[];
  stop: { reason: StopReason; seconds: number };
  samplingWallMs: number;
  readbacks: ReadbackBytes[];
  events: { at: string; event: string; detail: string }[];
}

export class MeasurementError extends Error {
  constructor(
    message: string,
    readonly field?: (string | number)[],
  ) {
    super(message);
  }
}

export type Progress = (fraction: number, message: string) => void;

/** Drive one page through init, build, warm-up, auto-sampling and readback. */
export async function measure(session: PageSession, harness: HarnessServer, manifest: WorkloadManifest, progress: Progress = () => undefined): Promise<Measurement> {
  const events: Measurement['events'] = [];
  const note = (event: string, detail = '') => events.push({ at: new Date().toISOString(), event, detail });
  const info = await session.call('init', [], PageRendererInfo);
  note('renderer-initialised', `${info.adapter.vendor} ${info.adapter.architecture}`);
  const { width, height } = devicePixelSize(manifest);
  const maxDim = info.limits.maxTextureDimension2D ?? 8192;
  if (width > maxDim || height > maxDim) {
    throw new MeasurementError(`resolution ${width}x${height} exceeds this adapter's maxTextureDimension2D ${maxDim}`, ['resolution']);
  }
  progress(0.05, 'building graph');
  const build = await session.call('build', [manifest, width, height], PageBuildResult);
  note('graph-built', `${build.arms.length} arm(s), compile ${build.compileMs.toFixed(1)} ms`);

  const arms = build.arms.map((a) => a.name);
  const policy = manifest.framePolicy;
  const warmupOrder = Array.from({ length: policy.warmupFrames }, (_, i) => arms[i % arms.length]!);
  if (warmupOrder.length > 0) await session.call('frames', [warmupOrder], z.array(PageSample));
  note('warm-up-done', `${warmupOrder.length} frames`);

  const samples: Measurement['samples'] = [];
  const started = performance.now();
  let reason: StopReason | undefined;
  for (let round = 0; reason === undefined; round++) {
    const frames = await session.call('frames', [roundOrder(arms)], z.array(PageSample));
    for (const f of frames) samples.push({ ...f, round });
    const framesPerArm = samples.length / arms.length;
    const elapsedSeconds = (performance.now() - started) / 1000;
    const decision = decideStop({ values: targetValues(samples as TimedSample[], arms), framesPerArm, elapsedSeconds, policy, seed: manifest.seed });
    reason = decision.stop ? decision.reason : undefined;
    progress(0.1 + 0.7 * Math.min(1, Math.max(framesPerArm / policy.maxSamples, elapsedSeconds / policy.maxSeconds)), `sampling: ${samples.length} frames`);
  }
  const samplingWallMs = performance.now() - started;
  note('sampling-stopped', reason);

  progress(0.85, 'reading back targets');
  const ingest = harness.openIngest();
  try {
    const meta = await session.call('readback', [ingest.url], z.array(PageReadback));
    const readbacks = meta.map((m) => {
      const bytes = ingest.take(m.name);
      if (!bytes || bytes.byteLength !== m.byteLength) throw new PageCallError(`readback ${m.name} did not arrive intact`, 'protocol');
      return { ...m, bytes: new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength) };
    });
    note('readback-done', `${readbacks.length} targets`);
    return { info, build, samples, stop: { reason, seconds: samplingWallMs / 1000 }, samplingWallMs, readbacks, events };
  } finally {
    ingest.close();
  }
}
