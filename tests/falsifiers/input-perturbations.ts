/**
 * Falsifiers that change a gate's measured input rather than the graph: where a gate is a pure
 * function of what was measured (a readback, a GPU timestamp delta, a fact read from the built
 * objects), the real metric code runs on a perturbed input and the manifest's own gate must FAIL.
 * The unit input-falsifiers test runs every (gate, falsifier) pair the listing assigns.
 */

import { atlasLayout, fluidTextures, gridDims, textureBytes3d } from '../../mechanisms/fluid-fire/grid.js';
import { historyMetrics } from '../../mechanisms/gtao/gtao-temporal.js';
import { AoHistoryEvent } from '../../mechanisms/gtao/params.js';
import { historyKeys } from '../../mechanisms/gtao/probe-views.js';
import type { DecodedTarget } from '../../mechanisms/shared/decoded-target.js';
import { MetricSet } from '../../mechanisms/shared/metric-set.js';
import { primaryArmName } from '../../schemas/arm-plan.js';
import type { DeviceLossRun, FrameExecutionRecord, ProbeReadback } from '../../schemas/device-loss.js';
import { devicePixelSize, type GateSpec, resolveFramePolicy, type WorkloadManifest } from '../../schemas/manifest.js';
import type { PageArm } from '../../schemas/page-protocol.js';
import { compareInterval } from '../../server/gates/evaluate-gates.js';
import { scanValues } from '../../server/image/readback.js';
import type { Measurement, TimingAnalysis } from '../../server/measurement.js';
import { mechanismOf, readbackMetrics } from '../../server/metrics/compute-metrics.js';
import { deviceLossMetrics } from '../../server/metrics/device-loss.js';
import { frameQuantileMetrics } from '../../server/metrics/frame-quantiles.js';
import { pipelineMetrics } from '../../server/metrics/pipeline-metrics.js';
import { samplingRecordMetrics } from '../../server/metrics/sampling-record.js';
import { sweepMetrics } from '../../server/metrics/sweep-metrics.js';
import { timingMetrics } from '../../server/metrics/timing-metrics.js';
import { planArms } from '../../server/run/arm-plan.js';
import { lookFrames, timingGroups, warmupOrder } from '../../server/run/sampling-plan.js';

export const INPUT_FALSIFIERS_TEST = 'tests/unit/input-falsifiers.test.ts';

export interface InputFalsifier {
  id: string;
  /** The change to the input, in words. */
  change: string;
  applies(gate: GateSpec, m: WorkloadManifest): boolean;
  /** The metrics the real metric code computes from the perturbed input. */
  metrics(gate: GateSpec, m: WorkloadManifest): MetricSet;
}

/** Would the gate pass on this exact value? Picks which way an input must move to violate it. */
const passesAt = (gate: GateSpec, value: number) =>
  compareInterval(value, value, { comparison: gate.comparison, value: gate.threshold.value, tolerance: gate.tolerance }) === 'PASS';
/** A value beyond the gate's threshold on its failing side, by a margin of 1 + 10% of its size. */
function violating(gate: GateSpec): number {
  const t = gate.threshold.value;
  const margin = 1 + Math.abs(t) * 0.1 + (gate.tolerance ?? 0);
  return gate.comparison === '>=' || gate.comparison === '>' ? t - margin : t + margin;
}

function target(name: string, arm: string, width: number, height: number, fill: (i: number) => number): DecodedTarget {
  return {
    name: `${arm}.${name}`,
    role: 'final-hdr',
    arm,
    width,
    height,
    channels: 4,
    data: Float32Array.from({ length: width * height * 4 }, (_, i) => fill(i)),
  };
}

const READBACK_HEALTH = /^(readback|extremes\.[a-z0-9-]+)\.(non-finite-values|half-overflow)$/;

/** One readback whose values break (or, for a gate that expects an instability, keep) its health. */
const readbackHealth: InputFalsifier = {
  id: 'readback-health',
  change:
    'one NaN (non-finite gates) or one float16 overflow (half-overflow gates) written into a readback; a clean readback for a gate that expects an instability',
  applies: (g) => READBACK_HEALTH.test(g.metric),
  metrics(g) {
    const [, prefix, kind] = READBACK_HEALTH.exec(g.metric)!;
    const broken = passesAt(g, 0);
    const t = target('hdr', 'main', 4, 4, (i) => (broken && i === 5 ? (kind === 'half-overflow' ? Infinity : NaN) : 0.5));
    const out = new MetricSet();
    readbackMetrics(prefix!, [t], new Map([[t.name, scanValues(t.data, 4, { type: 'float16' })]]), 'perturbed input', out);
    return out;
  },
};

