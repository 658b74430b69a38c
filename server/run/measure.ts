import { z } from 'zod';
import type { ArmPlan } from '../../schemas/arm-plan.js';
import { resolveFramePolicy, type WorkloadManifest } from '../../schemas/manifest.js';
import { PageBuildResult, PageReadback, PageRendererInfo, PageSample } from '../../schemas/page-protocol.js';
import { PageCallError } from '../browser/page-session.js';
import { buildIdentity } from '../bundle/source-closure.js';
import { effectiveGates } from '../gates/effective-gates.js';
import { planArms } from './arm-plan.js';
import { loadReference, referenceKey, storeReference } from './reference-cache.js';
import type { ReadbackIngest, RenderSession } from './workload-runtime.js';
import { sampleUntilStopped, timingGroups, type GroupStop, type StopReason, type TimingGroup } from './sampling-plan.js';

export type { GroupStop } from './sampling-plan.js';

export interface ReadbackBytes extends PageReadback {
  bytes: Uint8Array;
}

export interface Measurement {
  info: PageRendererInfo;
  plan: ArmPlan;
  build: PageBuildResult;
  groups: TimingGroup[];
  samples: (PageSample & { round: number; group: number; position: number })[];
  stop: { reason: StopReason; seconds: number; groups: GroupStop[] };
  samplingWallMs: number;
  readbacks: ReadbackBytes[];
  /** The sweep reference, rendered here or reused from the cache by content hash. */
  reference: { key: string; hit: boolean } | null;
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

/** The overall stop: precision only if every group reached it, else the weakest group's reason. */
function overallReason(stops: GroupStop[]): StopReason {
  const order: StopReason[] = ['time-cap', 'frame-cap', 'gates-decided', 'precision-reached'];
  return order.find((r) => stops.some((s) => s.reason === r)) ?? 'precision-reached';
}

/** Rounds per look: the stop rule holds after any number, so a page that renders a block of rounds per call only changes this. */
const ROUNDS_PER_LOOK = 1;

/** The one place the run asks the page to render: these arms, back to back, one timestamp sample each. */
function renderFrames(session: RenderSession, arms: string[]): Promise<PageSample[]> {
  return session.call('frames', [arms], z.array(PageSample));
}

/** Drive one page through init, build, warm-up, auto-sampling and readback. */
export async function measure(session: RenderSession, harness: ReadbackIngest, manifest: WorkloadManifest, progress: Progress = () => undefined): Promise<Measurement> {
  const events: Measurement['events'] = [];
  const note = (event: string, detail = '') => events.push({ at: new Date().toISOString(), event, detail });
  const info = await session.call('init', [], PageRendererInfo);
  note('renderer-initialised', `${info.adapter.vendor} ${info.adapter.architecture}`);
  const planned = planArms(manifest);
  const referenceArm = planned.arms.find((a) => a.role === 'reference');
  const key = referenceArm ? referenceKey(referenceArm, info, (await buildIdentity()).sourceClosureHash) : null;
  const cached = key ? await loadReference(key) : null;
  if (cached) note('reference-cache-hit', key!);
  const plan = cached ? { ...planned, arms: planned.arms.filter((a) => a !== referenceArm) } : planned;
  const maxDim = info.limits.maxTextureDimension2D ?? 8192;
  for (const arm of plan.arms) {
    if (arm.width > maxDim || arm.height > maxDim) {
      throw new MeasurementError(`arm ${arm.name} needs ${arm.width}x${arm.height}, beyond this adapter's maxTextureDimension2D ${maxDim}`, [arm.role === 'reference' ? 'sweep' : 'resolution']);
    }
  }
  progress(0.05, 'building graph');
  const build = await session.call('build', [plan], PageBuildResult);
  note('graph-built', `${build.arms.length} arm(s), compile ${build.compileMs.toFixed(1)} ms`);

  const policy = resolveFramePolicy(manifest.framePolicy);
  const groups = timingGroups(plan, effectiveGates(manifest));
  const timed = plan.arms.filter((a) => a.timed).map((a) => a.name);
  const warmupOrder = Array.from({ length: policy.warmupFrames * timed.length }, (_, i) => timed[i % timed.length]!);
  if (warmupOrder.length > 0) await renderFrames(session, warmupOrder);
  note('warm-up-done', `${warmupOrder.length} frames`);

  const started = performance.now();
  const { samples, stops: groupStops } = await sampleUntilStopped({
    groups,
    policy,
    seed: manifest.seed,
    roundsPerLook: ROUNDS_PER_LOOK,
    render: (arms) => renderFrames(session, arms),
    elapsedSeconds: () => (performance.now() - started) / 1000,
    onLook: (frames, done, elapsedSeconds) =>
      progress(0.1 + 0.7 * Math.max(done / groups.length, Math.min(1, elapsedSeconds / policy.maxSeconds)), `sampling: ${frames} frames, ${done}/${groups.length} statistics settled`),
  });
  const samplingWallMs = performance.now() - started;
  const reason = overallReason(groupStops);
  note('sampling-stopped', `${reason}: ${groups.map((g, i) => `${g.metric} ${groupStops[i]!.reason}`).join(', ')}`);

  progress(0.85, 'reading back targets');
  const ingest = harness.openIngest();
  try {
    const meta = await session.call('readback', [ingest.url], z.array(PageReadback));
    const readbacks = meta.map((m) => {
      const bytes = ingest.take(m.slot);
      if (!bytes || bytes.byteLength !== m.byteLength) throw new PageCallError(`readback ${m.name} did not arrive intact`, 'protocol');
      return { ...m, bytes: new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength) };
    });
    note('readback-done', `${readbacks.length} targets`);
    if (key && !cached) await storeReference(key, readbacks.filter((r) => r.arm === referenceArm!.name));
    return {
      info,
      plan,
      build,
      groups,
      samples,
      stop: { reason, seconds: samplingWallMs / 1000, groups: groupStops },
      samplingWallMs,
      readbacks: [...readbacks, ...(cached ?? [])],
      reference: key ? { key, hit: cached !== null } : null,
      events,
    };
  } finally {
    ingest.close();
  }
}
