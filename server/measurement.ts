import type { ArmPlan } from '../schemas/arm-plan.js';
import type { GateResult, JobPhase } from '../schemas/bundle-files.js';
import type { DeviceLossRun } from '../schemas/device-loss.js';
import type { EvidenceManifest } from '../schemas/evidence-manifest.js';
import type { GateSpec, ResolvedFramePolicy } from '../schemas/manifest.js';
import type { PageBuildResult, PageReadback, PageRendererInfo, PageSample } from '../schemas/page-protocol.js';

/**
 * What a run measured and concluded, as data: the page's build and samples with their readbacks,
 * the timing analysis, and the run's result. Every stage below the orchestrator (mechanisms, gates,
 * bundle) reads these types from here, so none of them imports run/ and this module imports only schemas/.
 */

export interface MedianSequenceInterval {
  estimate: number;
  /** -Infinity / +Infinity while too few units bound that side. */
  low: number;
  high: number;
  confidence: number;
  n: number;
  /** 1-based ranks of the order statistics that bound the interval (may lie outside 1..n). */
  lowRank: number;
  highRank: number;
}

export interface Threshold {
  comparison: GateSpec['comparison'];
  value: number;
  tolerance?: number;
}

/**
 * A timing group is what one statistic is driven to precision for: a paired comparison
 * (candidate - baseline, counterbalanced ABBA/BAAB rounds) or one arm on its own (two frames a round).
 */
export interface TimingGroup {
  metric: string;
  baseline: string | null;
  candidate: string;
  /** Thresholds of the gates on this group's metric: sampling may stop once each is decided. */
  thresholds: Threshold[];
}

export type StopReason = 'precision-reached' | 'gates-decided' | 'frame-cap' | 'time-cap';

export interface GroupStop {
  reason: StopReason;
  framesPerArm: number;
  /** The confidence sequence over every unit sampled (with blocks ahead, those in flight at the stop too); the bundle reports this very interval. */
  ci: MedianSequenceInterval | undefined;
  /** Units the sequence was tuned for (the frame cap in rounds or frames). */
  horizon: number;
}

export interface ReadbackBytes extends PageReadback {
  bytes: Uint8Array;
  /** The bytes as the page encoded them for storage (absent for a reference loaded from the cache). */
  stored?: Uint8Array;
}

export interface Measurement {
  info: PageRendererInfo;
  plan: ArmPlan;
  build: PageBuildResult;
  groups: TimingGroup[];
  /** The arms of the warm-up frames the page drew before the first sampled frame, in drawing order. */
  warmup: { arms: string[] };
  samples: (PageSample & { round: number; group: number; position: number; block: number })[];
  /** Page calls of the sampling phase: each renders the rounds up to the next look as one block of frames. */
  blocks: { frames: number; wallMs: number; resolves: number }[];
  /** Page calls of the sampling phase: one per block, and one more that returns the last block when blocks are drawn ahead. */
  samplingCalls: number;
  /** Why sampling stopped, each group's stop and interval, and the policy they were decided under (resolved once, by measure). */
  stop: { reason: StopReason; seconds: number; policy: ResolvedFramePolicy; groups: GroupStop[] };
  samplingWallMs: number;
  readbacks: ReadbackBytes[];
  /** The sweep reference, rendered here or reused from the cache by content hash. */
  reference: { key: string; hit: boolean } | null;
  events: { at: string; event: string; detail: string }[];
  /** The page's device-loss probe on the primary arm, run when a gate reads a `device-loss.` metric. */
  deviceLoss?: DeviceLossRun;
}

export interface ArmSummary {
  n: number;
  mean: number;
  p50: number;
  p95: number;
  min: number;
  max: number;
  cv: number;
  /** The median's confidence sequence at the manifest's confidence. */
  medianCi: MedianSequenceInterval;
}

export interface GroupTiming {
  metric: string;
  baseline: string | null;
  candidate: string;
  /** Round deltas for a pair, frame times for a single arm. */
  n: number;
  /** The interval the stop was decided on (absent when no unit was measured). */
  ci: MedianSequenceInterval | null;
  stop: GroupStop;
  achieved: { relativeHalfWidth: number; halfWidthMs: number } | null;
  /** Median excess of each place in the round over the round median (ms), NaN where no round was complete. */
  positionEffectMs: number[];
  /** Minimum detectable effect at the run's frames per arm and at multiples of it (ms, Infinity where none is decidable). */
  mde: { framesPerArm: number; ms: number }[];
}

/** A paired delta as a share of the reference delta: what an equivalence gate compares with its margin. */
export interface DeltaShare {
  metric: string;
  candidate: string;
  reference: string;
  estimate: number;
  /** Absent with the reason when the share cannot be bounded. */
  interval: { low: number; high: number; confidence: number } | null;
  reason: string;
}

export interface TimingAnalysis {
  arms: { name: string; summary: ArmSummary | null }[];
  groups: GroupTiming[];
  shares: DeltaShare[];
  missingTimestamps: number;
  gpuMsSum: number;
  efficiency: number;
}

export interface PhaseEntry {
  phase: JobPhase;
  ms: number;
  detail: string;
}

export interface RunResult {
  bundleId: string;
  dir: string;
  envelope: EvidenceManifest;
  gates: GateResult[];
  adapter: string;
  /** Every phase of the job, the bundle's write and verification included. */
  phases: PhaseEntry[];
}

/** The power a minimum detectable effect is stated at (the usual 80%, Cohen 1988). */
export const MDE_POWER = 0.8;