const NODE_COUNT = /^graph\.([a-z0-9-]+)\.([a-z0-9-]+)-nodes$/;
const pascal = (slug: string) =>
  slug
    .split('-')
    .map((w) => w[0]!.toUpperCase() + w.slice(1))
    .join('');
const arm = (over: Partial<PageArm>): PageArm => ({
  name: 'main',
  features: [],
  passes: [],
  nodeCounts: {},
  facts: {},
  compileMs: 0,
  views: [{ name: 'hdr', role: 'final-hdr', width: 4, height: 4, channels: 4, texelType: 'float16' }],
  ...over,
});
const builtMeasurement = (arms: PageArm[]) => ({ build: { arms, compileMs: 0 } }) as unknown as Measurement;

/** A node count in the built graph moved across its gate (an AO node left in an AO-off graph, a second RTT). */
const nodeCount: InputFalsifier = {
  id: 'graph-node-count',
  change: 'the built output graph holds a different number of the counted node',
  applies: (g) => NODE_COUNT.test(g.metric),
  metrics(g) {
    const [, armName, slug] = NODE_COUNT.exec(g.metric)!;
    const out = new MetricSet();
    pipelineMetrics(
      builtMeasurement([arm({ name: armName!, nodeCounts: { [`${pascal(slug!)}Node`]: Math.max(0, Math.round(violating(g))) } })]),
      out,
    );
    return out;
  },
};

/** An attachment built that no declared feature needs (a normal MRT on an arm without `normal-mrt`). */
const unneededAttachment: InputFalsifier = {
  id: 'unneeded-attachment',
  change: 'the built scene pass carries a normal attachment that only the undeclared normal-mrt feature needs',
  applies: (g) => g.metric === 'graph.unneeded-attachments',
  metrics() {
    const out = new MetricSet();
    const normal = { name: 'normal', format: 'RGBAFormat', type: 'HalfFloatType', width: 4, height: 4, neededBy: ['normal-mrt'] };
    pipelineMetrics(builtMeasurement([arm({ passes: [{ name: 'scene', kind: 'scene', attachments: [normal] }] })]), out);
    return out;
  },
};

/** The paired GPU-timestamp delta measured on the failing side of its gate. */
const timingDelta: InputFalsifier = {
  id: 'timing-delta',
  change: 'the paired timestamp deltas moved so their whole CI lies beyond the threshold (decided as on a hardware adapter)',
  applies: (g) => /^timing\.[a-z0-9-.]+$/.test(g.metric) && !/\.p(50|95)$/.test(g.metric),
  metrics(g) {
    const v = violating(g);
    const metric = g.metric.slice('timing.'.length);
    const interval = { low: v - 0.1, high: v + 0.1, confidence: 0.95 };
    // A share (overhead / cost of a reference delta) or a paired round delta, as the analysis reports either.
    const share = metric.includes('.share-of-');
    const timing = {
      arms: [],
      groups: share ? [] : [{ metric, baseline: 'baseline', candidate: 'candidate', n: 32, ci: { estimate: v, ...interval, n: 32 } }],
      shares: share ? [{ metric, candidate: 'candidate', reference: 'reference', estimate: v, interval, reason: 'perturbed share' }] : [],
      missingTimestamps: 0,
      gpuMsSum: 0,
      efficiency: 0,
    } as unknown as TimingAnalysis;
    const out = new MetricSet();
    timingMetrics(timing, 'perturbed input', out);
    return out;
  },
};

/**
 * The manifest's own plan sampled for four rounds, with its warm-up asked at 0 frames per arm
 * (warm-up gate) or its pairs drawn AABB instead of ABBA/BAAB (matching gate).
 */
const unwarmedOrUnpaired: InputFalsifier = {
  id: 'unwarmed-or-unpaired-sampling',
  change: 'framePolicy warmupFrames 0 (no frame drawn before the first sampled one) or an unpaired AABB schedule',
  applies: (g) => g.metric === 'sampling.warmup-frames-min' || g.metric === 'sampling.unmatched-rounds',
  metrics(g, m) {
    const plan = planArms(m);
    const groups = timingGroups(plan, []);
    const unwarmed = g.metric === 'sampling.warmup-frames-min';
    const frames = lookFrames(
      groups.map((gr, i) => ({ g: gr, i })),
      m.seed,
      0,
      4,
    );
    const samples = frames.map((f) => {
      const gr = groups[f.group]!;
      const arm = unwarmed || gr.baseline === null ? f.arm : f.position < 2 ? gr.baseline : gr.candidate;
      return { ...f, arm, gpuMs: 1, block: 0 };
    });
    const policy = resolveFramePolicy(m.framePolicy);
    const timed = plan.arms.filter((a) => a.timed).map((a) => a.name);
    const warmup = { arms: warmupOrder(unwarmed ? 0 : policy.warmupFrames, timed) };
    const out = new MetricSet();
    samplingRecordMetrics({ warmup, samples, groups } as unknown as Measurement, 'perturbed input', out);
    return out;
  },
};

