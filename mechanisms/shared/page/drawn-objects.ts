import type * as THREE from 'three/webgpu';

/** The GPU pipeline state three handed to device.createRenderPipeline for a drawn object. */
export interface PipelineState {
  cullMode: string;
  frontFace: string;
  depthWriteEnabled: boolean;
  depthCompare: string;
  depthBias: number;
  depthBiasSlopeScale: number;
  blend: GPUBlendState | null;
}

/** One object the renderer drew: the render object's own mesh, and its pipeline's descriptor. */
export interface DrawnObject {
  object: THREE.Object3D;
  pipeline: PipelineState | null;
}

const descriptors = new WeakMap<GPURenderPipeline, PipelineState>();
const hooked = new WeakSet<GPUDevice>();

const stateOf = (d: GPURenderPipelineDescriptor): PipelineState => {
  const blend = (d.fragment?.targets as (GPUColorTargetState | null)[] | undefined)?.[0]?.blend;
  return {
    cullMode: d.primitive?.cullMode ?? 'none',
    frontFace: d.primitive?.frontFace ?? 'ccw',
    depthWriteEnabled: d.depthStencil?.depthWriteEnabled === true,
    depthCompare: d.depthStencil?.depthCompare ?? 'always',
    depthBias: d.depthStencil?.depthBias ?? 0,
    depthBiasSlopeScale: d.depthStencil?.depthBiasSlopeScale ?? 0,
    blend: blend ? { color: { ...blend.color }, alpha: { ...blend.alpha } } : null,
  };
};

/**
 * Record the descriptor of every render pipeline the device creates from now on. three reuses the
 * descriptor object between pipelines, so its state is copied when the pipeline is created; a
 * pipeline of a shader this page has not compiled before is always created after the hook.
 */
function hookDevice(device: GPUDevice): void {
  if (hooked.has(device)) return;
  hooked.add(device);
  const create = device.createRenderPipeline.bind(device);
  device.createRenderPipeline = (d) => {
    const p = create(d);
    descriptors.set(p, stateOf(d));
    return p;
  };
  const createAsync = device.createRenderPipelineAsync.bind(device);
  device.createRenderPipelineAsync = async (d) => {
    const state = stateOf(d);
    const p = await createAsync(d);
    descriptors.set(p, state);
    return p;
  };
}

type GetForRender = (renderObject: { object: THREE.Object3D; pipeline: unknown }, promises?: unknown) => unknown;
interface Internals {
  _pipelines: { getForRender: GetForRender };
  backend: { device: GPUDevice; get(o: unknown): { pipeline?: GPURenderPipeline } };
}

/** Call before anything of a builder is drawn, so the pipelines its draws create are recorded. */
export function watchPipelines(renderer: THREE.WebGPURenderer): void {
  hookDevice((renderer as unknown as Internals).backend.device);
}

/**
 * Run `draw` and return every object the renderer drew during it, as three's render objects name
 * them, each with the state of the GPU pipeline it was drawn with (null when the pipeline predates
 * watchPipelines()).
 */
export function recordDraws(renderer: THREE.WebGPURenderer, draw: () => void): DrawnObject[] {
  const r = renderer as unknown as Internals;
  const pipelines = r._pipelines;
  const original = pipelines.getForRender;
  const drawn: DrawnObject[] = [];
  pipelines.getForRender = function (renderObject, promises) {
    const pipeline = original.call(this, renderObject, promises);
    const gpu = r.backend.get(pipeline).pipeline;
    drawn.push({ object: renderObject.object, pipeline: gpu ? (descriptors.get(gpu) ?? null) : null });
    return pipeline;
  };
  try {
    draw();
  } finally {
    pipelines.getForRender = original;
  }
  return drawn;
}

/** The pipeline state as numeric facts under `prefix` (1/0 for flags). */
export function pipelineFacts(prefix: string, p: PipelineState, facts: Record<string, number>): void {
  const c = p.blend?.color;
  facts[`${prefix}.pipeline-recorded`] = 1;
  // Which faces of the mesh this pipeline rasterises: three draws a transparent double-sided
  // material as a back-face pass then a front-face pass (frontFace flipped for the first).
  facts[`${prefix}.draws-front-faces`] =
    p.cullMode === 'none' || (p.cullMode === 'back' && p.frontFace === 'ccw') || (p.cullMode === 'front' && p.frontFace === 'cw') ? 1 : 0;
  facts[`${prefix}.draws-back-faces`] =
    p.cullMode === 'none' || (p.cullMode === 'back' && p.frontFace === 'cw') || (p.cullMode === 'front' && p.frontFace === 'ccw') ? 1 : 0;
  facts[`${prefix}.depth-write`] = p.depthWriteEnabled ? 1 : 0;
  facts[`${prefix}.depth-test`] = p.depthCompare === 'always' ? 0 : 1;
  facts[`${prefix}.depth-bias`] = p.depthBias;
  facts[`${prefix}.depth-bias-slope`] = p.depthBiasSlopeScale;
  facts[`${prefix}.blended`] = c ? 1 : 0;
  // Additive: the destination kept whole and the source added (three's AdditiveBlending: src-alpha or one, one, add).
  facts[`${prefix}.blend-additive`] =
    c && c.dstFactor === 'one' && (c.srcFactor === 'src-alpha' || c.srcFactor === 'one') && (c.operation ?? 'add') === 'add' ? 1 : 0;
}

/**
 * `draw`, whose first call also records the pipeline state of every render object it draws as
 * `<prefix>.passes` and `<prefix>.pass-<k>.*` facts.
 */
export function recordingPipelinesOnFirstDraw(
  renderer: THREE.WebGPURenderer,
  draw: () => void,
  prefix: string,
  facts: Record<string, number>,
): () => void {
  let recorded = false;
  return () => {
    if (recorded) return draw();
    recorded = true;
    const drawn = recordDraws(renderer, draw);
    facts[`${prefix}.passes`] = drawn.length;
    drawn.forEach((d, k) => d.pipeline && pipelineFacts(`${prefix}.pass-${k}`, d.pipeline, facts));
  };
}
