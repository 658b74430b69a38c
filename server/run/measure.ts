import { z } from 'zod';
import type { ArmPlan } from '../../schemas/arm-plan.js';
import { resolveFramePolicy, type WorkloadManifest } from '../../schemas/manifest.js';
import { PageBuildResult, PageFrameBlock, PageReadback, PageRendererInfo, type FrameMode, type PageSample } from '../../schemas/page-protocol.js';
import type { PageSession } from '../browser/browser-driver.js';
import { PageCallError } from '../browser/browser-driver.js';
import type { HarnessServer } from '../harness/harness-server.js';
import { buildIdentity } from '../bundle/source-closure.js';
import { effectiveGates } from '../gates/effective-gates.js';
import { planArms } from './arm-plan.js';
import { nextBlockRounds } from './block-plan.js';
import type { PhaseClock } from './job-phases.js';
import { loadReference, referenceKey, storeReference } from './reference-cache.js';
import { decideStop, groupValues, roundOrder, timingGroups, type StopReason, type TimedSample, type TimingGroup } from './sampling-plan.js';

export interface ReadbackBytes extends PageReadback {
  bytes: Uint8Array;
}

export interface GroupStop {
  reason: StopReason;
  framesPerArm: number;
}

export interface Measurement {
  info: PageRendererInfo;
  plan: ArmPlan;
  build: PageBuildResult;
  groups: TimingGroup[];
  samples: (PageSample & { round: number; group: number; block: number })[];
  /** Page calls of the sampling phase: each renders `rounds` rounds as one block of frames. */
  blocks: { frames: number; rounds: number; wallMs: number; resolves: number }[];
  frameMode: FrameMode;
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

/** Sum of `ms` over the entries whose arm has `role`. */
function msOfRole(plan: ArmPlan, role: string, entries: { arm: string; ms: number }[]): number {
  const names = new Set(plan.arms.filter((a) => a.role === role).map((a) => a.name));
  return entries.filter((e) => names.has(e.arm)).reduce((s, e) => s + e.ms, 0);
}

/**
 * Drive one page through init, build, warm-up, auto-sampling and readback. Sampling renders blocks
 * of rounds, one page call each, from one look of the stopping rule to the next (block-plan.ts);
 * `roundsPerCall` fixes the block instead (the bench's one-round-per-call comparison). The reference and the
 * extremes are built and read back with the other arms; their share of those calls is timed as
 * phases of their own (the page reports each arm's compile and each view's readback).
 */
export async function measure(session: PageSession, harness: HarnessServer, manifest: WorkloadManifest, progress: Progress, clock: PhaseClock, roundsPerCall?: number): Promise<Measurement> {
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
  const maxDim = info.limits.maxTextureDimension2D ?? 8192;
  for (const arm of plan.arms) {
    if (arm.width > maxDim || arm.height > maxDim) {
      throw new MeasurementError(`arm ${arm.name} needs ${arm.width}x${arm.height}, beyond this adapter's maxTextureDimension2D ${maxDim}`, [arm.role === 'reference' ? 'sweep' : 'resolution']);
    }
  }
  progress(0.05, 'building graph');
  const buildStarted = performance.now();
  const build = await session.call('build', [plan], PageBuildResult);
  const buildMs = performance.now() - buildStarted;
  note('graph-built', `${build.arms.length} arm(s), compile ${build.compileMs.toFixed(1)} ms`);
  const compileOf = (role: string) => msOfRole(plan, role, build.arms.map((a) => ({ arm: a.name, ms: a.compileMs })));
  referenceMs += compileOf('reference');
  let extremesMs = compileOf('extreme');
  clock.add('graph-build', buildMs - compileOf('reference') - extremesMs, `${build.arms.length} arm(s) built and first drawn; the reference's and extremes' share is in their own phases`);

  const policy = resolveFramePolicy(manifest.framePolicy);
  const groups = timingGroups(plan, effectiveGates(manifest));
  const timed = plan.arms.filter((a) => a.timed).map((a) => a.name);
  const warmupOrder = Array.from({ length: policy.warmupFrames * timed.length }, (_, i) => timed[i % timed.length]!);
  const warmup = await clock.time('warm-up', async () => (warmupOrder.length > 0 ? await session.call('frames', [warmupOrder, policy.frames], PageFrameBlock) : null), `${warmupOrder.length} frames`);
  note('warm-up-done', `${warmupOrder.length} frames`);

  const samples: Measurement['samples'] = [];
  const blocks: Measurement['blocks'] = [];
  const stops: (GroupStop | undefined)[] = groups.map(() => undefined);
  const perRound = (g: TimingGroup) => (g.baseline === null ? 4 : 2);
  // The pace of a round before any was sampled: the warm-up's, frame for frame.
  let msPerFrame = warmup && warmup.samples.length > 0 ? warmup.wallMs / warmup.samples.length : NaN;
  const started = performance.now();
  for (let round = 0; stops.some((s) => s === undefined); ) {
    const active = groups.map((g, i) => ({ g, i })).filter(({ i }) => stops[i] === undefined);
    const roundOrderOf = active.flatMap(({ g, i }) => roundOrder(g).map((arm) => ({ arm, group: i })));
    const rounds =
      roundsPerCall ??
      nextBlockRounds({
        roundsDone: round,
        minRounds: Math.max(...active.map(({ g }) => Math.ceil(policy.minSamples / perRound(g)))),
        maxRounds: Math.max(...active.map(({ g }) => Math.ceil(policy.maxSamples / perRound(g)))),
        msPerRound: msPerFrame * roundOrderOf.length,
        secondsLeft: policy.maxSeconds - (performance.now() - started) / 1000,
      });
    const order = Array.from({ length: rounds }, (_, r) => roundOrderOf.map((o) => ({ ...o, round: round + r }))).flat();
    // Reported before the block, which may be the whole sampling phase: a job says it is sampling once it is.
    const done = stops.filter(Boolean).length;
    const elapsed = (performance.now() - started) / 1000;
    progress(0.1 + 0.7 * Math.max(done / groups.length, Math.min(1, elapsed / policy.maxSeconds)), `sampling: ${samples.length} frames, ${done}/${groups.length} statistics settled, next block ${order.length} frames`);
    const block = await session.call('frames', [order.map((o) => o.arm), policy.frames], PageFrameBlock);
    if (block.samples.length !== order.length) throw new PageCallError(`page returned ${block.samples.length} frames for a block of ${order.length}`, 'protocol');
    block.samples.forEach((f, k) => samples.push({ ...f, round: order[k]!.round, group: order[k]!.group, block: blocks.length }));
    blocks.push({ frames: order.length, rounds, wallMs: block.wallMs, resolves: block.resolves });
    round += rounds;
    msPerFrame = samples.reduce((s, f) => s + f.wallMs, 0) / samples.length;
    const elapsedSeconds = (performance.now() - started) / 1000;
    for (const { g, i } of active) {
      const framesPerArm = round * perRound(g);
      const d = decideStop({ values: groupValues(samples as TimedSample[], i, g), framesPerArm, elapsedSeconds, policy, seed: manifest.seed, thresholds: g.thresholds });
      if (d.stop) stops[i] = { reason: d.reason!, framesPerArm };
    }
  }
  const samplingWallMs = performance.now() - started;
  clock.add('sampling', samplingWallMs, `${samples.length} frames`);
  const groupStops = stops as GroupStop[];
  const reason = overallReason(groupStops);
  note('sampling-stopped', `${reason}: ${groups.map((g, i) => `${g.metric} ${groupStops[i]!.reason}`).join(', ')}`);

  progress(0.85, 'reading back targets');
  const ingest = harness.openIngest();
  try {
    const readbackStarted = performance.now();
    const meta = await session.call('readback', [ingest.url], z.array(PageReadback));
    const readbacks = meta.map((m) => {
      const bytes = ingest.take(m.slot);
      if (!bytes || bytes.byteLength !== m.byteLength) throw new PageCallError(`readback ${m.name} did not arrive intact`, 'protocol');
      return { ...m, bytes: new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength) };
    });
    const readbackMs = performance.now() - readbackStarted;
    note('readback-done', `${readbacks.length} targets`);
    const ofRole = (role: string) => msOfRole(plan, role, meta);
    extremesMs += ofRole('extreme');
    referenceMs += ofRole('reference');
    clock.add('readback', readbackMs - ofRole('extreme') - ofRole('reference'), `${readbacks.length} targets in all`);
    if (key && !cached) {
      const storeStarted = performance.now();
      await storeReference(key, readbacks.filter((r) => r.arm === referenceArm!.name));
      referenceMs += performance.now() - storeStarted;
    }
    if (key) clock.add('references', referenceMs, cached ? 'reference cache hit: loaded, not rendered' : 'reference rendered, read back and cached');
    const extremes = plan.arms.filter((a) => a.role === 'extreme').length;
    if (extremes > 0) clock.add('extremes', extremesMs, `${extremes} extreme(s) built and read back`);
    return {
      info,
      plan,
      build,
      groups,
      samples,
      stop: { reason, seconds: samplingWallMs / 1000, groups: groupStops },
      samplingWallMs,
      blocks,
      frameMode: policy.frames,
      readbacks: [...readbacks, ...(cached ?? [])],
      reference: key ? { key, hit: cached !== null } : null,
      events,
    };
  } finally {
    ingest.close();
  }
}