/** A 16 x 1 float32 view of 0.5 (one 256-byte row), with `change` applied to its first value. */
const probeView = (generation: number, change = 0): ProbeReadback => {
  const values = new Float32Array(64).fill(0.5);
  values[0]! += change;
  return {
    view: 'hdr',
    generation,
    width: 16,
    height: 1,
    texelType: 'float32',
    bytesPerRow: 256,
    base64: Buffer.from(values.buffer).toString('base64'),
  };
};
const lostRecord: FrameExecutionRecord = {
  generation: 1,
  overallStatus: 'device-lost',
  targetStatusById: { hdr: 'device-lost' },
  cancelledActions: ['readback:hdr'],
  leaseDispositionById: { 'target:hdr': 'lost-generation' },
  lostReason: 'destroyed',
  lostMessage: '',
};

/**
 * The device-loss probe as a page that does not record the loss (no record), does not rebuild
 * (its second frame drawn on the dead renderer's generation), or rebuilds with a changed input.
 */
const deviceLossBroken: InputFalsifier = {
  id: 'device-loss-unrecorded-or-not-rebuilt',
  change:
    'no FrameExecutionRecord written (record gate); the frame after the loss drawn by the lost generation (new-generation gate); the rebuilt frame one texel 0.01 off the frame before (match gate)',
  applies: (g) => g.metric.startsWith('device-loss.'),
  metrics(g) {
    const before = [probeView(1)];
    const run: DeviceLossRun =
      g.metric === 'device-loss.record-mismatches'
        ? { before, record: null, after: [probeView(2)], afterError: null }
        : g.metric === 'device-loss.rebuilt-generation-views'
          ? { before, record: lostRecord, after: [probeView(1)], afterError: null }
          : { before, record: lostRecord, after: [probeView(2, 0.01)], afterError: null };
    const out = new MetricSet();
    deviceLossMetrics(run, 'perturbed input', out);
    return out;
  },
};

/** Every frame of the arm at the failing side of its p95 gate: GPU timestamp time or CPU draw time (decided as on a hardware adapter). */
const frameQuantile: InputFalsifier = {
  id: 'frame-quantile',
  change: "100 frames of the gated arm whose GPU timestamp time and CPU draw time both lie beyond the p95 gate's threshold",
  applies: (g) => /^(timing|cpu)\.[a-z0-9-]+\.p95$/.test(g.metric),
  metrics(g) {
    const arm = g.metric.split('.')[1]!;
    const v = violating(g);
    const samples = Array.from({ length: 100 }, (_, i) => ({
      arm,
      gpuMs: v + (i % 3) * 0.01,
      cpuMs: v + (i % 5) * 0.01,
      passes: [],
      wallMs: v,
    }));
    const m = { samples, stop: { policy: { confidence: 0.95 } } } as unknown as Measurement;
    const out = new MetricSet();
    frameQuantileMetrics(m, [g.metric], 'perturbed input', out);
    return out;
  },
};

/** A sweep variant's readback moved away from the reference's (an error the gate must not accept). */
const sweepError: InputFalsifier = {
  id: 'sweep-error',
  change: "the variant's error-view readback offset from the reference's by 4 in every channel",
  applies: (g, m) => /^sweep\.v\d\d\.error$/.test(g.metric) && m.sweep !== undefined,
  metrics(g, m) {
    const sweep = m.sweep!;
    const { width, height } = m.resolution;
    const k = sweep.reference.supersample;
    const variant = g.metric.split('.')[1]!;
    const targets = new Map<string, DecodedTarget>([
      [`reference.${sweep.error.view}`, target(sweep.error.view, 'reference', width * k, height * k, () => 0.25)],
      [`${variant}.${sweep.error.view}`, target(sweep.error.view, variant, width, height, () => 4.25)],
    ]);
    const out = new MetricSet();
    sweepMetrics({ reference: { key: 'perturbed', hit: false } } as Measurement, m, targets, out, 'perturbed input');
    return out;
  },
};

