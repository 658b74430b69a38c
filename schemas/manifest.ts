import { z } from 'zod';
import { FrameMode } from './page-protocol.js';
import { ClaimName, LabelledNumber, Sha256, Slug } from './labelled.js';
import { MATERIAL_PLATE_OPTIONS, MaterialAtlasGraph, MaterialColorGraph, MaterialInstancesGraph, MaterialLedgerGraph, MaterialProbeGraph, MaterialTerrainGraph } from '../mechanisms/shared/material-graphs.js';

/** Limits that hold on any adapter; the adapter's own maxTextureDimension2D is checked at run time. */
export const MANIFEST_LIMITS = {
  maxDimension: 8192,
  maxDevicePixels: 8_388_608,
  maxSamples: 5000,
  maxWarmupFrames: 240,
  maxSeconds: 900,
  maxGates: 64,
} as const;

export const Skill = z.enum(['threejs-procedural-materials', 'threejs-ambient-contact-shading', 'threejs-procedural-vfx']);
export type Skill = z.infer<typeof Skill>;

/** Passes a scene may declare; the page builds a pass only when a declared feature needs it. */
export const Feature = z.enum(['ao', 'normal-mrt', 'denoise', 'bloom', 'emissive-mrt', 'velocity-mrt']);
export type Feature = z.infer<typeof Feature>;

const int = (min: number, max: number) => z.number().int().min(min).max(max);
const real = (min: number, max: number) => z.number().min(min).max(max);

export const MaterialIdentity = z.enum(['antique-gold', 'walnut', 'ebony', 'lava']);

export const MaterialPlateGraph = z.strictObject({
  kind: z.literal('material-plate'),
  identities: z.array(MaterialIdentity).min(1).max(2),
  projection: z.enum(['uv', 'object', 'world']),
  metersPerWorldUnit: real(1e-3, 1e3),
  textureScaleMeters: real(1e-3, 100),
  heightScaleMeters: real(0, 0.1),
  f0ProbeIor: real(1, 3),
  ...MATERIAL_PLATE_OPTIONS,
});

/**
 * A discontinuity under a temporal AO graph: a `camera-cut`; changed `geometry` (an occluder moved),
 * `deformation` (its vertices sheared) or `coverage` (an occluder hidden); an `ao-parameter` change
 * (radius, thickness); a `quality` migration (GTAO resolution scale); an uncompensated `rebase`
 * (content moved, camera not); a world `scale` change (AO distances converted); and the radiance-only
 * changes `direct-light` (the sun dimmed, as a shadow does) and `emissive` (an occluder starts to glow).
 */
export const AoHistoryEvent = z.enum(['camera-cut', 'geometry', 'deformation', 'coverage', 'ao-parameter', 'quality', 'rebase', 'scale', 'direct-light', 'emissive']);
export type AoHistoryEvent = z.infer<typeof AoHistoryEvent>;

