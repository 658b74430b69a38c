import { z } from 'zod';
import { kindOf, MECHANISM_GRAPHS, MECHANISMS, type MechanismKind } from '../mechanisms/registry.js';
import { ClaimName, LabelledNumber, Sha256, Slug } from './labelled.js';
import { int, real } from './param-ranges.js';
import { Skill } from './skill.js';
import { GoldenImage, normalPath, WorkloadFiles } from './workload-files.js';

/** Limits that hold on any adapter; the adapter's own maxTextureDimension2D is checked at run time. */
export const MANIFEST_LIMITS = {
  maxDimension: 8192,
  maxDevicePixels: 8_388_608,
  maxSamples: 5000,
  maxWarmupFrames: 240,
  maxSeconds: 900,
  maxGates: 64,
} as const;

export { Skill };

/** How a block's frames are submitted: back to back as an application renders, or each on an idle GPU. */
export const FrameMode = z.enum(['pipelined', 'isolated']);
export type FrameMode = z.infer<typeof FrameMode>;

/** Passes a scene may declare; the page builds a pass only when a declared feature needs it. */
export const Feature = z.enum(['ao', 'normal-mrt', 'denoise', 'bloom', 'emissive-mrt', 'velocity-mrt']);
export type Feature = z.infer<typeof Feature>;

/** A workload's graph: one of the registered mechanisms' parameter schemas, picked by `kind`. */
export const Graph = z.discriminatedUnion('kind', MECHANISM_GRAPHS);
export type Graph = z.infer<typeof Graph>;
export type GraphKind = Graph['kind'];

const uniqueFeatures = z
  .array(Feature)
  .max(Feature.options.length)
  .refine((xs) => new Set(xs).size === xs.length, 'features must be unique');

/** A graph parameter value in a sweep or extreme: merged into the graph and validated there. */
const ParamValue = z.union([z.number(), z.boolean(), z.string().max(64)]);
const ParamOverrides = z.record(z.string().regex(/^(features\.)?[a-zA-Z][a-zA-Z0-9-]*$/), ParamValue);

export const Arm = z.strictObject({
  name: Slug,
  features: uniqueFeatures,
  /** Graph parameters this arm alone overrides (e.g. how far a GTAO arm draws); features are listed above. */
  params: z.record(z.string().regex(/^[a-zA-Z][a-zA-Z0-9-]*$/), ParamValue).optional(),
});
export type Arm = z.infer<typeof Arm>;

export const ExplicitFramePolicy = z
  .strictObject({
    warmupFrames: int(0, MANIFEST_LIMITS.maxWarmupFrames),
    minSamples: int(2, MANIFEST_LIMITS.maxSamples),
    maxSamples: int(2, MANIFEST_LIMITS.maxSamples),
    maxSeconds: real(0.5, MANIFEST_LIMITS.maxSeconds),
    /** Stop when the CI half-width is within this fraction of the estimate ... */
    targetRelativeHalfWidth: real(0.001, 1),
    /** ... or within this many milliseconds (a delta near zero has no useful relative width). */
    targetAbsoluteHalfWidthMs: real(0, 1000).optional(),
    confidence: real(0.5, 0.999),
    /** `pipelined` (default): frames back to back, as an application renders; `isolated`: the queue drained after each. */
    frames: FrameMode.optional(),
  })
  .refine((p) => p.minSamples <= p.maxSamples, { message: 'minSamples must not exceed maxSamples', path: ['minSamples'] });
export type ExplicitFramePolicy = z.infer<typeof ExplicitFramePolicy>;

/** Named trade-offs between measurement time and confidence. */
export const FRAME_POLICY_PRESETS = {
  quick: { warmupFrames: 2, minSamples: 8, maxSamples: 40, maxSeconds: 10, targetRelativeHalfWidth: 0.1, confidence: 0.9 },
  standard: { warmupFrames: 6, minSamples: 16, maxSamples: 200, maxSeconds: 60, targetRelativeHalfWidth: 0.05, confidence: 0.95 },
  exhaustive: { warmupFrames: 12, minSamples: 50, maxSamples: 2000, maxSeconds: 300, targetRelativeHalfWidth: 0.02, confidence: 0.99 },
} as const satisfies Record<string, ExplicitFramePolicy>;

/** A manifest's framePolicy as written: explicit numbers, or a preset by name. */
export const FramePolicyInput = z.union([
  ExplicitFramePolicy,
  z.strictObject({ mode: z.enum(['quick', 'standard', 'exhaustive']), frames: FrameMode.optional() }),
]);
export type FramePolicyInput = z.infer<typeof FramePolicyInput>;

/** The policy a run samples under: every number set, the frame mode chosen, and where the numbers came from (`mode`). */
export type ResolvedFramePolicy = Omit<ExplicitFramePolicy, 'frames'> & {
  mode: keyof typeof FRAME_POLICY_PRESETS | 'explicit';
  frames: FrameMode;
};