/** Facts read from the built objects, perturbed one at a time; the graph's mechanism computes the metric. */
type Built = Partial<PageArm> & { others?: PageArm[] };
const RECONSTRUCTED = 'x-reconstructed-normals';
const BUILT_FACTS: Record<string, (m: WorkloadManifest, g: GateSpec) => Built> = {
  'pool.max-drawn-instances': (m) => ({ facts: poolFacts(m, { 'built.pool.mesh-max-count': capacityOf(m) + 1 }) }),
  'pool.geometry-growth': (m) => ({ facts: poolFacts(m, { 'built.pool.geometries-after-last-burst': 2 }) }),
  'pool.texture-growth': (m) => ({ facts: poolFacts(m, { 'built.pool.textures-after-last-burst': 2 }) }),
  'pool.dropped': (m, g) => ({ facts: poolFacts(m, { 'built.pool.dropped': passesAt(g, 0) ? 7 : 0 }) }),
  // The drawn mesh with the 1024-slot CI tier, and with spawnTimeSeconds bound as a vec2.
  'pool.drawn-instance-slots': (m) => ({ facts: drawnPoolFacts(m, 1024, {}) }),
  'pool.attribute-layout-mismatches': (m) => ({
    facts: drawnPoolFacts(m, capacityOf(m), { 'drawn.pool.attribute.spawnTimeSeconds.item-size': 2 }),
  }),
  // A debris sphere of radius 0.5.
  'pool.debris-radius': (m) => ({ facts: drawnPoolFacts(m, capacityOf(m), { 'drawn.pool.geometry-radius': 0.5 }) }),
  'ao.traa-live': () => ({ nodeCounts: {}, facts: { 'built.traa-resolved': 0 } }),
  'ao.traa-resize-history-seeds': () => ({ nodeCounts: {}, facts: { 'built.traa-resize.history-seeds': 0 } }),
  'ao.traa-same-size-history-seeds': () => ({ nodeCounts: {}, facts: { 'built.traa-same-size.history-seeds': 1 } }),
  'ao.temporal-rotation-without-traa': () => ({ nodeCounts: {}, facts: { 'built.gtao-temporal-filtering': 1 } }),
  'ao.traa-rebuilt-at-cut': () => ({
    nodeCounts: { TRAANode: 1 },
    facts: { 'built.traa-resolved': 1, 'built.traa-history-node-id': 41, 'built.traa-after-cut-node-id': 41 },
  }),
  'graph.inline-denoise-nodes': () => ({ nodeCounts: { InlineDenoiseNode: 1, DenoiseNode: 1 } }),
  'derived.gtao-taps-per-pixel': (m) => ({ facts: { 'built.gtao-samples': (m.graph.kind === 'gtao' ? m.graph.samples : 16) + 7 } }),
  'tier.violations': () => ({
    facts: {
      'built.gtao-samples': 3,
      'built.gtao-resolution-scale': 0.125,
      'built.gtao-normal-from-mrt': 0,
      'built.gtao-temporal-filtering': 1,
    },
  }),
  'ao.transparent-materials-outside-context': () => ({ facts: { 'built.transparent-materials': 0 } }),
  'fluid.texture-ledger-mismatches': (m) => ({ facts: fluidFacts(m) }),
  // The physics grid allocated one texel short on x; a 16-step raymarch loop; 3 Jacobi dispatches in the step.
  'fluid.reported-grid-mismatches': (m) => ({ facts: fluidGridFacts(m) }),
  'fluid.raymarch-steps': () => ({ facts: { 'built.fluid.raymarch-loops': 1, 'built.fluid.raymarch-loop-bound': 16 } }),
  'fluid.pressure-iterations': () => ({
    facts: Object.fromEntries([
      ['built.fluid.dispatches', 7],
      ...[1, 2, 3, 5, 5, 5, 6].map((k, i) => [`built.fluid.dispatch.${i}.kernel`, k]),
    ]),
  }),
  // The curl precompute dispatched as the seed asks but with no bound on globalId in its WGSL.
  'fluid.unguarded-kernels': (m) => ({ facts: unguardedCurlFacts(m) }),
  'materials.wgsl.derivatives-in-control-flow': () => ({
    facts: { 'built.wgsl.fragment-derivative-ops': 4, 'built.wgsl.fragment-derivatives-in-control-flow': 1 },
  }),
  'materials.wgsl.derivative-ops': () => ({
    facts: { 'built.wgsl.fragment-derivative-ops': 0, 'built.wgsl.fragment-derivatives-in-control-flow': 0 },
  }),
  // A forward-difference normal: each detail band's height evaluated three times, beside one call per structural field.
  'materials.wgsl.height-evaluations-per-band': (m) => ({
    facts: {
      'built.wgsl.fragment-noise-calls': m.graph.kind === 'material-plate' ? m.graph.identities.length + 3 * m.graph.detailBands : 7,
      'built.wgsl.fragment-noise-calls-unbounded': 0,
    },
  }),
  'materials.hdr-attachments-not-half-float': () => ({
    passes: [scenePass([attachment('output', 'RGBAFormat', 'UnsignedByteType', 4, 4)])],
  }),
  'materials.color-attachment-bytes-over-limit': () => ({
    passes: [scenePass([attachment('output', 'RGBAFormat', 'HalfFloatType', 4, 4)])],
    facts: { 'built.limit.max-color-attachment-bytes-per-sample': 4 },
  }),
  'materials.wgsl.fragment-sampled-textures-headroom': () => ({
    facts: { 'built.wgsl.fragment-sampled-textures': 17, 'built.limit.max-sampled-textures-per-shader-stage': 16 },
  }),
  'materials.wgsl.material-sampled-textures-over-allowance': () => ({
    facts: {
      'built.wgsl.fragment-sampled-textures': 17,
      'built.wgsl.fragment-material-sampled-textures': 3,
      'built.limit.max-sampled-textures-per-shader-stage': 16,
    },
  }),
  'materials.wgsl.fragment-samplers-headroom': () => ({
    facts: { 'built.wgsl.fragment-samplers': 17, 'built.limit.max-samplers-per-shader-stage': 16 },
  }),
  'materials.wgsl.fragment-storage-textures-headroom': () => ({
    facts: { 'built.wgsl.fragment-storage-textures': 5, 'built.limit.max-storage-textures-per-shader-stage': 4 },
  }),
  // Twelve material samples (a fourth texture's three projections) against the manifest's ceiling of nine.
  'materials.wgsl.samples-over-authored-ceiling': () => ({
    facts: { 'built.wgsl.fragment-material-sample-ops': 12, 'built.wgsl.fragment-sample-ops': 13 },
  }),
  // An array layout that still binds both maps, and one that dropped a projection's sample of a layer.
  'materials.array.bindings-saved': () => ({
    facts: { 'built.wgsl.fragment-material-sampled-textures': 3, 'built.wgsl.fragment-material-sample-ops': 9 },
    others: [
      arm({ name: 'x-array', facts: { 'built.wgsl.fragment-material-sampled-textures': 3, 'built.wgsl.fragment-material-sample-ops': 9 } }),
    ],
  }),
  'materials.array.sample-ops-change': () => ({
    facts: { 'built.wgsl.fragment-material-sampled-textures': 3, 'built.wgsl.fragment-material-sample-ops': 9 },
    others: [
      arm({ name: 'x-array', facts: { 'built.wgsl.fragment-material-sampled-textures': 2, 'built.wgsl.fragment-material-sample-ops': 8 } }),
    ],
  }),
  // Five MiB live where the budget allows four.
  'materials.memory.peak-live-bytes': () => ({ facts: { 'built.memory.peak-live-bytes': 5 * 2 ** 20 } }),
  // A compatibility-mode device (no vertex-stage storage) and a vertex stage that reads one storage buffer.
  'materials.wgsl.vertex-storage-headroom': () => ({
    facts: {
      'built.wgsl.vertex-storage-buffers': 1,
      'built.wgsl.vertex-storage-textures': 0,
      'built.limit.max-storage-buffers-in-vertex-stage': 0,
      'built.limit.max-storage-textures-in-vertex-stage': 0,
    },
  }),
  'materials.triplanar-geometry-has-uv': () => ({ facts: { 'built.geometry-has-uv': 1 } }),
  // Hex tiling and manual taps that issue one sample per lookup where the Derived ledger counts 3 cells or 4 taps.
  'materials.hex.sample-ledger-mismatch': (m) => ({
    facts: { 'built.wgsl.fragment-material-sample-ops': 6 },
    others: [tappedArm(m, 'hex', 6)],
  }),
  'leases.in-place-generations': () => ({ facts: { 'built.lease.next-generation-in-leased-target': 1 } }),
  // The grading pass's own WGSL sampling its curve twice, and binding 17 textures on a 16-texture stage.
  'materials.post.sample-ledger-mismatch': () => ({
    facts: {
      'built.wgsl.post-sample-ops': 3,
      'built.wgsl.post-sampled-textures': 2,
      'built.limit.max-sampled-textures-per-shader-stage': 16,
    },
  }),
  'materials.post.sampled-textures-headroom': () => ({
    facts: {
      'built.wgsl.post-sample-ops': 2,
      'built.wgsl.post-sampled-textures': 17,
      'built.limit.max-sampled-textures-per-shader-stage': 16,
    },
  }),
  'materials.aniso.sample-ledger-mismatch': (m) => ({
    facts: { 'built.wgsl.fragment-material-sample-ops': 6 },
    others: [tappedArm(m, 'aniso', 6)],
  }),
  'terrain.received-shadow-position-set': () => ({ facts: { 'built.received-shadow-position-set': 1 } }),
  'materials.instancing.pipelines': () => ({ facts: { 'built.caster-pipelines': 2 } }),
  'materials.instancing.draw-calls': () => ({ facts: { 'built.caster-draw-calls': 3 } }),
  // A full-size AO target where the built scale asks for half: four times the seed formula's bytes.
  'derived.gtao-target-bytes-ratio': (m) => ({
    facts: { 'built.gtao-resolution-scale': 0.5 },
    passes: [{ name: 'gtao', kind: 'post', attachments: [attachment('ao', 'RedFormat', 'UnsignedByteType', ...size(m))] }],
  }),
  // An 8-bit normal attachment: half the bytes of the half-float one the seed's formula counts.
  // WGSL counts read from the generated shaders of the primary arm and the reconstructed-normals extreme.
  'wgsl.denoise-taps-per-pixel': () => ({ others: [arm({ name: RECONSTRUCTED, facts: { 'built.wgsl.denoise-filtered-samples': 18 } })] }),
  'wgsl.denoise-depth-loads-per-normal': () => ({
    facts: { 'built.wgsl.denoise-depth-reads': 17 },
    others: [
      arm({ name: RECONSTRUCTED, facts: { 'built.wgsl.denoise-filtered-samples': 17, 'built.wgsl.denoise-depth-reads': 17 + 17 * 8 } }),
    ],
  }),
  'wgsl.gtao-depth-loads-per-normal': () => ({
    facts: { 'built.wgsl.gtao-depth-read-sites': 1 },
    others: [arm({ name: RECONSTRUCTED, facts: { 'built.wgsl.gtao-depth-read-sites': 11 } })],
  }),
  // Receiver draws per frame (onBeforeRender calls counted on the built mesh), and output transforms in the built graph.
  'graph.scene-traversals': (_m, g) => ({ facts: { 'built.scene-traversals': Math.round(violating(g)) } }),
  'graph.no-ao.scene-traversals': (_m, g) => ({
    others: [arm({ name: 'no-ao', facts: { 'built.scene-traversals': Math.round(violating(g)) } })],
  }),
  'graph.output-transforms': () => ({ facts: { 'built.output-transforms': 2 } }),
  'derived.gtao-default-resolution-scale': () => ({ facts: { 'built.gtao-default-resolution-scale': 0.5 } }),
  'wgsl.denoise-depth-reads-per-pixel': () => ({ facts: { 'built.wgsl.denoise-depth-reads': 34 } }),
  // A panorama texture that clamps horizontally (a seam at the azimuth wrap).
  'flare.panorama-sampler-violations': () => ({ facts: { 'built.panorama-wrap-s-repeat': 0, 'built.panorama-wrap-t-clamp': 1 } }),
  // The source bloom built with threshold 0.7 where the seed says 0.62 (the other eleven parameters the seed's).
  'flare.bloom-parameter-error': () => ({
    facts: Object.fromEntries(
      (['source', 'halo', 'flare'] as const).flatMap((name, n) =>
        (['threshold', 'strength', 'radius', 'gain'] as const).map((param, p) => [
          `built.bloom-${name}-${param}`,
          n === 0 && p === 0 ? 0.7 : [0.62, 0.8, 0.0105, 0.92, 0.74, 0.96, 0.008, 1.3, 0.84, 0.9, 0.03, 0.56][4 * n + p]!,
        ]),
      ),
    ),
  }),
  // The core wake drawn with the identity basis: not the frame built from the fall direction.
  'reentry.wake-frame-error': () => ({
    facts: Object.fromEntries(new Array(16).fill(0).map((_, i) => [`drawn.core.matrix-${i}`, i % 5 === 0 ? 1 : 0])),
  }),
  // A shell pass that writes depth and draws both faces.
  'hologram.shell-pass-violations': () => ({
    facts: {
      'drawn.hologram-shell.passes': 1,
      'drawn.hologram-shell.pass-0.pipeline-recorded': 1,
      'drawn.hologram-shell.pass-0.blend-additive': 1,
      'drawn.hologram-shell.pass-0.depth-write': 1,
      'drawn.hologram-shell.pass-0.draws-front-faces': 1,
      'drawn.hologram-shell.pass-0.draws-back-faces': 1,
    },
  }),
  // A handover that created a material and a geometry between the first and the last frame.
  'hologram.handover-allocations': () => ({
    facts: { ...hologramSequenceFacts(), 'drawn.hologram-sequence.new-materials': 1, 'drawn.hologram-sequence.last.geometries': 3 },
  }),
  // The opted-in shape drawn unrotated at the last frame.
  'hologram.spin-error': () => ({ facts: hologramSequenceFacts() }),
  // A curtain drawn with normal blending and a depth test.
  'aurora.pass-violations': () => ({
    facts: {
      'drawn.aurora.passes': 1,
      'drawn.aurora.pass-0.pipeline-recorded': 1,
      'drawn.aurora.pass-0.blend-additive': 0,
      'drawn.aurora.pass-0.depth-write': 0,
      'drawn.aurora.pass-0.depth-test': 1,
    },
  }),
  'derived.normal-mrt-bytes-ratio': (m) => ({
    passes: [{ name: 'ao-prepass', kind: 'scene', attachments: [attachment('normal', 'RGBAFormat', 'UnsignedByteType', ...size(m))] }],
  }),
  // Each history event: the output node that drew the first frame after it is the one that drew the history.
  ...Object.fromEntries(
    AoHistoryEvent.options
      .filter((e) => e !== 'camera-cut')
      .map((e) => {
        const keys = historyKeys(e);
        return [
          historyMetrics(e).reset,
          (): Built => ({ nodeCounts: { TRAANode: 1 }, facts: { 'built.traa-resolved': 1, [keys.historyNode]: 41, [keys.afterNode]: 41 } }),
        ];
      }),
  ),
};