export const GtaoGraph = z.strictObject({
  kind: z.literal('gtao'),
  /**
   * `wall-receiver` (hemisphere + sun), the same geometry lit by `direct-only` light or by
   * `emissive-only` materials (AO must not change either), an `open-plane` with no occluder in
   * radius, `thin-silhouette` slats floating far in front of a wall/floor crease, and
   * `transparent-receiver` (a transparent box beside the opaque one).
   */
  scene: z.enum(['wall-receiver', 'direct-only', 'emissive-only', 'open-plane', 'thin-silhouette', 'transparent-receiver']),
  samples: int(1, 64),
  resolutionScale: real(0.1, 1),
  radius: real(0.01, 10),
  /**
   * The radius in pixels instead of world units: the page sets radius = radiusPixels x the world
   * size of one pixel at the nearest occluder (2 d tan(fov/2) / height), so "below a pixel" means
   * the same at every resolution.
   */
  radiusPixels: real(0.001, 1000).optional(),
  thickness: real(0.01, 10),
  /**
   * Camera path: the scene's `three-quarter` view, a `grazing` view a few degrees above the
   * receiver, or `screen-edge`: the eye in the plane of the box's right face, the frame a window of
   * a view twice as wide, centred (the box's face on the middle column); the `visibility-edge` probe
   * moves the window right by half its width, so the box leaves the view and its contact lies on the left edge.
   */
  camera: z.enum(['three-quarter', 'grazing', 'screen-edge']).default('three-quarter'),
  /** Camera near/far planes (the page refuses near >= far). */
  near: real(1e-4, 10).default(0.1),
  far: real(1, 1e6).default(50),
  /** The seed tier the manifest claims; gated against the built graph, never applied to it. */
  tier: z.enum(['none', 'full', 'balanced', 'constrained']).default('none'),
  /**
   * How an arm without the `ao` feature turns AO off: `rebuild` the output graph without it (the
   * seed's rule), or `zero-strength`, the known mistake that keeps its passes in the graph.
   */
  aoBypass: z.enum(['rebuild', 'zero-strength']).default('rebuild'),
  /**
   * `candidate`: the comparison candidate (without `ao`) is built with the complete AO graph, drawn,
   * then switched off at run time by `aoBypass`; the baseline is built without AO from the start.
   */
  toggleOff: z.enum(['none', 'candidate']).default('none'),
  /**
   * Temporal policy: `traa` enables GTAO's temporal rotation with a live TRAA resolve;
   * `rotation-only` is the known mistake of rotating the pattern without TRAA.
   */
  temporal: z.enum(['off', 'traa', 'rotation-only']).default('off'),
  /**
   * At each history event: `rebuild` the TRAA node and output graph (the seed's rule: TRAANode has
   * no public reset and no radiance-reactive mask), or the mistake of keeping its history.
   */
  cameraCut: z.enum(['none', 'rebuild', 'keep-history']).default('none'),
  /** The discontinuities drawn after accumulated history, each answered by `cameraCut` (see AoHistoryEvent). */
  historyEvents: z.array(AoHistoryEvent).min(1).max(AoHistoryEvent.options.length).refine((xs) => new Set(xs).size === xs.length, 'history events must be unique').default(['camera-cut']),
  /**
   * How far the production graph is drawn: the complete `lit` image; only the AO `visibility`
   * (scene pass -> GTAO -> reconstruction, shown fullscreen, no second lit pass); or only the
   * depth(+normal) scene `prepass`. Comparison arms set it to isolate deltaSecondScene and deltaNormal.
   */
  drawUntil: z.enum(['lit', 'visibility', 'prepass']).default('lit'),
  /** Known mistakes, each modelled so a negative test can catch it: AO as a final-colour multiply, ... */
  aoComposition: z.enum(['indirect', 'final-multiply', 'display-multiply']).default('indirect'),
  /**
   * `hdr`: the lit HDR frame is the output; `display`: one output owner tone-maps it (Reinhard) and
   * encodes sRGB, then a UI overlay is composited over the display-referred frame. `display-multiply`
   * above is the mistake of multiplying that finished frame, UI included, by the visibility.
   */
  output: z.enum(['hdr', 'display']).default('hdr'),
  /**
   * Where occlusion comes from: `screen` GTAO (the production graph); `authored-map`, the seed's
   * first decision row: a static aoMap on every material and one forward scene render; or
   * `deferred-indirect`, its second row: one G-buffer pass, GTAO, and deferred lighting that applies
   * the visibility to its exposed indirect term.
   */
  occlusion: z.enum(['screen', 'authored-map', 'deferred-indirect']).default('screen'),
  /**
   * Transparent materials, which builtinAOContext() skips: `none` (they get no screen AO), or the
   * authored policy `screen-ao-node`: their own material aoNode samples the visibility with screenUV.
   */
  transparentPolicy: z.enum(['none', 'screen-ao-node']).default('none'),
  /** `once` (the seed's single tone-map/output owner) or the mistake of the pipeline transforming the displayed frame `twice`. */
  outputTransform: z.enum(['once', 'twice']).default('once'),
  /** ... visibility read through each mesh's uv() instead of screenUV, ... */
  aoSampling: z.enum(['screen-uv', 'mesh-uv']).default('screen-uv'),
  /** ... and denoise() embedded in builtinAOContext instead of materialised once with rtt(). */
  denoisePlacement: z.enum(['materialized', 'inline']).default('materialized'),
  /**
   * Physics scale: the scene is authored in metres and presented at sRender = 1 / metersPerWorldUnit
   * render units per metre (geometry, camera and clip planes scaled). `radius` and `thickness` are
   * metres converted to render units (`meters`, the seed's rule), or the mistake of applying them
   * as `scene` units unchanged.
   */
  metersPerWorldUnit: real(1e-3, 1e3).default(1),
  distanceUnits: z.enum(['meters', 'scene']).default('meters'),
  /** An origin rebase: scene content moved by this many render units along x and z; `compensated` moves the camera with it, `uncompensated` is the mistake that does not. */
  originOffset: real(-1e5, 1e5).default(0),
  rebase: z.enum(['compensated', 'uncompensated']).default('compensated'),
});

