import { z } from 'zod';
import { ClaimName, LabelledNumber, Sha256, Slug, Verdict } from './labelled.js';
import { Feature, GateComparison } from './manifest.js';

/** Normative companion files of a bundle. Every number is a LabelledNumber except schemaVersion. */

const L = LabelledNumber;
const header = { schemaVersion: z.literal(2), bundleId: z.string().min(1) };
/** A readback target: `<arm>.<view>`. */
const TargetName = z.string().regex(/^[a-z0-9][a-z0-9-]*\.[a-z0-9][a-z0-9-]*$/, '<arm>.<view>');

export const Interval = z.strictObject({ low: L, high: L, confidence: L });
export type Interval = z.infer<typeof Interval>;

/** A metric a run produced: a labelled value, with a confidence interval when it was sampled. */
export const MetricValue = z.strictObject({ ...LabelledNumber.shape, ci: Interval.optional() });
export type MetricValue = z.infer<typeof MetricValue>;

export const AdapterClass = z.enum(['hardware', 'software', 'unknown']);
export type AdapterClass = z.infer<typeof AdapterClass>;
/** What ran the renderer page: a headless Chromium page, or the same page module in Node on Dawn's binding (dawn.node). */
export const RuntimeKind = z.enum(['chromium', 'dawn-node']);
export type RuntimeKind = z.infer<typeof RuntimeKind>;

export const RendererInfo = z.strictObject({
  ...header,
  runtime: RuntimeKind,
  browser: z.strictObject({ version: z.string(), userAgent: z.string(), flags: z.array(z.string()) }),
  adapter: z.strictObject({
    vendor: z.string(),
    architecture: z.string(),
    device: z.string(),
    description: z.string(),
    isFallbackAdapter: z.boolean(),
  }),
  adapterClass: AdapterClass,
  features: z.array(z.string()),
  limits: z.record(z.string(), L),
  isWebGPUBackend: z.literal(true),
  timestampQuerySupported: z.boolean(),
  reversedDepthBuffer: z.boolean(),
  threeRevision: z.string(),
});
export type RendererInfo = z.infer<typeof RendererInfo>;

export const Attachment = z.strictObject({
  name: z.string().min(1),
  format: z.string().min(1),
  type: z.string().min(1),
  width: L,
  height: L,
  bytes: L,
  neededBy: z.array(Feature.or(z.literal('output'))),
});
export type Attachment = z.infer<typeof Attachment>;

export const PassRecord = z.strictObject({ name: z.string().min(1), kind: z.string().min(1), attachments: z.array(Attachment) });
export const ArmGraph = z.strictObject({
  name: Slug,
  role: z.string().min(1),
  features: z.array(Feature),
  passes: z.array(PassRecord),
  nodeCounts: z.record(z.string(), L),
  attachmentBytes: L,
});
export type ArmGraph = z.infer<typeof ArmGraph>;
export const PipelineGraph = z.strictObject({ ...header, graphKind: z.string(), arms: z.array(ArmGraph).min(1) });
export type PipelineGraph = z.infer<typeof PipelineGraph>;