/** The arm of the manifest's extreme that hex-tiles (`hex`) or adds anisotropic taps (`aniso`), with its counted samples. */
function tappedArm(m: WorkloadManifest, mode: 'hex' | 'aniso', sampleOps: number): PageArm {
  const e = m.extremes?.find((x) => (mode === 'hex' ? x.params.tiling === 'hex' : Number(x.params.anisoTaps) > 1));
  return arm({ name: `x-${e?.id ?? mode}`, facts: { 'built.wgsl.fragment-material-sample-ops': sampleOps } });
}

const attachment = (name: string, format: string, type: string, width: number, height: number) => ({
  name,
  format,
  type,
  width,
  height,
  neededBy: ['output'],
});
const scenePass = (attachments: ReturnType<typeof attachment>[]) => ({ name: 'scene', kind: 'scene', attachments });
const size = (m: WorkloadManifest): [number, number] => [devicePixelSize(m).width, devicePixelSize(m).height];

const capacityOf = (m: WorkloadManifest) => (m.graph.kind === 'spark-pool' ? m.graph.capacity : 0);
function poolFacts(m: WorkloadManifest, over: Record<string, number>): Record<string, number> {
  const base = {
    'built.pool.mesh-max-count': capacityOf(m),
    'built.pool.instance-slots': capacityOf(m),
    'built.pool.dropped': 0,
    'built.pool.geometries-after-first-burst': 1,
    'built.pool.geometries-after-last-burst': 1,
    'built.pool.textures-after-first-burst': 1,
    'built.pool.textures-after-last-burst': 1,
  };
  return { ...base, ...over };
}
/** A two-shape handover sequence as drawn: shape 0 opted in to spin, every drawn matrix the identity. */
function hologramSequenceFacts(): Record<string, number> {
  const facts: Record<string, number> = {
    'built.hologram-shapes': 2,
    'built.shape-0-spins': 1,
    'built.shape-1-spins': 0,
    'drawn.hologram-sequence.frames': 9,
    'drawn.hologram-sequence.new-materials': 0,
    'drawn.hologram-sequence.new-geometries': 0,
  };
  for (const edge of ['first', 'last']) {
    Object.assign(facts, { [`drawn.hologram-sequence.${edge}.draws`]: 2, [`drawn.hologram-sequence.${edge}.geometries`]: 2 });
    facts[`drawn.hologram-sequence.${edge}.textures`] = 0;
    for (const shape of [0, 1])
      for (let i = 0; i < 16; i++) facts[`drawn.hologram-sequence.${edge}.shape-${shape}.matrix-${i}`] = i % 5 === 0 ? 1 : 0;
  }
  return facts;
}
/** The drawn pool mesh's facts with the seed's attribute layout at `slots` instances, then `over`. */
function drawnPoolFacts(m: WorkloadManifest, slots: number, over: Record<string, number>): Record<string, number> {
  const debris = m.graph.kind === 'spark-pool' && m.graph.particles === 'debris';
  const layout: [string, number][] = [
    ['startPosition', 3],
    ['startVelocity', 3],
    ['acceleration', 3],
    ['spawnTimeSeconds', 1],
    ...(debris
      ? ([
          ['isOrange', 1],
          ['removalTimeSeconds', 1],
        ] as [string, number][])
      : []),
  ];
  const facts: Record<string, number> = {
    'drawn.pool.instance-matrix-slots': slots,
    'drawn.pool.instanced-attributes': layout.length,
    'drawn.pool.geometry-radius': 0.45,
  };
  for (const [name, size] of layout) {
    facts[`drawn.pool.attribute.${name}.item-size`] = size;
    facts[`drawn.pool.attribute.${name}.slots`] = slots;
  }
  return { ...facts, ...over };
}
/** The seed's texture ledger as built, with one texture's bytes one texel short. */
function unguardedCurlFacts(m: WorkloadManifest): Record<string, number> {
  if (m.graph.kind !== 'fluid-fire') return {};
  const facts: Record<string, number> = { 'built.fluid.dispatches': 1, 'built.fluid.dispatch.0.kernel': 0 };
  for (const a of ['x', 'y', 'z']) {
    facts[`built.fluid.dispatch.0.groups-${a}`] = Math.ceil(m.graph.curlSize / 4);
    facts[`built.fluid.dispatch.0.workgroup-${a}`] = 4;
    facts[`built.fluid.dispatch.0.guard-${a}`] = 0;
  }
  return facts;
}