export function resolveFramePolicy(p: FramePolicyInput): ResolvedFramePolicy {
  return 'mode' in p
    ? { ...FRAME_POLICY_PRESETS[p.mode], mode: p.mode, frames: p.frames ?? 'pipelined' }
    : { ...p, mode: 'explicit', frames: p.frames ?? 'pipelined' };
}

export const Comparison = z
  .strictObject({
    metric: Slug,
    baseline: Arm,
    candidate: Arm,
    /**
     * A third arm measured against the same baseline: its paired delta is the cost an equivalence
     * gate must rule out, and `timing.<metric>.share-of-<reference.metric>` states the candidate's
     * delta as a share of it.
     */
    reference: z.strictObject({ metric: Slug, arm: Arm }).optional(),
  })
  .refine((c) => c.baseline.name !== c.candidate.name, { message: 'arms need distinct names', path: ['candidate', 'name'] })
  .refine((c) => !c.reference || ![c.baseline.name, c.candidate.name].includes(c.reference.arm.name), {
    message: 'arms need distinct names',
    path: ['reference', 'arm', 'name'],
  })
  .refine((c) => !c.reference || c.reference.metric !== c.metric, {
    message: 'the reference needs a metric of its own',
    path: ['reference', 'metric'],
  });
export type Comparison = z.infer<typeof Comparison>;

export const GateComparison = z.enum(['<=', '>=', '<', '>', '==']);
export type GateComparison = z.infer<typeof GateComparison>;

export const GateSpec = z.strictObject({
  id: Slug,
  claim: ClaimName,
  /** Key into the metrics a run produces, e.g. `derived.gtao-taps-per-pixel`. */
  metric: z.string().regex(/^[a-z][a-z0-9-]*(\.[a-z0-9][a-z0-9-]*)+$/, 'dotted lower-case metric key'),
  comparison: GateComparison,
  threshold: LabelledNumber,
  /** Allowed |value - threshold| for `==`. */
  tolerance: z.number().min(0).max(1e6).optional(),
});
export type GateSpec = z.infer<typeof GateSpec>;

/**
 * A check of configuration: a value that follows from the manifest or a constant the page was built
 * with (a formula of manifest parameters, a list length in the page's code). It is shown in the
 * bundle as configuration, never as evidence, and feeds no claim.
 */
export const ConfigurationCheckSpec = GateSpec.omit({ claim: true });
export type ConfigurationCheckSpec = z.infer<typeof ConfigurationCheckSpec>;

/**
 * Numbers the seed states (ghost positions, slab bounds, probe size, ...), copied into the manifest
 * so mechanisms compare what was measured against them. The page never sees them: a page whose own
 * constant drifted from the seed fails instead of agreeing with itself.
 */
export const SeedValue = z.strictObject({
  values: z.array(z.number().refine(Number.isFinite, 'must be a finite number')).min(1).max(64),
  unit: z.string().min(1),
  label: z.literal('Authored'),
  source: z.string().min(1),
});
export type SeedValue = z.infer<typeof SeedValue>;

export const SWEEP_LIMITS = { maxVariants: 32, maxValuesPerParameter: 8, maxExtremes: 16 } as const;

export const Sweep = z.strictObject({
  /** Shared baseline every variant is interleaved against, so costs are paired deltas. */
  baseline: Arm,
  /** Features of every variant; `features.<name>` parameters toggle one per variant. */
  features: uniqueFeatures,
  parameters: z.record(
    z.string().regex(/^(features\.)?[a-zA-Z][a-zA-Z0-9-]*$/),
    z.array(ParamValue).min(1).max(SWEEP_LIMITS.maxValuesPerParameter),
  ),
  reference: z.strictObject({
    params: ParamOverrides,
    /** Render at k times the resolution and box-filter down in linear light. */
    supersample: int(1, 4),
  }),
  error: z.strictObject({
    metric: z.enum(['rmse', 'relative-mse', 'flip-ldr', 'flip-hdr']),
    view: Slug,
    tilePixels: int(4, 64),
  }),
  budget: z.strictObject({ maxError: z.number().min(0).optional(), maxCostMs: z.number().min(0).optional() }).optional(),
});
export type Sweep = z.infer<typeof Sweep>;

export const Extreme = z.strictObject({
  id: Slug,
  params: ParamOverrides,
  /** A fixed size, or `transpose`: the manifest's own resolution turned portrait/landscape, so the extreme follows it. */
  resolution: z
    .union([
      z.strictObject({ width: int(1, MANIFEST_LIMITS.maxDimension), height: int(1, MANIFEST_LIMITS.maxDimension) }),
      z.literal('transpose'),
    ])
    .optional(),
});
export type Extreme = z.infer<typeof Extreme>;