export const AuroraGraph = z.strictObject({
  kind: z.literal('aurora-slab'),
  steps: int(1, 1000),
  referenceSteps: z.array(int(1, 1000)).min(1).max(4),
  intensity: real(0, 10),
  timeSeconds: real(0, 1e4),
  fovDeg: real(10, 120),
  pitchDeg: real(-10, 89),
  /** Observer anchor height (seed: 10); the ray is advanced 10 units before intersection. 50..125 starts inside the slab. */
  observerHeight: real(-100, 1000).default(10),
  /** `step-length` (the seed) or `unweighted`, the known mistake that drops stepLength from accumulation. */
  accumulation: z.enum(['step-length', 'unweighted']).default('step-length'),
  /** `seed` 500 x 1000 footprint, or `widened` (x40), the known mistake that stuffs a horizon band. */
  footprint: z.enum(['seed', 'widened']).default('seed'),
});

/** The 32x16 upper-hemisphere equirect probe of the same emitting field (4 supersamples per texel). */
export const AuroraProbeGraph = z.strictObject({
  kind: z.literal('aurora-probe'),
  steps: int(1, 1000),
  intensity: real(0, 10),
  timeSeconds: real(0, 1e4),
  /** The probe is also read back with the frame clock this much later (field time held). */
  laterSeconds: real(0.001, 1e4),
  observerHeight: real(-100, 1000).default(10),
  /** `texel` (the seed: texel + sampleIndex*3.7) or `frame-time`, the known mistake that makes the probe pulse. */
  probeJitter: z.enum(['texel', 'frame-time']).default('texel'),
  footprint: z.enum(['seed', 'widened']).default('seed'),
});

/** Filmic HDR lens flare over a procedural HDR plate; the source placed by its 3D field angle. */
export const LensFlareGraph = z.strictObject({
  kind: z.literal('lens-flare'),
  /** Vertical FOV, the seed's permitted 26-105 degrees. */
  fovDeg: real(26, 105),
  /** Second FOV the isolated pupil is also rendered at, the source's field angle unchanged. */
  compareFovDeg: real(26, 105),
  /** Angle between the source direction and the camera forward; 0 is the optical axis, > 90 behind. */
  fieldAngleDeg: real(0, 180),
  /** Direction of the field offset around the axis, 0 = screen right, 90 = up. */
  rollDeg: real(-180, 180),
  cameraPitchDeg: real(-30, 60).default(6),
  /** Peak linear luminance of the plate's sun core (HDR; the extraction gate is 4-18). */
  sunLuminance: real(0, 20000),
  strength: real(0, 2),
  effectMix: int(0, 1).default(1),
  timeSeconds: real(0, 1e4).default(0),
  /** Resolution scale of the three localized bloom nodes (with the `bloom` feature); the seed's BloomNode default is 0.5. */
  bloomResolutionScale: real(0.125, 1).default(0.5),
  /** `last-finite` (the seed) or `normalize-zero`, the known mistake that normalises a zero optical-axis vector. */
  axisDirection: z.enum(['last-finite', 'normalize-zero']).default('last-finite'),
  /** `field-angle` (the seed's 3D field cosine) or `screen-radius`, the known mistake that deforms from screen radius. */
  deformation: z.enum(['field-angle', 'screen-radius']).default('field-angle'),
  /** `facing-and-frame` (the seed) or `frame-only`, the known mistake without the 0.015-0.12 facing fade. */
  visibility: z.enum(['facing-and-frame', 'frame-only']).default('facing-and-frame'),
});

const vec3Of = (min: number, max: number) => z.tuple([real(min, max), real(min, max), real(min, max)]);

