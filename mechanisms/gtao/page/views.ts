import { vec3, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { nextFrame, nodeFrameOf } from '../../shared/page/node-frame.js';
import { floatTarget, hdrTarget } from '../../shared/page/targets.js';
import type { ReadbackView } from '../../shared/page/types.js';
import { type AoScene, geometryMaterials } from './scenes.js';

export type OwnedView = ReadbackView & { dispose(): void };

/**
 * An arm's own draw, which knows whether the node frame is still the one it drew last. three's
 * animation loop also starts a frame on every animation tick, so a view shares the arm's frame
 * only when drawn in the same task as the arm's draw.
 */
export interface ArmFrame {
  draw(): void;
  /** True while no other draw has started a frame since: the arm's FRAME passes hold what that draw computed. */
  current(): boolean;
}

/** One frame of `pipeline` into `target`, as a new node frame: the arm's own draw. */
export function armFrame(renderer: THREE.WebGPURenderer, target: THREE.RenderTarget, pipeline: THREE.RenderPipeline): ArmFrame {
  const frame = pipelineDraw(renderer, target, pipeline);
  let drawnIn = Number.NaN;
  return {
    draw() {
      frame();
      drawnIn = nodeFrameOf(renderer).frameId;
    },
    current: () => nodeFrameOf(renderer).frameId === drawnIn,
  };
}

/**
 * `pipeline` into `target` in the arm's frame: drawn right after the arm's draw, its FRAME passes
 * (prepass, GTAO, lit pass) are not run again but read as that draw left them, so the view shows
 * exactly the frame it is read beside for the cost of its own fullscreen pass. Drawn at any other
 * time it starts a frame of its own and computes every pass.
 */
export function sameFrameDraw(
  renderer: THREE.WebGPURenderer,
  arm: ArmFrame,
  target: THREE.RenderTarget,
  pipeline: THREE.RenderPipeline,
): () => void {
  return () => {
    if (!arm.current()) nextFrame(renderer);
    renderer.setRenderTarget(target);
    pipeline.render();
  };
}

/** A fullscreen pipeline writing `node` to every channel but alpha, untransformed. */
function scalarPipeline(renderer: THREE.WebGPURenderer, node: THREE.Node<'float'>): THREE.RenderPipeline {
  const pipeline = new THREE.RenderPipeline(renderer);
  pipeline.outputColorTransform = false;
  pipeline.outputNode = vec4(vec3(node), 1);
  return pipeline;
}

/**
 * A scalar node copied into a float16 target by a fullscreen pass: the AO visibility becomes a
 * readback without leaving its R8 home. The pass samples the same nodes the materials do, so
 * drawing it re-runs the AO chain in a frame of its own, with `around` changing the scene for it.
 */
export function scalarView(
  renderer: THREE.WebGPURenderer,
  name: string,
  role: string,
  node: THREE.Node<'float'>,
  width: number,
  height: number,
  around: (draw: () => void) => void,
): OwnedView {
  const pipeline = scalarPipeline(renderer, node);
  const view = imageView(renderer, name, role, pipeline, width, height, around);
  return {
    ...view,
    dispose() {
      pipeline.dispose();
      view.dispose();
    },
  };
}

/**
 * A scalar node of the arm's frame (see sameFrameDraw) copied into a target of its own: float16 for
 * what the AO chain stores in 8 bits, float32 for a diagnostic readback at full precision.
 */
export function sameFrameScalarView(
  renderer: THREE.WebGPURenderer,
  arm: ArmFrame,
  name: string,
  role: string,
  node: THREE.Node<'float'>,
  width: number,
  height: number,
  texelType: 'float16' | 'float32' = 'float16',
): OwnedView {
  const target = texelType === 'float16' ? hdrTarget(width, height, name) : floatTarget(width, height, name);
  return sameFrameView(renderer, arm, name, role, scalarPipeline(renderer, node), target, texelType);
}

/** `pipeline`'s image of the arm's frame in `target`; the view owns both. */
export function sameFrameView(
  renderer: THREE.WebGPURenderer,
  arm: ArmFrame,
  name: string,
  role: string,
  pipeline: THREE.RenderPipeline,
  target: THREE.RenderTarget,
  texelType: 'float16' | 'float32',
): OwnedView {
  return {
    name,
    role,
    target,
    texelType,
    sameFrame: true,
    draw: sameFrameDraw(renderer, arm, target, pipeline),
    dispose() {
      pipeline.dispose();
      target.dispose();
    },
  };
}

/** One frame of `pipeline` into `target`, as a new node frame. */
export function pipelineDraw(renderer: THREE.WebGPURenderer, target: THREE.RenderTarget, pipeline: THREE.RenderPipeline): () => void {
  return () => {
    nextFrame(renderer);
    renderer.setRenderTarget(target);
    pipeline.render();
  };
}

/** The final image drawn by `draw` into its own target, with `around` changing the scene for it. */
export function imageView(
  renderer: THREE.WebGPURenderer,
  name: string,
  role: string,
  pipeline: THREE.RenderPipeline,
  width: number,
  height: number,
  around: (draw: () => void) => void,
): OwnedView {
  const target = hdrTarget(width, height, name);
  return {
    name,
    role,
    target,
    texelType: 'float16',
    draw: () => around(pipelineDraw(renderer, target, pipeline)),
    dispose: () => target.dispose(),
  };
}

/**
 * The scene drawn into `target` with every mesh's material replaced by `materialOf(mesh)`, no
 * background and the clear colour `clearHex`/`clearAlpha`; materials, background and clear restored.
 */
export function drawWithMaterials(
  renderer: THREE.WebGPURenderer,
  s: AoScene,
  target: THREE.RenderTarget,
  materialOf: (mesh: THREE.Mesh) => THREE.Material,
  clearHex: number,
  clearAlpha: number,
): void {
  const clear = new THREE.Color();
  const saved = s.meshes.map(({ mesh }) => mesh.material);
  const background = s.scene.background;
  renderer.getClearColor(clear);
  const alpha = renderer.getClearAlpha();
  s.meshes.forEach(({ mesh }) => (mesh.material = materialOf(mesh)));
  s.scene.background = null;
  renderer.setClearColor(clearHex, clearAlpha);
  nextFrame(renderer);
  renderer.setRenderTarget(target);
  renderer.render(s.scene, s.camera);
  s.meshes.forEach(({ mesh }, i) => (mesh.material = saved[i]!));
  s.scene.background = background;
  renderer.setClearColor(clear, alpha);
}

/** Region, occluder distance and world x/z per pixel (see schemas/gtao-probe.ts), sky cleared to 0. */
export function geometryView(renderer: THREE.WebGPURenderer, s: AoScene, width: number, height: number): OwnedView {
  const target = hdrTarget(width, height, 'geometry');
  const materials = geometryMaterials(s);
  return {
    name: 'geometry',
    role: 'probe-geometry',
    target,
    texelType: 'float16',
    draw: () => drawWithMaterials(renderer, s, target, (mesh) => materials.get(mesh)!, 0x000000, 0),
    dispose() {
      target.dispose();
      materials.forEach((m) => m.dispose());
    },
  };
}