const RouteIds = z.strictObject({
  scenario: Slug.nullable(),
  mechanism: Slug.nullable(),
  mode: Slug.nullable(),
  tier: Slug.nullable(),
  camera: Slug.nullable(),
});

/**
 * The worker a workload needs: performance evidence wants a real GPU (`adapterClass: hardware`) or one
 * named adapter (its identity digest, as bundles record it); correctness workloads leave this out and run anywhere.
 */
export const WorkerRequirement = z
  .strictObject({
    adapterClass: z.enum(['hardware', 'software']).optional(),
    adapterIdentity: Sha256.optional(),
  })
  .refine((r) => r.adapterClass !== undefined || r.adapterIdentity !== undefined, 'name an adapterClass, an adapterIdentity or both');
export type WorkerRequirement = z.infer<typeof WorkerRequirement>;

const ManifestShape = z.strictObject({
  manifestVersion: z.literal(1),
  id: Slug.max(80),
  skill: Skill,
  title: z.string().min(1).max(200),
  route: RouteIds,
  seed: z.number().int().min(0).max(0xffffffff),
  resolution: z.strictObject({
    width: int(16, MANIFEST_LIMITS.maxDimension),
    height: int(16, MANIFEST_LIMITS.maxDimension),
    dpr: real(0.5, 4),
  }),
  graph: Graph,
  features: uniqueFeatures,
  framePolicy: FramePolicyInput,
  comparison: Comparison.optional(),
  sweep: Sweep.optional(),
  extremes: z.array(Extreme).max(SWEEP_LIMITS.maxExtremes).optional(),
  gates: z.array(GateSpec).min(1).max(MANIFEST_LIMITS.maxGates),
  configuration: z.array(ConfigurationCheckSpec).max(MANIFEST_LIMITS.maxGates).optional(),
  seedValues: z.record(Slug, SeedValue).optional(),
  requires: WorkerRequirement.optional(),
  /** The A/A self-check of this workload: `render-evidence calibrate` runs its arm against itself this many times. */
  calibration: z.strictObject({ runs: int(2, 200) }).optional(),
  /** Golden images views are compared against, by name (`golden.<name>.<metric>`). */
  goldens: z.record(Slug, GoldenImage).optional(),
  /** The files beside the manifest it reads (a module's sources, golden images); filled in by the CLI or the archive upload. */
  files: WorkloadFiles.optional(),
});

export const WorkloadManifest = ManifestShape.superRefine((m, ctx) => {
  const { width, height, dpr } = m.resolution;
  const device = Math.round(width * dpr) * Math.round(height * dpr);
  if (device > MANIFEST_LIMITS.maxDevicePixels) {
    ctx.addIssue({
      code: 'custom',
      path: ['resolution'],
      message: `device pixels ${device} exceed the budget ${MANIFEST_LIMITS.maxDevicePixels}`,
    });
  }
  if (Math.max(Math.round(width * dpr), Math.round(height * dpr)) > MANIFEST_LIMITS.maxDimension) {
    ctx.addIssue({
      code: 'custom',
      path: ['resolution', 'dpr'],
      message: `width or height times dpr exceeds ${MANIFEST_LIMITS.maxDimension}`,
    });
  }
  const ids = new Set<string>();
  const checkIds = (list: ConfigurationCheckSpec[], field: 'gates' | 'configuration') =>
    list.forEach((g, i) => {
      if (ids.has(g.id)) ctx.addIssue({ code: 'custom', path: [field, i, 'id'], message: `duplicate gate id ${g.id}` });
      ids.add(g.id);
      if (g.comparison === '==' && g.tolerance === undefined) {
        ctx.addIssue({ code: 'custom', path: [field, i, 'tolerance'], message: "a '==' gate needs a tolerance" });
      }
    });
  checkIds(m.gates, 'gates');
  checkIds(m.configuration ?? [], 'configuration');
  checkOverrides(m, ctx);
  checkFiles(m, ctx);
  const expectedSkill = SKILL_OF_GRAPH[m.graph.kind];
  if (expectedSkill !== null && m.skill !== expectedSkill) {
    ctx.addIssue({ code: 'custom', path: ['skill'], message: `graph ${m.graph.kind} belongs to ${expectedSkill}` });
  }
});
export type WorkloadManifest = z.infer<typeof WorkloadManifest>;

/** The skill each graph kind belongs to; a user's module may claim under any skill (null). */
export const SKILL_OF_GRAPH = Object.fromEntries(MECHANISMS.map((m) => [kindOf(m), m.skill])) as Record<MechanismKind, Skill | null>;

/** Device-pixel size of the render targets a manifest asks for. */
export function devicePixelSize(m: WorkloadManifest): { width: number; height: number } {
  return { width: Math.round(m.resolution.width * m.resolution.dpr), height: Math.round(m.resolution.height * m.resolution.dpr) };
}