export const StopReason = z.enum(['precision-reached', 'gates-decided', 'frame-cap', 'time-cap']);
/** stats is absent when no frame of the arm produced a timestamp: no zeros stand in for a measurement. */
export const ArmTiming = z.strictObject({
  name: Slug,
  samples: L,
  stats: z.strictObject({ mean: L, p50: L, p95: L, min: L, max: L, cv: L.optional(), medianCi: Interval.optional() }).optional(),
});
/** One statistic sampling was driven by: a paired delta, or a single arm's median. */
export const TimedStatistic = z.strictObject({
  metric: z.string().min(1),
  baseline: Slug.nullable(),
  candidate: Slug,
  values: L,
  estimate: MetricValue.optional(),
  stop: StopReason,
  framesPerArm: L,
  achievedRelativeHalfWidth: L.optional(),
  achievedHalfWidthMs: L.optional(),
  /** The confidence sequence the stop was decided on and the gates read; a side it could not bound yet is absent. */
  interval: z.strictObject({ method: z.string().min(1), confidence: L, low: L.optional(), high: L.optional() }).optional(),
  /** Median excess of each place in a round over the round median: what counterbalancing the order cancels. */
  positionEffect: z.array(z.strictObject({ position: L, ms: L })),
  /** Smallest effect the sequence decides with `power` at these frames per arm; ms is absent where none is decidable. */
  minimumDetectableEffect: z.strictObject({
    power: L,
    confidence: L,
    atFrames: z.array(z.strictObject({ framesPerArm: L, ms: L.optional() })).min(1),
  }),
});
export const PerformanceEnvelope = z.strictObject({
  ...header,
  adapterClass: AdapterClass,
  timestampQuerySupported: z.boolean(),
  compileMs: L,
  framePolicy: z.strictObject({
    mode: z.enum(['quick', 'standard', 'exhaustive', 'explicit']),
    warmupFrames: L,
    minSamples: L,
    maxSamples: L,
    maxSeconds: L,
    targetRelativeHalfWidth: L,
    targetAbsoluteHalfWidthMs: L.optional(),
    confidence: L,
  }),
  arms: z.array(ArmTiming),
  statistics: z.array(TimedStatistic),
  /** What the run spent against the precision it reached: the measurement trade. */
  stop: z.strictObject({ reason: StopReason, samples: L, seconds: L, worstRelativeHalfWidth: L.optional() }),
  harness: z.strictObject({
    /** How the frames were submitted (manifest framePolicy.frames): back to back, or each on a drained queue. */
    frameMode: z.enum(['pipelined', 'isolated']),
    /** Page calls of the sampling phase, each a block of rounds between looks of the stopping rule. */
    blocks: L,
    gpuMsSum: L,
    wallMsSampling: L,
    efficiency: L.optional(),
    /** (sampling wall - GPU time) / frames: what the harness adds to each sampled frame. */
    overheadMsPerFrame: L.optional(),
    missingTimestamps: L,
  }),
});
export type PerformanceEnvelope = z.infer<typeof PerformanceEnvelope>;

/** gpuMs is absent for a frame whose timestamp did not resolve. */
export const FrameSample = z.strictObject({
  index: L,
  round: L,
  position: L,
  group: L,
  block: L,
  arm: Slug,
  gpuMs: L.optional(),
  cpuMs: L,
  wallMs: L,
  passes: z.array(z.strictObject({ uid: z.string(), ms: L })),
});
export type FrameSample = z.infer<typeof FrameSample>;
/** roundOrder says how each round's arm order was chosen, so the trace can be replayed. */
export const FrameTrace = z.strictObject({ ...header, roundOrder: z.string().min(1), samples: z.array(FrameSample) });
export type FrameTrace = z.infer<typeof FrameTrace>;

/** How a readback file encodes its packed texels (lossless; server/image/readback-codec.ts). */
export const ReadbackEncoding = z.literal('byte-planes+row-delta+deflate');

export const TargetScan = z.strictObject({ pixels: L, nan: L, posInf: L, negInf: L, halfOverflow: L, outOfRange: L });
export const RenderTargetRecord = z.strictObject({
  name: TargetName,
  arm: Slug,
  role: z.string().min(1),
  width: L,
  height: L,
  channels: L,
  texelType: z.enum(['float16', 'float32', 'uint8']),
  bytesPerRow: L,
  /** Bytes of the tightly packed texels; the file at readbackPath holds them encoded. */
  byteLength: L,
  readbackPath: z.string().min(1),
  encoding: ReadbackEncoding,
  storedByteLength: L,
  /** Only final images get a preview: the linear data is in the readback. */
  previewPath: z.string().min(1).optional(),
  scan: TargetScan,
  perChannel: z.array(z.strictObject({ min: L.optional(), max: L.optional(), mean: L.optional() })),
});
export type RenderTargetRecord = z.infer<typeof RenderTargetRecord>;
export const RenderTargets = z.strictObject({ ...header, targets: z.array(RenderTargetRecord) });
export type RenderTargets = z.infer<typeof RenderTargets>;

export const VisualErrors = z.strictObject({
  ...header,
  comparisons: z.array(
    z.strictObject({ id: z.string().min(1), reference: TargetName, candidate: TargetName, metric: z.string(), value: MetricValue }),
  ),
});

export const MechanismMetrics = z.strictObject({
  ...header,
  metrics: z.record(z.string(), MetricValue),
  unavailable: z.array(z.strictObject({ metric: z.string(), reason: z.string().min(1) })),
});
export type MechanismMetrics = z.infer<typeof MechanismMetrics>;