/** Bounded volumetric fluid fire: the seed's 3D textures, fixed compute schedule and raymarch, sized by tier. */
export const FluidFireGraph = z.strictObject({
  kind: z.literal('fluid-fire'),
  /** `fire`: mesh-vertex emission under buoyancy; `translation`: a uniform velocity carrying a dye blob (advection check). */
  scenario: z.enum(['fire', 'translation']).default('fire'),
  /** World box in metres (seed: 7.6200376 x 5.9751163 x 3.7697034). */
  worldSize: vec3Of(0.1, 100).default([7.6200376, 5.9751163, 3.7697034]),
  /** Voxels along the longest world axis (seed full tier: physics 80, render 100). */
  physicsVoxels: int(4, 128),
  renderVoxels: int(4, 160),
  /** Side of the periodic curl-noise texture (seed: 64). */
  curlSize: int(4, 64).default(64),
  /** Accumulator steps run from a reset before each frame's raymarch. */
  steps: int(1, 120),
  /** Shader step (seed: 1/30 s x simulation speed 1.5 = 0.05 s). */
  stepSeconds: real(1e-4, 10).default(0.05),
  /** Alternating Jacobi iterations (seed: 4; an odd count projects with stale pressure). */
  jacobiIterations: int(1, 400).default(4),
  /** `world-size` (velocity / worldSize into UVW, the seed) or the known mistake `none`. */
  velocityConversion: z.enum(['world-size', 'none']).default('world-size'),
  translationVelocity: vec3Of(-20, 20).default([1, 0, 0.5]),
  collider: z.enum(['box', 'ellipsoid', 'none']).default('box'),
  /** Collider centre and half extents (the ellipsoid's radii), volume-local metres (origin at the box centre). */
  colliderCenter: vec3Of(-100, 100).default([1.2, 0.4, 0]),
  colliderHalfExtents: vec3Of(0.01, 100).default([0.5, 0.5, 0.5]),
  /** Emitter: an icosphere's vertices at this centre (volume-local metres) and radius. */
  emitterCenter: vec3Of(-100, 100).default([0, -2, 0]),
  emitterRadius: real(0.01, 10).default(0.6),
  /** Emitter multiplier (seed: 13 for the broad mesh). */
  emitMultiplier: real(0, 100).default(13),
  /** An opaque box in front of the fire: the raymarch must end at the scene depth it writes. */
  occluder: z.boolean().default(false),
  occluderCenter: vec3Of(-100, 100).default([0, -1.8, 2.3]),
  occluderHalfExtents: vec3Of(0.01, 100).default([0.7, 0.6, 0.3]),
  /** Raymarch steps (seed: 22) and volume pass scale (seed: 0.75). */
  raymarchSteps: int(1, 512).default(22),
  volumeScale: real(0.25, 1).default(0.75),
});

/** The preallocated instanced spark pool: seeded bursts, analytic age, dense-swap removal. */
export const SparkPoolGraph = z.strictObject({
  kind: z.literal('spark-pool'),
  /** Preallocated instances (the seed's full tier: 12000). */
  capacity: int(1, 20000),
  bursts: int(1, 200),
  burstSize: int(1, 20000),
  burstIntervalSeconds: real(0.01, 10),
  /** `sparks`: additive HDR points; `debris`: opaque pieces that dissolve per instance over their life, removed at its end. */
  particles: z.enum(['sparks', 'debris']).default('sparks'),
  /** `dense` swap (matrix, every attribute slice, entity map), or the known mistake `count-only` (only mesh.count). */
  swap: z.enum(['dense', 'count-only']).default('dense'),
  /** `seeded` per-entity generators from the manifest seed, or the known mistake `math-random`. */
  random: z.enum(['seeded', 'math-random']).default('seeded'),
  /** HDR multipliers of the seed's hierarchy (spark core > projectile > laser > ordinary surface). */
  sparkMultiplier: real(0, 1000).default(80),
  projectileMultiplier: real(0, 1000).default(30),
  laserMultiplier: real(0, 1000).default(10),
});

/** Additive holographic rim shells: a two-shape handover, a far band probe and a squashed rim instance. */
export const HologramGraph = z.strictObject({
  kind: z.literal('hologram'),
  /** Absolute elapsed time: the cycle index and sweep progress are read from it. */
  timeSeconds: real(0, 1e4),
  cameraDistance: real(2, 5000).default(5),
  /** Camera elevation about the live sweep line (0: the eye on the line's plane). */
  cameraElevationDeg: real(-85, 85).default(0),
  /** Distance of the far shell whose scanlines must fade to the band mean. */
  farDistance: real(10, 1e5).default(150),
  /** Non-uniform scale of the rim-check instance. */
  rimScaleX: real(0.001, 10).default(1.6),
  rimScaleY: real(0.001, 10).default(0.6),
  rimScaleZ: real(0.001, 10).default(1),
  glitch: z.boolean().default(true),
  /** `band-mean` (the seed: 0.25 for pow(fract(x), 3)) or `zero`, the known mistake that dims with distance. */
  scanlineFade: z.enum(['band-mean', 'zero']).default('band-mean'),
  /** `shared` union range (the seed) or `per-shape`, the known mistake that makes the sweep line jump. */
  sweepRange: z.enum(['shared', 'per-shape']).default('shared'),
  /** `inverse-transpose` normal matrix (the seed) or `model-basis`, the known mistake on squashed instances. */
  rimNormal: z.enum(['inverse-transpose', 'model-basis']).default('inverse-transpose'),
});

