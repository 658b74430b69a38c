import { randomBytes } from 'node:crypto';
import os from 'node:os';
import type { z } from 'zod';
import type { ArmPlan } from '../../schemas/arm-plan.js';
import type * as Files from '../../schemas/bundle-files.js';
import type { ConfigurationResult, GateResult } from '../../schemas/bundle-files.js';
import { BUNDLE_FILES, type BundleFileName } from '../../schemas/bundle-layout.js';
import type { ClaimVerdicts } from '../../schemas/evidence-manifest.js';
import { EvidenceManifest, type FileEntry, type ImageEntry, type Limitation, type Route } from '../../schemas/evidence-manifest.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import type { PageRendererInfo } from '../../schemas/page-protocol.js';
import type { Measurement, PhaseEntry, TimingAnalysis } from '../measurement.js';
import type { ComputedMetrics } from '../metrics/compute-metrics.js';
import { adapterLabel } from './adapter-class.js';
import { digestOf, sha256 } from './digest.js';
import { json, measured as M, num } from './labels.js';
import { frameTrace, performanceEnvelope } from './performance-files.js';
import { pipelineGraph } from './pipeline-file.js';
import { PREVIEW_METHOD } from './preview-png.js';
import { renderTargetFiles, type StoredReadback } from './render-target-files.js';
import { buildIdentity, closureWithModule } from './source-closure.js';
import { sweepFiles } from './sweep-files.js';

export interface BundleInputs {
  manifest: WorkloadManifest;
  measurement: Measurement;
  timing: TimingAnalysis;
  computed: ComputedMetrics;
  gates: GateResult[];
  configuration: ConfigurationResult[];
  verdicts: ClaimVerdicts;
  limitations: Limitation[];
  adapterClass: Files.AdapterClass;
  browser: { runtime: Files.RuntimeKind; version: string; flags: string[]; automationSurface: string };
  startedAt: string;
  finishedAt: string;
  producer: { workerId: string; host: string; lane: string };
  /** The job's phases so far; this bundle's own build is timed from `bundleStarted` (performance.now()). */
  phases: PhaseEntry[];
  bundleStarted: number;
  /** The readbacks as stored (storeReadbacks, started as soon as the measurement was in). */
  storedReadbacks: Promise<StoredReadback[]>;
  /** A user's module: the source closure it was bundled from, recorded as `module-sources.json`. */
  moduleSources?: Omit<Files.ModuleSources, 'schemaVersion' | 'bundleId'> | null;
}

/** A bundle ready to be written: file bodies in ledger order, the envelope last. */
export interface BuiltBundle {
  bundleId: string;
  files: { path: string; kind: FileEntry['kind']; body: Buffer }[];
  envelope: EvidenceManifest;
  /** This bundle's own build, as its capture-session.json records it. */
  buildPhase: PhaseEntry;
}

/** The identity document of an adapter; its digest names the adapter for routing and comparison. */
export function adapterIdentityDocument(info: PageRendererInfo): Record<string, string> {
  return { ...info.adapter, isFallbackAdapter: String(info.adapter.isFallbackAdapter) };
}

/** Where the arms ran and why they stayed together. */
function producerOf(who: BundleInputs['producer'], plan: ArmPlan): Files.Producer {
  const arms = plan.arms.map((a) => a.name);
  const pairedArms = [...new Set(plan.pairs.flatMap((p) => [p.baseline, p.candidate]))];
  const placement =
    pairedArms.length > 0
      ? `one worker: ${plan.pairs.length} paired timing comparison(s) interleave their arms frame by frame, and a paired delta is only valid on one device`
      : arms.length > 1
        ? 'one worker: the arms share one page and one adapter, so their errors and costs compare on one device'
        : 'one worker: a single arm';
  return { ...who, arms, pairedArms, placement };
}

function validated<S extends z.ZodType>(schema: S, value: z.infer<S>, file: string): z.infer<S> {
  const r = schema.safeParse(value);
  if (!r.success)
    throw new Error(`${file} does not validate: ${r.error.issues.map((i) => `${i.path.join('.')}: ${i.message}`).join('; ')}`);
  return r.data;
}