function fluidGridFacts(m: WorkloadManifest): Record<string, number> {
  if (m.graph.kind !== 'fluid-fire') return {};
  const physics = gridDims(m.graph.worldSize, m.graph.physicsVoxels);
  const render = gridDims(m.graph.worldSize, m.graph.renderVoxels);
  return Object.fromEntries(
    [0, 1, 2].flatMap((a) => [
      [`built.fluid.physics-${'xyz'[a]}`, physics[a]! - (a === 0 ? 1 : 0)],
      [`built.fluid.render-${'xyz'[a]}`, render[a]!],
    ]),
  );
}

function fluidFacts(m: WorkloadManifest): Record<string, number> {
  if (m.graph.kind !== 'fluid-fire') return {};
  const ledger = fluidTextures(
    gridDims(m.graph.worldSize, m.graph.physicsVoxels),
    gridDims(m.graph.worldSize, m.graph.renderVoxels),
    m.graph.curlSize,
  );
  const facts: Record<string, number> = { 'built.fluid.textures': ledger.length };
  ledger.forEach((t, i) => (facts[`built.fluid.texture.${t.name}.bytes`] = textureBytes3d(t) - (i === 0 ? 8 : 0)));
  return facts;
}

const builtFacts: InputFalsifier = {
  id: 'built-facts',
  change: 'one value read from the built objects (instance count, allocations, node ids, uniforms, texture bytes) moved across its gate',
  applies: (g) => g.metric in BUILT_FACTS,
  metrics(g, m) {
    const out = new MetricSet();
    const { others = [], ...primary } = BUILT_FACTS[g.metric]!(m, g);
    const inputs = {
      manifest: m,
      build: { arms: [arm({ name: primaryArmName(m), ...primary }), ...others], compileMs: 0 },
      targets: new Map(),
      adapter: 'perturbed input',
      primary: primaryArmName(m),
    };
    mechanismOf(m.graph.kind)(inputs, out);
    return out;
  },
};

