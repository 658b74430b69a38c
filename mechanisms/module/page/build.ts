import { FloatType, HalfFloatType, type RenderTarget, UnsignedByteType, type WebGPURenderer } from 'three/webgpu';
import type { ArmRole } from '../../../schemas/arm-plan.js';
import type { Feature } from '../../../schemas/manifest.js';
import type { TexelType } from '../../../schemas/page-protocol.js';
import { mulberry32 } from '../../../server/stats/statistics.js';
import { drawCovered } from '../../shared/page/material-views.js';
import { describeTarget, hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmOf, BuiltArm, PassDescription } from '../../shared/page/types.js';
import { derivativeSites, wgslLedger } from '../../shared/wgsl-ledger.js';

/**
 * A user's graph: the default export of a module the service bundled (three resolved to this page's
 * own copy), called with the context the shipped builders work from. It returns what a shipped
 * builder returns; the page adds the counts read from the WGSL three generated for it.
 */

export interface ModuleContext {
  renderer: WebGPURenderer;
  /** The arm: its name and role in the plan, device-pixel size, declared features, parameters and seed. */
  arm: {
    name: string;
    role: ArmRole;
    width: number;
    height: number;
    features: readonly Feature[];
    params: Readonly<Record<string, number | string | boolean>>;
    seed: number;
  };
  /** A seeded generator of uniform numbers in [0, 1) (mulberry32 of the manifest seed): never Math.random. */
  random: () => number;
  /** A half-float HDR render target of the arm's size: the colour rule's target for views. */
  hdrTarget(name: string, width?: number, height?: number): RenderTarget;
  /** Render `draw` into `target`, cleared to transparent black. */
  renderTo(target: RenderTarget, draw: () => void): void;
  /** A scene pass for the pipeline ledger, its attachments described from the target itself. */
  scenePass(name: string, target: RenderTarget): PassDescription;
  /** Every attachment of `target`, each with the features that need it (by texture name; `depth` for the depth texture). */
  describeTarget: typeof describeTarget;
}

export interface ModuleView {
  name: string;
  /** `final-…` roles get a PNG preview in the bundle (default `final-linear`). */
  role?: string;
  /** A half-float, float or 8-bit RGBA target: read back as its texture type says. */
  target: RenderTarget;
  draw(): void;
}

const TEXEL_TYPES = new Map<number, TexelType>([
  [HalfFloatType, 'float16'],
  [FloatType, 'float32'],
  [UnsignedByteType, 'uint8'],
]);

/** How a view's target reads back, from its own texture type (the module cannot say otherwise). */
function texelTypeOf(view: ModuleView): TexelType {
  const type = TEXEL_TYPES.get(view.target.texture.type);
  if (!type)
    throw new Error(`view ${view.name}: its target's texture type ${view.target.texture.type} is not half float, float or unsigned byte`);
  return type;
}

export interface ModuleArm {
  /** One frame: the unit every timing sample covers. */
  draw(): void;
  /** The views read back for evidence (named `<arm>.<view>` in metrics). */
  views: ModuleView[];
  passes?: PassDescription[] | (() => PassDescription[]);
  /** Numbers read from the objects built (`facts.<arm>.<key>` metrics). */
  facts?: Record<string, number>;
  dispose?(): void;
}

export type ModuleBuilder = (context: ModuleContext) => ModuleArm;

let loaded: { url: string; build: ModuleBuilder } | null = null;

/** A module's own error, with the frames of its bundle (which Node maps back to its sources). */
export function moduleError(err: unknown, url: string): Error {
  const e = err instanceof Error ? err : new Error(String(err));
  const frames = (e.stack ?? '')
    .split('\n')
    .filter((line) => line.includes(url))
    .map((line) => line.trim());
  return new Error(`${e.name}: ${e.message}${frames.length ? ` (${frames.join('; ')})` : ''}`);
}

/** Import the bundled module once per page; its default export builds every arm of the job. */
export async function loadModule(url: string): Promise<null> {
  let mod: { default?: unknown };
  try {
    mod = (await import(/* @vite-ignore */ url)) as { default?: unknown };
  } catch (err) {
    throw moduleError(err, url);
  }
  if (typeof mod.default !== 'function') throw new Error('the module has no default export function (context) => arm');
  loaded = { url, build: mod.default as ModuleBuilder };
  return null;
}

