import { z } from 'zod';
import { type ArmPlan, primaryArmName } from '../../schemas/arm-plan.js';
import { DeviceLossRun } from '../../schemas/device-loss.js';
import { resolveFramePolicy, type WorkloadManifest } from '../../schemas/manifest.js';
import { type FrameMode, PageBuildResult, PageFrameBlock, PageReadback, PageRendererInfo } from '../../schemas/page-protocol.js';
import { READBACK_UPLOAD } from '../../schemas/readback-upload.js';
import { PageCallError } from '../browser/page-session.js';
import { buildIdentity } from '../bundle/source-closure.js';
import { effectiveGates } from '../gates/effective-gates.js';
import { bytesPerChannel } from '../image/readback.js';
import { decodeReadback } from '../image/readback-codec.js';
import type { GroupStop, Measurement, StopReason, TimingGroup } from '../measurement.js';
import { resolutionProblem } from './adapter-fit.js';
import { planArms } from './arm-plan.js';
import { nextBlockRounds } from './block-plan.js';
import type { PhaseClock } from './job-phases.js';
import { loadReference, referenceKey, storeReference } from './reference-cache.js';
import {
  FRAMES_PER_ARM_PER_ROUND,
  framesPerRound,
  type LoopState,
  sampleUntilStopped,
  timingGroups,
  warmupOrder,
} from './sampling-plan.js';
import { uploadedReadbacks } from './uploaded-readbacks.js';
import type { ReadbackIngest, RenderSession } from './workload-runtime.js';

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

/** The checks of a block the page returns: the arms asked for, in that order. */
function checkedBlock(block: PageFrameBlock, arms: string[]): PageFrameBlock {
  if (block.samples.length !== arms.length || block.samples.some((s, i) => s.arm !== arms[i]))
    throw new PageCallError(
      `page rendered [${block.samples.map((s) => s.arm).join(', ')}] for a block of [${arms.join(', ')}]`,
      'protocol',
    );
  return block;
}

/** The one place the run asks the page to render and wait: these arms, in this order, as one block. */
async function renderFrames(session: RenderSession, arms: string[], mode: FrameMode): Promise<PageFrameBlock> {
  return checkedBlock(await session.call('frames', [arms, mode], PageFrameBlock), arms);
}

/**
 * Blocks rendered ahead: each call draws its arms and returns the block drawn by the call before,
 * so the page renders one block while the run looks at the previous one (null before there is one).
 */
function framesAhead(session: RenderSession, mode: FrameMode): (arms: string[]) => Promise<PageFrameBlock | null> {
  let drawing: string[] | null = null;
  return async (arms) => {
    const block = await session.call('framesAhead', [arms, mode], PageFrameBlock.nullable());
    const asked = drawing;
    drawing = arms.length > 0 ? arms : null;
    if (!asked) {
      if (block) throw new PageCallError('page returned a block before one was drawn', 'protocol');
      return null;
    }
    if (!block) throw new PageCallError('page returned no block for the one in flight', 'protocol');
    return checkedBlock(block, asked);
  };
}

/** The packed texels of a readback the page encoded; null when its bytes do not decode to them. */
function decodedReadback(stored: Uint8Array, m: PageReadback): Uint8Array | null {
  try {
    return decodeReadback(stored, m.width, m.height, m.channels * bytesPerChannel(m.texelType));
  } catch {
    return null;
  }
}

/** Sum of `ms` over the entries whose arm has `role`. */
function msOfRole(plan: ArmPlan, role: string, entries: { arm: string; ms: number }[]): number {
  const names = new Set(plan.arms.filter((a) => a.role === role).map((a) => a.name));
  return entries.filter((e) => names.has(e.arm)).reduce((s, e) => s + e.ms, 0);
}

/** Where a gate reads a `device-loss.` metric: the page loses a device under the primary arm and rebuilds it. */
async function probeDeviceLoss(session: RenderSession, manifest: WorkloadManifest, plan: ArmPlan, clock: PhaseClock) {
  if (!effectiveGates(manifest).some((g) => g.metric.startsWith('device-loss.'))) return null;
  const primary = plan.arms.find((a) => a.name === primaryArmName(manifest)) ?? plan.arms[0]!;
  return clock.time(
    'device-loss',
    () => session.call('deviceLossRebuild', [primary, true], DeviceLossRun),
    (r) => `arm ${primary.name}: device destroyed, ${r.after.length} view(s) after the rebuild`,
  );
}