export const GateResult = z.strictObject({
  id: Slug,
  claim: ClaimName,
  metric: z.string(),
  value: MetricValue.nullable(),
  comparison: GateComparison,
  threshold: L,
  tolerance: L.optional(),
  verdict: Verdict.exclude(['NOT_CLAIMED']),
  reason: z.string().min(1),
});
export type GateResult = z.infer<typeof GateResult>;
/** A configuration check as evaluated: what the manifest or the page's constants say, not evidence; no claim reads it. */
export const ConfigurationResult = GateResult.omit({ claim: true });
export type ConfigurationResult = z.infer<typeof ConfigurationResult>;
export const GatesFile = z.strictObject({
  ...header,
  gates: z.array(GateResult).min(1),
  /** Checks of configuration (constants, formulas of manifest parameters): shown, never rolled into a claim. */
  configuration: z.array(ConfigurationResult),
});
export type GatesFile = z.infer<typeof GatesFile>;

/**
 * The process that measured a bundle. Every arm of a bundle (sweep variants, paired baseline, the
 * reference) runs on this one worker's adapter: a paired delta is only valid on one device.
 */
export const Producer = z.strictObject({
  workerId: z.string().min(1),
  host: z.string().min(1),
  lane: z.string().min(1),
  arms: z.array(z.string()),
  pairedArms: z.array(z.string()),
  placement: z.string().min(1),
});
export type Producer = z.infer<typeof Producer>;

/**
 * The phases of one job, in the order they run. Writing the bundle and indexing it come after the
 * bundle's own documents are hashed, so they are reported by the run (and the bench), not inside it.
 */
export const JobPhase = z.enum([
  'browser-launch',
  'browser-reuse',
  'page-load',
  'module-bundle',
  'renderer-init',
  'graph-build',
  'warm-up',
  'sampling',
  'readback',
  'references',
  'extremes',
  'device-loss',
  'metrics-and-gates',
  'bundle-build',
  'bundle-write',
  'index',
]);
export type JobPhase = z.infer<typeof JobPhase>;
export const PhaseTiming = z.strictObject({ phase: JobPhase, ms: L, detail: z.string() });
export type PhaseTiming = z.infer<typeof PhaseTiming>;

export const CaptureSessionDocument = z.strictObject({
  ...header,
  sessionId: z.string().min(1),
  profile: z.enum(['correctness', 'physical-route', 'performance']),
  startedAt: z.string(),
  finishedAt: z.string(),
  automationSurface: z.string(),
  runtime: RuntimeKind,
  identities: z.record(z.string(), z.strictObject({ digest: Sha256, document: z.record(z.string(), z.string()) })),
  events: z.array(z.strictObject({ at: z.string(), event: z.string().min(1), detail: z.string() })),
  workloadManifestSha256: Sha256,
  producer: Producer,
  /** Wall time of every phase up to and including building this bundle (Measured, this process's clock). */
  phases: z.array(PhaseTiming),
});
export type CaptureSessionDocument = z.infer<typeof CaptureSessionDocument>;

export const WriteLedger = z.strictObject({
  ...header,
  writes: z.array(z.strictObject({ seq: L, path: z.string().min(1), sha256: Sha256, byteLength: L, writtenAt: z.string() })),
});
export type WriteLedger = z.infer<typeof WriteLedger>;

const ParamValue = z.union([L, z.string(), z.boolean()]);
/** sweep-results.json: cost and error per variant, the Pareto split and the budgeted recommendation. */
export const SweepResults = z.strictObject({
  ...header,
  errorMetric: z.string().min(1),
  view: z.string().min(1),
  reference: z.strictObject({
    arm: z.string(),
    supersample: L,
    cacheKey: Sha256,
    cacheHit: z.boolean(),
    params: z.record(z.string(), ParamValue),
  }),
  variants: z.array(
    z.strictObject({
      name: Slug,
      params: z.record(z.string(), ParamValue),
      cost: MetricValue.optional(),
      error: MetricValue.optional(),
      paretoOptimal: z.boolean(),
      dominatedBy: z.array(Slug),
    }),
  ),
  recommendation: z.strictObject({ maxError: L.optional(), maxCostMs: L.optional(), variant: Slug.nullable(), reason: z.string().min(1) }),
});
export type SweepResults = z.infer<typeof SweepResults>;

/** module-sources.json: the files a user's module was bundled from (its source closure) and the bundled code, by hash. */
export const ModuleSources = z.strictObject({
  ...header,
  /** The entry, relative to the manifest. */
  entry: z.string().min(1),
  bundleSha256: Sha256,
  files: z.array(z.strictObject({ path: z.string().min(1), sha256: Sha256, bytes: z.number().int().min(0) })).min(1),
});
export type ModuleSources = z.infer<typeof ModuleSources>;
