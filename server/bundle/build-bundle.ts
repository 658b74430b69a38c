import { randomBytes } from 'node:crypto';
import os from 'node:os';
import type { z } from 'zod';
import * as Files from '../../schemas/bundle-files.js';
import { EvidenceManifest, type FileEntry, type ImageEntry, type Limitation, type Route } from '../../schemas/evidence-manifest.js';
import { labelled, type LabelledNumber, type NumberLabel } from '../../schemas/labelled.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import { textureBytes } from '../derived/formulas.js';
import { bytesPerChannel, unpadRows } from '../image/readback.js';
import type { GateResult } from '../../schemas/bundle-files.js';
import type { ClaimVerdicts } from '../../schemas/evidence-manifest.js';
import type { ComputedMetrics } from '../mechanisms/compute-metrics.js';
import type { Measurement } from '../run/measure.js';
import type { TimingAnalysis } from '../run/timing-analysis.js';
import { adapterLabel } from './adapter-class.js';
import { digestOf, sha256 } from './digest.js';
import { PREVIEW_METHOD, previewPng } from './preview-png.js';
import { buildIdentity } from './source-closure.js';

export interface BundleInputs {
  manifest: WorkloadManifest;
  measurement: Measurement;
  timing: TimingAnalysis;
  computed: ComputedMetrics;
  gates: GateResult[];
  verdicts: ClaimVerdicts;
  limitations: Limitation[];
  adapterClass: Files.AdapterClass;
  browser: { version: string; flags: string[]; automationSurface: string };
  startedAt: string;
  finishedAt: string;
}

/** A bundle ready to be written: file bodies in ledger order, the envelope last. */
export interface BuiltBundle {
  bundleId: string;
  files: { path: string; kind: FileEntry['kind']; body: Buffer }[];
  envelope: EvidenceManifest;
}

const json = (value: unknown) => Buffer.from(`${JSON.stringify(value, null, 2)}\n`);
const M = (value: number, unit: string, source: string): LabelledNumber => labelled(value, unit, 'Measured', source);
const num = (value: number, unit: string, label: NumberLabel, source: string) => labelled(value, unit, label, source);

function validated<S extends z.ZodType>(schema: S, value: z.infer<S>, file: string): z.infer<S> {
  const r = schema.safeParse(value);
  if (!r.success) throw new Error(`${file} does not validate: ${r.error.issues.map((i) => `${i.path.join('.')}: ${i.message}`).join('; ')}`);
  return r.data;
}

export function bundleIdFor(manifest: WorkloadManifest, at: Date): string {
  const stamp = at.toISOString().replace(/[-:]/g, '').replace(/\.\d+Z$/, 'Z');
  return `${manifest.id}.${stamp}.${randomBytes(4).toString('hex')}`;
}

export function routeOf(manifest: WorkloadManifest): Route {
  const short = manifest.skill.replace(/^threejs-/, '');
  const scenario = manifest.route.scenario;
  const timeSeconds =
    manifest.graph.kind === 'aurora-slab'
      ? num(manifest.graph.timeSeconds, 's', 'Authored', 'manifest graph.timeSeconds')
      : num(0, 's', 'Authored', 'static scene: no animated time');
  const route = {
    path: `/demos/${short}/${manifest.id}/${scenario ? `?scenario=${scenario}` : ''}`,
    ...manifest.route,
    seed: `0x${manifest.seed.toString(16).padStart(8, '0')}`,
    timeSeconds,
  };
  return { ...route, stateDigest: digestOf(route) };
}