export interface MeasureOptions {
  /** About this many frames per page call, in whole rounds, instead of blocks sized by the look schedule (the bench's per-frame method). */
  framesPerCall?: number | undefined;
  /** Called once sampling is over: nothing timed runs on this browser after it. */
  onSampled?: () => void;
}

/**
 * Drive one page through init, build, warm-up, auto-sampling and readback. Each look of the
 * stopping rule is one page call rendering the block of rounds up to it (block-plan.ts sizes them;
 * `framesPerCall` fixes them instead). The reference and the extremes are built and read back with
 * the other arms; their share of those calls is timed as phases of their own (the page reports each
 * arm's compile and each view's readback).
 */
export async function measure(
  session: RenderSession,
  harness: ReadbackIngest,
  manifest: WorkloadManifest,
  progress: Progress,
  clock: PhaseClock,
  options: MeasureOptions = {},
): Promise<Measurement> {
  const { framesPerCall } = options;
  const events: Measurement['events'] = [];
  const note = (event: string, detail = '') => events.push({ at: new Date().toISOString(), event, detail });
  const info = await clock.time('renderer-init', () => session.call('init', [], PageRendererInfo));
  const referenceStarted = performance.now();
  note('renderer-initialised', `${info.adapter.vendor} ${info.adapter.architecture}`);
  const planned = planArms(manifest);
  const referenceArm = planned.arms.find((a) => a.role === 'reference');
  const key = referenceArm ? referenceKey(referenceArm, info, (await buildIdentity()).sourceClosureHash) : null;
  const cached = key ? await loadReference(key) : null;
  if (cached) note('reference-cache-hit', key!);
  let referenceMs = performance.now() - referenceStarted;
  const plan = cached ? { ...planned, arms: planned.arms.filter((a) => a !== referenceArm) } : planned;
  const tooLarge = resolutionProblem(manifest, info.limits.maxTextureDimension2D ?? 8192);
  if (tooLarge) throw new MeasurementError(tooLarge.message, tooLarge.path);
  progress(0.05, 'building graph');
  const buildStarted = performance.now();
  const build = await session.call('build', [plan], PageBuildResult);
  const buildMs = performance.now() - buildStarted;
  note('graph-built', `${build.arms.length} arm(s), compile ${build.compileMs.toFixed(1)} ms`);
  const compileOf = (role: string) =>
    msOfRole(
      plan,
      role,
      build.arms.map((a) => ({ arm: a.name, ms: a.compileMs })),
    );
  referenceMs += compileOf('reference');
  let extremesMs = compileOf('extreme');
  clock.add(
    'graph-build',
    buildMs - compileOf('reference') - extremesMs,
    `${build.arms.length} arm(s) built and first drawn; the reference's and extremes' share is in their own phases`,
  );

  const policy = resolveFramePolicy(manifest.framePolicy);
  const groups = timingGroups(plan, effectiveGates(manifest));
  const timed = plan.arms.filter((a) => a.timed).map((a) => a.name);
  const warmupArms = warmupOrder(policy.warmupFrames, timed);
  const warmup = await clock.time(
    'warm-up',
    async () => (warmupArms.length > 0 ? await renderFrames(session, warmupArms, policy.frames) : null),
    `${warmupArms.length} frames`,
  );
  note('warm-up-done', `${warmupArms.length} frames`);

  const blocks: Measurement['blocks'] = [];
  // The pace of a frame before any was sampled: the warm-up's; then the sampling wall per frame returned.
  let msPerFrame = warmup && warmup.samples.length > 0 ? warmup.wallMs / warmup.samples.length : NaN;
  let framesReturned = 0;
  let samplingCalls = 0;
  const started = performance.now();
  const elapsedSeconds = () => (performance.now() - started) / 1000;
  // A fixed number of frames per call (the bench's per-frame method) waits for each call's frames;
  // blocks sized by the look schedule are rendered one ahead.
  const ahead = framesPerCall === undefined;
  const blockRounds = (state: LoopState, active: readonly TimingGroup[]) => {
    const framesOfRound = active.reduce((n, g) => n + framesPerRound(g), 0);
    if (framesPerCall !== undefined) return Math.max(1, Math.round(framesPerCall / framesOfRound));
    return nextBlockRounds({
      roundsDone: state.roundsDone,
      minRounds: Math.ceil(policy.minSamples / FRAMES_PER_ARM_PER_ROUND),
      maxRounds: Math.ceil(policy.maxSamples / FRAMES_PER_ARM_PER_ROUND),
      msPerRound: msPerFrame * framesOfRound,
      // The block in flight takes its share of the time left first.
      secondsLeft: policy.maxSeconds - elapsedSeconds() - (state.framesInFlight * msPerFrame) / 1000,
    });
  };
  const next = ahead ? framesAhead(session, policy.frames) : (arms: string[]) => renderFrames(session, arms, policy.frames);
  const { samples, stops: groupStops } = await sampleUntilStopped({
    groups,
    policy,
    seed: manifest.seed,
    roundsPerLook: blockRounds,
    ahead,
    render: async (arms) => {
      // Reported before the block, which may be the whole sampling phase: a job says it is sampling once it is.
      progress(
        0.1 + 0.7 * Math.min(1, elapsedSeconds() / policy.maxSeconds),
        `sampling: block ${blocks.length + 1}, ${arms.length} frames`,
      );
      const block = await next(arms);
      samplingCalls++;
      if (!block) return [];
      blocks.push({ frames: block.samples.length, wallMs: block.wallMs, resolves: block.resolves });
      framesReturned += block.samples.length;
      msPerFrame = (performance.now() - started) / framesReturned;
      return block.samples.map((f) => ({ ...f, block: blocks.length - 1 }));
    },
    elapsedSeconds,
    onLook: (frames, done, elapsedSeconds) =>
      progress(
        0.1 + 0.7 * Math.max(done / groups.length, Math.min(1, elapsedSeconds / policy.maxSeconds)),
        `sampling: ${frames} frames, ${done}/${groups.length} statistics settled`,
      ),
  });
  const samplingWallMs = performance.now() - started;
  clock.add(
    'sampling',
    samplingWallMs,
    `${samples.length} frames in ${blocks.length} block(s), ${policy.frames}${ahead ? ', each drawn while the last was looked at' : ''}`,
  );
  options.onSampled?.();
  const reason = overallReason(groupStops);
  note('sampling-stopped', `${reason}: ${groups.map((g, i) => `${g.metric} ${groupStops[i]!.reason}`).join(', ')}`);

  progress(0.85, 'reading back targets');
  const ingest = harness.openIngest();
  try {
    const readbackStarted = performance.now();
    const meta = await session.call('readback', [ingest.url], z.array(PageReadback));
    const upload = uploadedReadbacks(ingest.take(READBACK_UPLOAD), meta);
    const readbacks = meta.map((m, i) => {
      const stored = upload?.[i];
      const bytes = stored ? decodedReadback(stored, m) : null;
      if (!stored || !bytes || bytes.byteLength !== m.byteLength)
        throw new PageCallError(`readback ${m.name} did not arrive intact`, 'protocol');
      return { ...m, bytes, stored: new Uint8Array(stored.buffer, stored.byteOffset, stored.byteLength) };
    });
    const readbackMs = performance.now() - readbackStarted;
    note('readback-done', `${readbacks.length} targets`);
    const ofRole = (role: string) => msOfRole(plan, role, meta);
    extremesMs += ofRole('extreme');
    referenceMs += ofRole('reference');
    clock.add('readback', readbackMs - ofRole('extreme') - ofRole('reference'), `${readbacks.length} targets in all`);
    if (key && !cached) {
      const storeStarted = performance.now();
      await storeReference(
        key,
        readbacks.filter((r) => r.arm === referenceArm!.name),
      );
      referenceMs += performance.now() - storeStarted;
    }
    if (key)
      clock.add(
        'references',
        referenceMs,
        cached ? 'reference cache hit: loaded, not rendered' : 'reference rendered, read back and cached',
      );
    const deviceLoss = await probeDeviceLoss(session, manifest, plan, clock);
    if (deviceLoss) note('device-loss-probed', deviceLoss.afterError ?? `${deviceLoss.after.length} view(s) read back after the rebuild`);
    const extremes = plan.arms.filter((a) => a.role === 'extreme').length;
    if (extremes > 0) clock.add('extremes', extremesMs, `${extremes} extreme(s) built and read back`);
    return {
      info,
      plan,
      build,
      groups,
      warmup: { arms: warmup?.samples.map((f) => f.arm) ?? [] },
      samples,
      stop: { reason, seconds: samplingWallMs / 1000, policy, groups: groupStops },
      samplingWallMs,
      blocks,
      samplingCalls,
      readbacks: [...readbacks, ...(cached ?? [])],
      reference: key ? { key, hit: cached !== null } : null,
      events,
      ...(deviceLoss ? { deviceLoss } : {}),
    };
  } finally {
    ingest.close();
  }
}