export function bundleIdFor(manifest: WorkloadManifest, at: Date): string {
  const stamp = at
    .toISOString()
    .replace(/[-:]/g, '')
    .replace(/\.\d+Z$/, 'Z');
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
  const built = await buildIdentity();
  const ident = { ...built, sourceClosureHash: closureWithModule(built.sourceClosureHash, inp.moduleSources) };
  const files: BuiltBundle['files'] = [];
  const add = (path: string, kind: FileEntry['kind'], body: Buffer) => files.push({ path, kind, body });

  const targetFiles = await renderTargetFiles(m, computed, adapter, await inp.storedReadbacks);
  files.push(...targetFiles.files);
  const images: ImageEntry[] = [...targetFiles.images];
  const targets = targetFiles.records;

  const limitSrc = `GPUDevice.limits on ${adapter}`;
  const rendererInfo: Files.RendererInfo = {
    ...header,
    runtime: inp.browser.runtime,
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

  const sweep = computed.sweep ? await sweepFiles(header, computed.sweep) : null;
  if (sweep) {
    files.push(...sweep.files);
    images.push(...sweep.images);
  }
  const gatesFile: Files.GatesFile = { ...header, gates: inp.gates, configuration: inp.configuration };
  const normative: [BundleFileName, unknown][] = [
    ['renderer-info.json', rendererInfo],
    ['pipeline-graph.json', pipelineGraph(header, m, manifest.graph.kind)],
    ['performance-envelope.json', performanceEnvelope(header, m, timing, computed.set, inp.adapterClass, adapter)],
    ['frame-trace.json', frameTrace(header, m, manifest, adapter)],
    ['render-targets.json', { ...header, targets }],
    ['visual-errors.json', { ...header, comparisons: [] }],
    ['mechanism-metrics.json', { ...header, metrics: computed.set.metrics, unavailable: computed.set.unavailable }],
    ['gates.json', gatesFile],
    ...(sweep ? [['sweep-results.json', sweep.results] as [BundleFileName, unknown]] : []),
  ];
  for (const [file, value] of normative) add(file, 'normative-json', json(validated(BUNDLE_FILES[file] as z.ZodType, value, file)));
  const manifestBody = json(manifest);
  add('workload-manifest.json', 'supplementary-json', manifestBody);
  if (inp.moduleSources)
    add(
      'module-sources.json',
      'supplementary-json',
      json(validated(BUNDLE_FILES['module-sources.json'], { ...header, ...inp.moduleSources }, 'module-sources.json')),
    );

  // Identities: each a small string-valued document, digested canonically.
  const identities = {
    'gpu-adapter': adapterIdentityDocument(m.info),
    'gpu-device': { features: m.info.features.join(','), limitsDigest: digestOf(m.info.limits) },
    browser: { version: inp.browser.version, userAgent: m.info.userAgent, flags: inp.browser.flags.join(' ') },
    'operating-system': { platform: os.platform(), release: os.release(), arch: os.arch() },
    'display-refresh': { presentation: 'offscreen render targets, no swap chain', vsync: 'none' },
    'color-pipeline': {
      readback: 'linear scene-referred half float, no tone mapping',
      preview: PREVIEW_METHOD,
      workingColorSpace: 'srgb-linear',
    },
  };
  const identity = Object.fromEntries(Object.entries(identities).map(([k, doc]) => [k, { digest: digestOf(doc), document: doc }]));
  const route = routeOf(manifest);
  const profile = manifest.comparison || manifest.gates.some((g) => g.claim === 'performanceCompliance') ? 'performance' : 'correctness';
  // Everything but the session document, the ledger and the envelope is built and hashed by now.
  const buildPhase: PhaseEntry = {
    phase: 'bundle-build',
    ms: performance.now() - inp.bundleStarted,
    detail: `${files.length} files encoded and hashed`,
  };
  const phases = [...inp.phases, buildPhase];
  const sessionDoc = {
    ...header,
    sessionId: bundleId,
    profile,
    startedAt: inp.startedAt,
    finishedAt: inp.finishedAt,
    automationSurface: inp.browser.automationSurface,
    runtime: inp.browser.runtime,
    identities: identity,
    events: m.events,
    workloadManifestSha256: sha256(manifestBody),
    producer: producerOf(inp.producer, m.plan),
    phases: phases.map((p) => ({ phase: p.phase, ms: M(p.ms, 'ms', 'wall time on the driver process clock'), detail: p.detail })),
  } as const;
  add(
    'capture-session.json',
    'capture-session-document',
    json(validated(BUNDLE_FILES['capture-session.json'], sessionDoc, 'capture-session.json')),
  );

  const ledger: Files.WriteLedger = {
    ...header,
    writes: files.map((f, i) => ({
      seq: num(i, 'index', 'Measured', 'write order'),
      path: f.path,
      sha256: sha256(f.body),
      byteLength: num(f.body.byteLength, 'bytes', 'Measured', 'bytes written'),
      writtenAt: inp.finishedAt,
    })),
  };
  add('write-ledger.json', 'capture-session-write-ledger', json(validated(BUNDLE_FILES['write-ledger.json'], ledger, 'write-ledger.json')));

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
        ...files.map((f) => ({
          path: f.path,
          status: 'captured' as const,
          kind: f.kind,
          sha256: sha256(f.body),
          byteLength: f.body.byteLength,
        })),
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
  return { bundleId, files, envelope, buildPhase };
}
