import type * as THREE from 'three/webgpu';

/** One compute dispatch as the GPU received it: the node three dispatched and its workgroup counts. */
export interface Dispatch {
  node: unknown;
  groups: [number, number, number];
}

interface RenderObjectLike {
  object: unknown;
  getNodeBuilderState(): { fragmentShader: string | null };
}
interface Internals {
  backend: { compute(group: unknown, node: unknown, ...rest: unknown[]): void };
  _nodes: { getForCompute(node: unknown): { computeShader: string } };
  _pipelines: { getForRender(renderObject: RenderObjectLike, ...rest: unknown[]): unknown };
}

/**
 * Run `draw` and return the fragment WGSL of the render object three drew `object` with during it
 * (null when it drew none): read from the render object the pipeline was requested for.
 */
export function fragmentWgslOfDraw(renderer: THREE.WebGPURenderer, object: unknown, draw: () => void): string | null {
  const pipelines = (renderer as unknown as Internals)._pipelines;
  const original = pipelines.getForRender;
  let wgsl: string | null = null;
  pipelines.getForRender = function (renderObject, ...rest) {
    const pipeline = original.call(this, renderObject, ...rest);
    if (renderObject.object === object) wgsl = renderObject.getNodeBuilderState().fragmentShader;
    return pipeline;
  };
  try {
    draw();
  } finally {
    pipelines.getForRender = original;
  }
  return wgsl;
}

/**
 * Run `work` and return every compute dispatch it issued, in order: the node three's backend was
 * dispatching when GPUComputePassEncoder.dispatchWorkgroups was called, and the counts it was given.
 */
export function recordDispatches(renderer: THREE.WebGPURenderer, work: () => void): Dispatch[] {
  const backend = (renderer as unknown as Internals).backend;
  const encoder = GPUComputePassEncoder.prototype;
  const dispatch = encoder.dispatchWorkgroups;
  const compute = backend.compute;
  const out: Dispatch[] = [];
  let current: unknown = null;
  backend.compute = function (group, node, ...rest) {
    current = node;
    return compute.call(this, group, node, ...rest);
  };
  encoder.dispatchWorkgroups = function (x: number, y?: number, z?: number) {
    out.push({ node: current, groups: [x, y ?? 1, z ?? 1] });
    return dispatch.call(this, x, y, z);
  };
  try {
    work();
  } finally {
    backend.compute = compute;
    encoder.dispatchWorkgroups = dispatch;
  }
  return out;
}

/** The WGSL three generated for a compute node. */
export const computeWgsl = (renderer: THREE.WebGPURenderer, node: unknown): string =>
  (renderer as unknown as Internals)._nodes.getForCompute(node).computeShader;

/** `@workgroup_size(x, y, z)` of a compute shader; zeros when absent. */
export function workgroupSize(wgsl: string): [number, number, number] {
  const m = /@workgroup_size\(\s*(\d+)\s*(?:,\s*(\d+)\s*)?(?:,\s*(\d+)\s*)?\)/.exec(wgsl);
  return m ? [Number(m[1]), Number(m[2] ?? 1), Number(m[3] ?? 1)] : [0, 0, 0];
}

/**
 * The grid a kernel rejects global IDs outside of: the bounds `globalId.<axis> < N` compared before
 * the shader's first texture access in its entry point; 0 for an axis with no such bound.
 */
export function guardBounds(wgsl: string): [number, number, number] {
  const main = wgsl.slice(Math.max(0, wgsl.indexOf('@compute')));
  const firstTexture = main.search(/texture(Load|Store|Sample\w*)\s*\(/);
  const before = firstTexture < 0 ? main : main.slice(0, firstTexture);
  const bound = (axis: string) => {
    const m = new RegExp(`globalId\\.${axis}\\s*\\)?\\s*<\\s*(?:[iu]32\\()?\\s*(\\d+)`).exec(before);
    return m ? Number(m[1]) : 0;
  };
  return [bound('x'), bound('y'), bound('z')];
}

/** The bounds of the loops in `wgsl` that count a variable up from 0 to a constant (three's `Loop(n)`). */
export function constantLoopBounds(wgsl: string): number[] {
  return [...wgsl.matchAll(/for\s*\(\s*var\s+(\w+)\s*:\s*[iu]32\s*=\s*0[iu]?\s*;\s*\1\s*<\s*(\d+)[iu]?\s*;/g)].map((m) => Number(m[2]));
}