export async function buildBundle(inp: BundleInputs): Promise<BuiltBundle> {
  const { manifest, measurement: m, timing, computed } = inp;
  const bundleId = bundleIdFor(manifest, new Date(inp.finishedAt));
  const header = { schemaVersion: 2 as const, bundleId };
  const adapter = adapterLabel(m.info);
  const ident = await buildIdentity();
  const files: BuiltBundle['files'] = [];
  const add = (path: string, kind: FileEntry['kind'], body: Buffer) => files.push({ path, kind, body });
  const images: ImageEntry[] = [];

  // Raw readbacks (tightly packed rows) and their sRGB previews.
  const targets: Files.RenderTargetRecord[] = [];
  for (const [i, r] of m.readbacks.entries()) {
    const t = computed.targets[i]!;
    const scan = computed.scans.get(t.name)!;
    const raw = `readbacks/${r.name}.${r.texelType}.bin`;
    const png = `images/${r.name}.png`;
    const packedRow = r.width * r.channels * bytesPerChannel(r.texelType);
    const packed = unpadRows(r.bytes, r.width, r.height, r.channels * bytesPerChannel(r.texelType), r.bytesPerRow);
    const rawBody = Buffer.from(packed.buffer, packed.byteOffset, packed.byteLength);
    add(raw, 'raw-readback', rawBody);
    const pngBody = await previewPng(t);
    add(png, 'binary-artifact', pngBody);
    images.push({
      path: png,
      status: 'captured',
      kind: 'derived-image',
      role: r.role,
      mediaType: 'image/png',
      sha256: sha256(pngBody),
      byteLength: pngBody.byteLength,
      derivation: { method: PREVIEW_METHOD, implementation: 'server/bundle/preview-png.ts', parametersDigest: digestOf({ method: PREVIEW_METHOD }) },
      sourceCaptures: [raw],
    });
    const src = `readback of ${r.name} on ${adapter}`;
    targets.push({
      name: r.name,
      arm: r.arm,
      role: r.role,
      width: M(r.width, 'px', src),
      height: M(r.height, 'px', src),
      channels: M(r.channels, 'channels', src),
      texelType: r.texelType,
      bytesPerRow: num(packedRow, 'bytes', 'Derived', `width * channels * bytes per channel; the GPU copy used ${r.bytesPerRow}-byte rows (256-byte aligned), removed before writing`),
      byteLength: M(rawBody.byteLength, 'bytes', src),
      readbackPath: raw,
      previewPath: png,
      scan: {
        pixels: M(scan.pixels, 'pixels', src),
        nan: M(scan.nan, 'values', src),
        posInf: M(scan.posInf, 'values', src),
        negInf: M(scan.negInf, 'values', src),
        halfOverflow: M(scan.halfOverflow, 'values', `finite values above 65504 (half-float max), ${src}`),
        outOfRange: M(scan.outOfRange, 'values', src),
      },
      perChannel: scan.perChannel.map((c) => ({
        ...(Number.isFinite(c.min) ? { min: M(c.min, 'linear', src) } : {}),
        ...(Number.isFinite(c.max) ? { max: M(c.max, 'linear', src) } : {}),
        ...(Number.isFinite(c.mean) ? { mean: M(c.mean, 'linear', src) } : {}),
      })),
    });
  }

  const limitSrc = `GPUDevice.limits on ${adapter}`;
  const rendererInfo: Files.RendererInfo = {
    ...header,
    browser: { version: inp.browser.version, userAgent: m.info.userAgent, flags: inp.browser.flags },
    adapter: m.info.adapter,
    adapterClass: inp.adapterClass,
    features: m.info.features,
    limits: Object.fromEntries(Object.entries(m.info.limits).map(([k, v]) => [k, M(v, 'limit', limitSrc)])),
    isWebGPUBackend: true,
    timestampQuerySupported: m.info.timestampQuerySupported,
    reversedDepthBuffer: m.info.reversedDepthBuffer,
    threeRevision: ident.threeVersion,
  };

  const pipelineGraph: Files.PipelineGraph = {
    ...header,
    graphKind: manifest.graph.kind,
    arms: m.build.arms.map((arm) => {
      const passes = arm.passes.map((p) => ({
        name: p.name,
        kind: p.kind,
        attachments: p.attachments.map((a) => {
          const src = `${a.name} as built in the page, arm ${arm.name}`;
          return {
            ...a,
            neededBy: a.neededBy as Files.Attachment['neededBy'],
            width: M(a.width, 'px', src),
            height: M(a.height, 'px', src),
            bytes: num(textureBytes(a.width, a.height, a.format, a.type), 'bytes', 'Derived', `bytesPerTexel(${a.format}, ${a.type}) * ${a.width} * ${a.height}`),
          };
        }),
      }));
      const total = passes.flatMap((p) => p.attachments).reduce((s, a) => s + a.bytes.value, 0);
      return {
        name: arm.name,
        features: arm.features as Files.ArmGraph['features'],
        passes,
        nodeCounts: Object.fromEntries(Object.entries(arm.nodeCounts).map(([k, v]) => [k, M(v, 'nodes', `traversal of arm ${arm.name}'s output graph`)])),
        attachmentBytes: num(total, 'bytes', 'Derived', 'sum of the attachment bytes of every pass of this arm'),
      };
    }),
  };

  const timingSrc = `GPU timestamp queries (${m.info.timestampQuerySupported ? 'timestamp-query' : 'unsupported'}), ${adapter}`;
  const policy = manifest.framePolicy;
  const performanceEnvelope: Files.PerformanceEnvelope = {
    ...header,
    adapterClass: inp.adapterClass,
    timestampQuerySupported: m.info.timestampQuerySupported,
    compileMs: M(m.build.compileMs, 'ms', 'wall time of the first draw of every arm and view, pipeline compilation included'),
    warmupFrames: num(policy.warmupFrames, 'frames', 'Authored', 'manifest framePolicy.warmupFrames'),
    arms: timing.arms.map((a) => {
      const s = a.summary;
      if (!s) return { name: a.name, samples: M(0, 'frames', `timestamped frames, ${timingSrc}`) };
      const ci = s.medianCi;
      return {
        name: a.name,
        samples: M(s.n, 'frames', `timestamped frames, ${timingSrc}`),
        stats: {
          mean: M(s.mean, 'ms', timingSrc),
          p50: M(s.p50, 'ms', timingSrc),
          p95: M(s.p95, 'ms', timingSrc),
          min: M(s.min, 'ms', timingSrc),
          max: M(s.max, 'ms', timingSrc),
          ...(Number.isFinite(s.cv) ? { cv: M(s.cv, 'ratio', `stddev / mean, ${timingSrc}`) } : {}),
          ...(Number.isFinite(ci.low)
            ? { medianCi: { low: M(ci.low, 'ms', 'seeded percentile bootstrap of the median'), high: M(ci.high, 'ms', 'seeded percentile bootstrap of the median'), confidence: num(ci.confidence, 'probability', 'Authored', 'manifest framePolicy.confidence') } }
            : {}),
        },
      };
    }),
    ...(timing.delta && computed.set.metrics[`timing.${timing.delta.metric}`]
      ? {
          comparison: {
            metric: timing.delta.metric,
            baseline: timing.delta.baseline,
            candidate: timing.delta.candidate,
            pairs: M(timing.delta.pairs, 'pairs', 'complete ABBA pairs'),
            deltaMedian: computed.set.metrics[`timing.${timing.delta.metric}`]!,
            ...(timing.achieved && Number.isFinite(timing.achieved.relativeHalfWidth) ? { relativeHalfWidth: M(timing.achieved.relativeHalfWidth, 'ratio', 'CI half-width / |median delta|') } : {}),
          },
        }
      : {}),
    stop: {
      reason: m.stop.reason,
      samples: M(m.samples.length, 'frames', 'frames sampled after warm-up, all arms'),
      seconds: M(m.stop.seconds, 's', 'wall time of the sampling phase'),
      ...(timing.achieved && Number.isFinite(timing.achieved.relativeHalfWidth) ? { achievedRelativeHalfWidth: M(timing.achieved.relativeHalfWidth, 'ratio', 'CI half-width / |estimate| of the statistic sampling was driven by') } : {}),
      ...(timing.achieved ? { achievedHalfWidthMs: M(timing.achieved.halfWidthMs, 'ms', 'CI half-width of the statistic sampling was driven by') } : {}),
      targetRelativeHalfWidth: num(policy.targetRelativeHalfWidth, 'ratio', 'Authored', 'manifest framePolicy.targetRelativeHalfWidth'),
      ...(policy.targetAbsoluteHalfWidthMs !== undefined ? { targetAbsoluteHalfWidthMs: num(policy.targetAbsoluteHalfWidthMs, 'ms', 'Authored', 'manifest framePolicy.targetAbsoluteHalfWidthMs') } : {}),
    },
    harness: {
      gpuMsSum: M(timing.gpuMsSum, 'ms', `sum of per-frame GPU timestamp time, ${timingSrc}`),
      wallMsSampling: M(m.samplingWallMs, 'ms', 'wall time of the sampling phase, driver round trips included'),
      ...(Number.isFinite(timing.efficiency) ? { efficiency: M(timing.efficiency, 'ratio', 'sum of GPU timestamp time / sampling wall time') } : {}),
      missingTimestamps: M(timing.missingTimestamps, 'frames', 'frames whose timestamp query did not resolve for that frame (never filled in)'),
    },
  };

  const frameTrace = {
    ...header,
    samples: m.samples.map((s, i) => ({
      index: num(i, 'index', 'Measured', 'sampling order'),
      round: num(s.round, 'index', 'Measured', 'ABBA round'),
      arm: s.arm,
      ...(s.gpuMs !== null ? { gpuMs: M(s.gpuMs, 'ms', timingSrc) } : {}),
      wallMs: M(s.wallMs, 'ms', 'page wall time from draw to timestamp resolve'),
      passes: s.passes.map((p) => ({ uid: p.uid, ms: M(p.ms, 'ms', timingSrc) })),
    })),
  };

  const gatesFile: Files.GatesFile = { ...header, gates: inp.gates };
  const normative: [string, z.ZodType, unknown][] = [
    ['renderer-info.json', Files.RendererInfo, rendererInfo],
    ['pipeline-graph.json', Files.PipelineGraph, pipelineGraph],
    ['performance-envelope.json', Files.PerformanceEnvelope, performanceEnvelope],
    ['frame-trace.json', Files.FrameTrace, frameTrace],
    ['render-targets.json', Files.RenderTargets, { ...header, targets }],
    ['visual-errors.json', Files.VisualErrors, { ...header, comparisons: [] }],
    ['mechanism-metrics.json', Files.MechanismMetrics, { ...header, metrics: computed.set.metrics, unavailable: computed.set.unavailable }],
    ['gates.json', Files.GatesFile, gatesFile],
  ];
  for (const [file, schema, value] of normative) add(file, 'normative-json', json(validated(schema, value, file)));
  const manifestBody = json(manifest);
  add('workload-manifest.json', 'supplementary-json', manifestBody);

  // Identities: each a small string-valued document, digested canonically.
  const identities = {
    'gpu-adapter': { ...m.info.adapter, isFallbackAdapter: String(m.info.adapter.isFallbackAdapter) },
    'gpu-device': { features: m.info.features.join(','), limitsDigest: digestOf(m.info.limits) },
    browser: { version: inp.browser.version, userAgent: m.info.userAgent, flags: inp.browser.flags.join(' ') },
    'operating-system': { platform: os.platform(), release: os.release(), arch: os.arch() },
    'display-refresh': { presentation: 'offscreen render targets, no swap chain', vsync: 'none' },
    'color-pipeline': { readback: 'linear scene-referred half float, no tone mapping', preview: PREVIEW_METHOD, workingColorSpace: 'srgb-linear' },
  };
  const identity = Object.fromEntries(Object.entries(identities).map(([k, doc]) => [k, { digest: digestOf(doc), document: doc }]));
  const route = routeOf(manifest);
  const profile = manifest.comparison || manifest.gates.some((g) => g.claim === 'performanceCompliance') ? 'performance' : 'correctness';
  const sessionDoc = {
    ...header,
    sessionId: bundleId,
    profile,
    startedAt: inp.startedAt,
    finishedAt: inp.finishedAt,
    automationSurface: inp.browser.automationSurface,
    identities: identity,
    events: m.events,
    workloadManifestSha256: sha256(manifestBody),
  } as const;
  add('capture-session.json', 'capture-session-document', json(validated(Files.CaptureSessionDocument, sessionDoc, 'capture-session.json')));

  const ledger: Files.WriteLedger = {
    ...header,
    writes: files.map((f, i) => ({ seq: num(i, 'index', 'Measured', 'write order'), path: f.path, sha256: sha256(f.body), byteLength: num(f.body.byteLength, 'bytes', 'Measured', 'bytes written'), writtenAt: inp.finishedAt })),
  };
  add('write-ledger.json', 'capture-session-write-ledger', json(validated(Files.WriteLedger, ledger, 'write-ledger.json')));

  const ref = (path: string) => {
    const f = files.find((x) => x.path === path)!;
    return { path, sha256: sha256(f.body), byteLength: f.body.byteLength };
  };
  const envelope = validated(
    EvidenceManifest,
    {
      schemaVersion: 2,
      labId: manifest.id,
      bundleId,
      bundleKind: 'raw-capture-session',
      publishable: false,
      skill: manifest.skill,
      threeRevision: '0.185.1',
      sourceClosureHash: ident.sourceClosureHash,
      buildRevision: ident.buildRevision,
      route,
      limitations: inp.limitations,
      claimVerdicts: inp.verdicts,
      captureSessions: [
        {
          sessionId: bundleId,
          profile,
          automationSurface: inp.browser.automationSurface,
          adapterClass: inp.adapterClass,
          adapterIdentity: { kind: 'gpu-adapter', digest: identity['gpu-adapter']!.digest },
          deviceIdentity: { kind: 'gpu-device', digest: identity['gpu-device']!.digest },
          browserIdentity: { kind: 'browser', digest: identity.browser!.digest },
          osIdentity: { kind: 'operating-system', digest: identity['operating-system']!.digest },
          refreshIdentity: { kind: 'display-refresh', digest: identity['display-refresh']!.digest },
          colorIdentity: { kind: 'color-pipeline', digest: identity['color-pipeline']!.digest },
          limitationsDigest: digestOf(inp.limitations),
          threeRevision: '0.185.1',
          sourceClosureHash: ident.sourceClosureHash,
          buildRevision: ident.buildRevision,
          startedAt: inp.startedAt,
          finishedAt: inp.finishedAt,
          routePath: route.path,
          routeDigest: digestOf(route),
          stateDigest: route.stateDigest,
          document: { kind: 'capture-session-document', ...ref('capture-session.json') },
          writeLedger: { kind: 'capture-session-write-ledger', ...ref('write-ledger.json') },
          rendererInitialized: true,
          isWebGPUBackend: true,
          timestampQuerySupported: m.info.timestampQuerySupported,
        },
      ],
      files: [
        { path: 'evidence-manifest.json', status: 'self-excluded', kind: 'evidence-manifest', reason: 'the envelope cannot hash itself' },
        ...files.map((f) => ({ path: f.path, status: 'captured' as const, kind: f.kind, sha256: sha256(f.body), byteLength: f.body.byteLength })),
      ],
      images,
      promotion: {
        status: 'NOT_ELIGIBLE',
        binding: null,
        bindingDigest: null,
        visualSignoff: { status: 'NOT_REVIEWED', reviewer: null, reviewedAt: null, reviewDigest: null, reviewedImages: [], notes: [] },
      },
    },
    'evidence-manifest.json',
  );
  return { bundleId, files, envelope };
}