export const Graph = z.discriminatedUnion('kind', [MaterialPlateGraph, MaterialProbeGraph, MaterialColorGraph, MaterialLedgerGraph, MaterialInstancesGraph, MaterialTerrainGraph, MaterialAtlasGraph, GtaoGraph, AuroraGraph, AuroraProbeGraph, LensFlareGraph, HologramGraph, SparkPoolGraph, FluidFireGraph]);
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
export const FramePolicyInput = z.union([ExplicitFramePolicy, z.strictObject({ mode: z.enum(['quick', 'standard', 'exhaustive']), frames: FrameMode.optional() })]);
export type FramePolicyInput = z.infer<typeof FramePolicyInput>;

/** The policy a run samples under: every number set, the frame mode chosen, and where the numbers came from (`mode`). */
export type ResolvedFramePolicy = Omit<ExplicitFramePolicy, 'frames'> & { mode: keyof typeof FRAME_POLICY_PRESETS | 'explicit'; frames: FrameMode };

export function resolveFramePolicy(p: FramePolicyInput): ResolvedFramePolicy {
  return 'mode' in p ? { ...FRAME_POLICY_PRESETS[p.mode], mode: p.mode, frames: p.frames ?? 'pipelined' } : { ...p, mode: 'explicit', frames: p.frames ?? 'pipelined' };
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
  .refine((c) => !c.reference || ![c.baseline.name, c.candidate.name].includes(c.reference.arm.name), { message: 'arms need distinct names', path: ['reference', 'arm', 'name'] })
  .refine((c) => !c.reference || c.reference.metric !== c.metric, { message: 'the reference needs a metric of its own', path: ['reference', 'metric'] });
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
  parameters: z.record(z.string().regex(/^(features\.)?[a-zA-Z][a-zA-Z0-9-]*$/), z.array(ParamValue).min(1).max(SWEEP_LIMITS.maxValuesPerParameter)),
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
  resolution: z.union([z.strictObject({ width: int(1, MANIFEST_LIMITS.maxDimension), height: int(1, MANIFEST_LIMITS.maxDimension) }), z.literal('transpose')]).optional(),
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
  });