/** Apply parameter overrides to a graph; `features.<name>` keys toggle features instead. */
export function applyOverrides(
  graph: Graph,
  features: Feature[],
  params: Record<string, string | number | boolean>,
): { graph: unknown; features: Feature[] } {
  const g: Record<string, unknown> = graph.kind === 'module' ? { ...graph.params } : { ...graph };
  let f = [...features];
  for (const [key, value] of Object.entries(params)) {
    if (key.startsWith('features.')) {
      const name = key.slice('features.'.length) as Feature;
      f = f.filter((x) => x !== name);
      if (value === true) f.push(name);
    } else g[key] = value;
  }
  // A module's parameters live under `params`: an override replaces one of them.
  return { graph: graph.kind === 'module' ? { ...graph, params: g } : g, features: f };
}

/** Every combination of a sweep's parameter values, in a stable order. */
export function sweepGrid(parameters: Record<string, (string | number | boolean)[]>): Record<string, string | number | boolean>[] {
  return Object.entries(parameters).reduce<Record<string, string | number | boolean>[]>(
    (acc, [key, values]) => acc.flatMap((combo) => values.map((v) => ({ ...combo, [key]: v }))),
    [{}],
  );
}

function checkOverrides(m: z.infer<typeof ManifestShape>, ctx: z.RefinementCtx): void {
  const check = (params: Record<string, string | number | boolean>, path: (string | number)[]) => {
    for (const key of Object.keys(params)) {
      if (key.startsWith('features.')) {
        if (!Feature.safeParse(key.slice('features.'.length)).success)
          ctx.addIssue({ code: 'custom', path: [...path, key], message: `unknown feature ${key.slice(9)}` });
        else if (typeof params[key] !== 'boolean')
          ctx.addIssue({ code: 'custom', path: [...path, key], message: 'a feature toggle takes true or false' });
      } else if (m.graph.kind === 'module' ? !(key in m.graph.params) : key === 'kind' || !(key in GRAPH_SHAPES[m.graph.kind])) {
        ctx.addIssue({ code: 'custom', path: [...path, key], message: `${m.graph.kind} graphs have no parameter ${key}` });
      }
    }
    const merged = Graph.safeParse(applyOverrides(m.graph, m.features, params).graph);
    if (!merged.success)
      for (const issue of merged.error.issues)
        ctx.addIssue({ code: 'custom', path: [...path, ...issue.path.map(String)], message: issue.message });
  };
  if (m.comparison)
    for (const side of ['baseline', 'candidate'] as const) check(m.comparison[side].params ?? {}, ['comparison', side, 'params']);
  if (m.comparison?.reference) check(m.comparison.reference.arm.params ?? {}, ['comparison', 'reference', 'arm', 'params']);
  if (m.sweep) {
    check(m.sweep.baseline.params ?? {}, ['sweep', 'baseline', 'params']);
    const size = Object.values(m.sweep.parameters).reduce((n, values) => n * values.length, 1);
    if (size > SWEEP_LIMITS.maxVariants)
      ctx.addIssue({
        code: 'custom',
        path: ['sweep', 'parameters'],
        message: `the sweep expands to ${size} variants, more than ${SWEEP_LIMITS.maxVariants}`,
      });
    else for (const [i, combo] of sweepGrid(m.sweep.parameters).entries()) check(combo, ['sweep', 'parameters', `variant ${i}`]);
    check(m.sweep.reference.params, ['sweep', 'reference', 'params']);
  }
  const ids = new Set<string>();
  m.extremes?.forEach((e, i) => {
    if (ids.has(e.id)) ctx.addIssue({ code: 'custom', path: ['extremes', i, 'id'], message: `duplicate extreme id ${e.id}` });
    ids.add(e.id);
    check(e.params, ['extremes', i, 'params']);
  });
}

/** Each kind's parameter names, for naming an override the graph does not have. */
/** Every file the manifest names must travel with it, once its files are attached. */
function checkFiles(m: z.infer<typeof ManifestShape>, ctx: z.RefinementCtx): void {
  if (!m.files) return;
  const present = new Set(Object.keys(m.files).map(normalPath));
  if (m.graph.kind === 'module' && !present.has(normalPath(m.graph.entry)))
    ctx.addIssue({ code: 'custom', path: ['graph', 'entry'], message: `${m.graph.entry} is not among the workload's files` });
  for (const [name, g] of Object.entries(m.goldens ?? {})) {
    if ('file' in g && !present.has(normalPath(g.file)))
      ctx.addIssue({ code: 'custom', path: ['goldens', name, 'file'], message: `${g.file} is not among the workload's files` });
  }
}

const GRAPH_SHAPES = Object.fromEntries(MECHANISMS.map((m) => [kindOf(m), m.graph.shape])) as Record<MechanismKind, object>;