interface Stage {
  name: string;
  code: string;
}
type GetForRender = (renderObject: unknown, promises?: unknown) => { fragmentProgram?: Stage } | undefined;

/** Run `draw` with every fragment stage three asks its pipeline cache for recorded into `stages`. */
function recordingStages(renderer: WebGPURenderer, stages: Map<string, Stage>, draw: () => void): void {
  const pipelines = (renderer as unknown as { _pipelines: { getForRender: GetForRender } })._pipelines;
  const original = pipelines.getForRender;
  pipelines.getForRender = function (...args) {
    const pipeline = original.apply(this, args);
    const f = pipeline?.fragmentProgram;
    if (f) stages.set(f.code, f);
    return pipeline;
  };
  try {
    draw();
  } finally {
    pipelines.getForRender = original;
  }
}

/** The generated WGSL's counts over every distinct fragment stage the arm and its views drew. */
function wgslFacts(stages: Map<string, Stage>, facts: Record<string, number>): void {
  let sampleOps = 0;
  let derivatives = 0;
  let inControlFlow = 0;
  for (const { code } of stages.values()) {
    sampleOps += wgslLedger(code).sampleOps;
    const d = derivativeSites(code);
    derivatives += d.total;
    inControlFlow += d.inControlFlow;
  }
  facts['wgsl.fragment-stages'] = stages.size;
  facts['wgsl.sample-ops'] = sampleOps;
  facts['wgsl.derivative-ops'] = derivatives;
  facts['wgsl.derivative-ops-in-control-flow'] = inControlFlow;
}

export function buildModule(renderer: WebGPURenderer, arm: ArmOf<'module'>): BuiltArm {
  if (!loaded) throw new Error('no module loaded: loadModule must run before build');
  const { url, build } = loaded;
  const guarded =
    <A extends unknown[], R>(f: (...a: A) => R) =>
    (...a: A): R => {
      try {
        return f(...a);
      } catch (err) {
        throw moduleError(err, url);
      }
    };
  const context: ModuleContext = {
    renderer,
    arm: {
      name: arm.name,
      role: arm.role,
      width: arm.width,
      height: arm.height,
      features: arm.features,
      params: arm.graph.params,
      seed: arm.seed,
    },
    random: mulberry32(arm.seed),
    hdrTarget: (name, width = arm.width, height = arm.height) => hdrTarget(width, height, name),
    renderTo: (target, draw) => drawCovered(renderer, target, draw),
    scenePass,
    describeTarget,
  };
  const built = guarded(build)(context);
  if (!built || typeof built.draw !== 'function' || !Array.isArray(built.views))
    throw new Error('the module returned no arm: expected { draw(), views: [...] }');
  if (built.views.length === 0) throw new Error('the module returned no views: at least one view is read back');
  const facts: Record<string, number> = {};
  for (const [k, v] of Object.entries(built.facts ?? {})) if (typeof v === 'number') facts[k] = v;
  // Fragment stages are recorded on each draw's first call, which the build's compile draw makes.
  const stages = new Map<string, Stage>();
  const drawn = new Set<string>();
  const firstRecorded = (key: string, draw: () => void) =>
    guarded(() => {
      if (drawn.has(key)) return draw();
      drawn.add(key);
      recordingStages(renderer, stages, draw);
      wgslFacts(stages, facts);
    });
  const passes = built.passes;
  return {
    draw: firstRecorded('draw', () => built.draw()),
    views: built.views.map((v) => ({
      name: v.name,
      role: v.role ?? 'final-linear',
      target: v.target,
      texelType: texelTypeOf(v),
      draw: firstRecorded(`view:${v.name}`, () => v.draw()),
    })),
    passes: guarded(() => (typeof passes === 'function' ? passes() : (passes ?? []))),
    nodeCounts: () => ({}),
    facts,
    dispose: guarded(() => built.dispose?.()),
  };
}