export const WorkloadManifest = ManifestShape.superRefine((m, ctx) => {
    const { width, height, dpr } = m.resolution;
    const device = Math.round(width * dpr) * Math.round(height * dpr);
    if (device > MANIFEST_LIMITS.maxDevicePixels) {
      ctx.addIssue({ code: 'custom', path: ['resolution'], message: `device pixels ${device} exceed the budget ${MANIFEST_LIMITS.maxDevicePixels}` });
    }
    if (Math.max(Math.round(width * dpr), Math.round(height * dpr)) > MANIFEST_LIMITS.maxDimension) {
      ctx.addIssue({ code: 'custom', path: ['resolution', 'dpr'], message: `width or height times dpr exceeds ${MANIFEST_LIMITS.maxDimension}` });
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
    const expectedSkill = SKILL_OF_GRAPH[m.graph.kind];
    if (m.skill !== expectedSkill) {
      ctx.addIssue({ code: 'custom', path: ['skill'], message: `graph ${m.graph.kind} belongs to ${expectedSkill}` });
    }
  });
export type WorkloadManifest = z.infer<typeof WorkloadManifest>;

export const SKILL_OF_GRAPH: Record<GraphKind, Skill> = {
  'material-plate': 'threejs-procedural-materials',
  'material-probe': 'threejs-procedural-materials',
  'material-color': 'threejs-procedural-materials',
  'material-ledger': 'threejs-procedural-materials',
  'material-instances': 'threejs-procedural-materials',
  'material-terrain': 'threejs-procedural-materials',
  'material-atlas': 'threejs-procedural-materials',
  gtao: 'threejs-ambient-contact-shading',
  'aurora-slab': 'threejs-procedural-vfx',
  'aurora-probe': 'threejs-procedural-vfx',
  'lens-flare': 'threejs-procedural-vfx',
  hologram: 'threejs-procedural-vfx',
  'spark-pool': 'threejs-procedural-vfx',
  'fluid-fire': 'threejs-procedural-vfx',
};

/** Device-pixel size of the render targets a manifest asks for. */
export function devicePixelSize(m: WorkloadManifest): { width: number; height: number } {
  return { width: Math.round(m.resolution.width * m.resolution.dpr), height: Math.round(m.resolution.height * m.resolution.dpr) };
}

/** Apply parameter overrides to a graph; `features.<name>` keys toggle features instead. */
export function applyOverrides(graph: Graph, features: Feature[], params: Record<string, string | number | boolean>): { graph: unknown; features: Feature[] } {
  const g: Record<string, unknown> = { ...graph };
  let f = [...features];
  for (const [key, value] of Object.entries(params)) {
    if (key.startsWith('features.')) {
      const name = key.slice('features.'.length) as Feature;
      f = f.filter((x) => x !== name);
      if (value === true) f.push(name);
    } else g[key] = value;
  }
  return { graph: g, features: f };
}

/** Every combination of a sweep's parameter values, in a stable order. */
export function sweepGrid(parameters: Record<string, (string | number | boolean)[]>): Record<string, string | number | boolean>[] {
  return Object.entries(parameters).reduce<Record<string, string | number | boolean>[]>((acc, [key, values]) => acc.flatMap((combo) => values.map((v) => ({ ...combo, [key]: v }))), [{}]);
}

function checkOverrides(m: z.infer<typeof ManifestShape>, ctx: z.RefinementCtx): void {
  const check = (params: Record<string, string | number | boolean>, path: (string | number)[]) => {
    for (const key of Object.keys(params)) {
      if (key.startsWith('features.')) {
        if (!Feature.safeParse(key.slice('features.'.length)).success) ctx.addIssue({ code: 'custom', path: [...path, key], message: `unknown feature ${key.slice(9)}` });
        else if (typeof params[key] !== 'boolean') ctx.addIssue({ code: 'custom', path: [...path, key], message: 'a feature toggle takes true or false' });
      } else if (key === 'kind' || !(key in GRAPH_SHAPES[m.graph.kind])) {
        ctx.addIssue({ code: 'custom', path: [...path, key], message: `${m.graph.kind} graphs have no parameter ${key}` });
      }
    }
    const merged = Graph.safeParse(applyOverrides(m.graph, m.features, params).graph);
    if (!merged.success) for (const issue of merged.error.issues) ctx.addIssue({ code: 'custom', path: [...path, ...issue.path.map(String)], message: issue.message });
  };
  if (m.comparison) for (const side of ['baseline', 'candidate'] as const) check(m.comparison[side].params ?? {}, ['comparison', side, 'params']);
  if (m.comparison?.reference) check(m.comparison.reference.arm.params ?? {}, ['comparison', 'reference', 'arm', 'params']);
  if (m.sweep) {
    check(m.sweep.baseline.params ?? {}, ['sweep', 'baseline', 'params']);
    const size = Object.values(m.sweep.parameters).reduce((n, values) => n * values.length, 1);
    if (size > SWEEP_LIMITS.maxVariants) ctx.addIssue({ code: 'custom', path: ['sweep', 'parameters'], message: `the sweep expands to ${size} variants, more than ${SWEEP_LIMITS.maxVariants}` });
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

const GRAPH_SHAPES = { 'material-plate': MaterialPlateGraph.shape, 'material-probe': MaterialProbeGraph.shape, 'material-color': MaterialColorGraph.shape, 'material-ledger': MaterialLedgerGraph.shape, 'material-instances': MaterialInstancesGraph.shape, 'material-terrain': MaterialTerrainGraph.shape, 'material-atlas': MaterialAtlasGraph.shape, gtao: GtaoGraph.shape, 'aurora-slab': AuroraGraph.shape, 'aurora-probe': AuroraProbeGraph.shape, 'lens-flare': LensFlareGraph.shape, hologram: HologramGraph.shape, 'spark-pool': SparkPoolGraph.shape, 'fluid-fire': FluidFireGraph.shape } as const;