/** The mechanism run on synthetic readbacks only: the views a metric reads, with the stated change. */
function onViews(m: WorkloadManifest, views: DecodedTarget[]): MetricSet {
  const out = new MetricSet();
  const primary = primaryArmName(m);
  const inputs = {
    manifest: m,
    build: { arms: [arm({ name: primary })], compileMs: 0 },
    targets: new Map(
      views.map((v) => [`${primary}.${v.name.split('.').pop()}`, { ...v, name: `${primary}.${v.name.split('.').pop()}`, arm: primary }]),
    ),
    adapter: 'perturbed input',
    primary,
  };
  mechanismOf(m.graph.kind)(inputs, out);
  return out;
}

/** A probe readback of 64 x 8 texels: as many texels as 32 x 16, the wrong shape. */
const probeSize: InputFalsifier = {
  id: 'probe-readback-size',
  change: 'the probe read back 64 x 8 instead of the seed 32 x 16 (same texel count)',
  applies: (g) => g.metric === 'aurora.probe-size-error',
  metrics: (_g, m) =>
    onViews(
      m,
      ['probe', 'probe-later'].map((n) => target(n, 'main', 64, 8, () => 0.5)),
    ),
};

/** Velocity A read back equal to velocity B: the projection removed no divergence. */
const projectionUndone: InputFalsifier = {
  id: 'projection-undone',
  change: 'velocity A equal to velocity B (a non-solenoidal field, all voxels open): divergence after = before',
  applies: (g) => g.metric === 'fluid.projection-residual-ratio',
  metrics(_g, m) {
    if (m.graph.kind !== 'fluid-fire') return new MetricSet();
    const dims = gridDims(m.graph.worldSize, m.graph.physicsVoxels);
    const { tilesX, tilesY } = atlasLayout(dims);
    const [w, h] = [dims[0] * tilesX, dims[1] * tilesY];
    const velocity = (i: number) => (i % 4 === 3 ? 0 : Math.sin(i * 0.37) * (1 + (i % 4)));
    return onViews(m, [
      target('sdf', 'main', w, h, (i) => (i % 4 === 3 ? 1 : 0)),
      target('velocity-b', 'main', w, h, velocity),
      target('velocity-a', 'main', w, h, velocity),
    ]);
  },
};

export const INPUT_FALSIFIERS: InputFalsifier[] = [
  readbackHealth,
  nodeCount,
  unneededAttachment,
  timingDelta,
  frameQuantile,
  unwarmedOrUnpaired,
  deviceLossBroken,
  sweepError,
  builtFacts,
  probeSize,
  projectionUndone,
];
