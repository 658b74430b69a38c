import { float, mrt, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { BUILT_FACTS } from '../facts.js';
import { hdrTarget } from './targets.js';
import type { ReadbackView } from './types.js';

/** Helpers shared by the material builders: coverage-aware draws and channel views of the lit material. */

/** Draw with a transparent clear, so alpha = 1 marks covered pixels; the renderer's clear state is restored. */
export function drawCovered(renderer: THREE.WebGPURenderer, target: THREE.RenderTarget, draw: () => void): void {
  const colour = renderer.getClearColor(new THREE.Color());
  const alpha = renderer.getClearAlpha();
  renderer.setClearColor(0x000000, 0);
  renderer.setRenderTarget(target);
  try {
    draw();
  } finally {
    renderer.setClearColor(colour, alpha);
  }
}

/** Draw with basic shadow maps on (receivers shaded by their casters); the renderer's shadow state is restored. */
export function drawWithShadows(renderer: THREE.WebGPURenderer, draw: () => void): void {
  const { enabled, type } = renderer.shadowMap;
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.BasicShadowMap;
  try {
    draw();
  } finally {
    renderer.shadowMap.enabled = enabled;
    renderer.shadowMap.type = type;
  }
}

/** A view drawn by rendering `scene` with `camera` into its own half-float target, background alpha 0. */
export function sceneView(
  renderer: THREE.WebGPURenderer,
  name: string,
  role: string,
  scene: THREE.Scene,
  camera: THREE.Camera,
  width: number,
  height: number,
): ReadbackView {
  const target = hdrTarget(width, height, name);
  return { name, role, target, texelType: 'float16', draw: () => drawCovered(renderer, target, () => renderer.render(scene, camera)) };
}

/** One channel of the lit material to read back: `value` is evaluated inside that material's fragment. */
export interface ChannelSpec {
  name: string;
  role: string;
  value: THREE.Node<'vec4'>;
}

/**
 * WebGPU's default limit of colour attachment bytes per sample (32) over the 8 bytes of an
 * rgba16float texel: the most channel views one render can write.
 */
const CHANNELS_PER_RENDER = 4;

/** A full-frame quad whose fragment the MRT of a channel group overrides (every output zero). */
const ZERO_QUAD = new THREE.QuadMesh(new THREE.MeshBasicNodeMaterial());

/**
 * Channel views of the lit material itself: the same scene, material and slots, with the renderer's
 * MRT writing each spec's `value` into the texture of a half-float target that carries the spec's
 * name as the MRT key. Specs are drawn four to a render, so a group is one fragment program of the
 * material (its shared graph evaluated once) instead of one per view; each view reads its own
 * attachment. Pack up to three scalars per view with `packed()`; alpha stays 1 so it marks covered pixels.
 */
export function channelViews(
  renderer: THREE.WebGPURenderer,
  scene: THREE.Scene,
  camera: THREE.Camera,
  specs: readonly ChannelSpec[],
  width: number,
  height: number,
): ReadbackView[] {
  const views: ReadbackView[] = [];
  for (let first = 0; first < specs.length; first += CHANNELS_PER_RENDER) {
    const group = specs.slice(first, first + CHANNELS_PER_RENDER);
    const target = new THREE.RenderTarget(width, height, { type: THREE.HalfFloatType, depthBuffer: true, count: group.length });
    group.forEach((spec, i) => {
      target.textures[i]!.name = spec.name;
    });
    const outputs = mrt(Object.fromEntries(group.map((spec) => [spec.name, spec.value])));
    const zeros = mrt(Object.fromEntries(group.map((spec) => [spec.name, vec4(0)])));
    // One draw writes every attachment: the views of a group share it, and the harness draws it once.
    const draw = () =>
      drawCovered(renderer, target, () => {
        const previous = renderer.getMRT();
        const autoClear = renderer.autoClear;
        try {
          // three clears the attachments after the first to opaque black: a quad writing zero to all of
          // them first leaves alpha 0 on every pixel the material does not cover, in every view.
          renderer.setMRT(zeros);
          ZERO_QUAD.render(renderer);
          renderer.autoClear = false;
          renderer.clearDepth();
          renderer.setMRT(outputs);
          renderer.render(scene, camera);
        } finally {
          renderer.autoClear = autoClear;
          renderer.setMRT(previous);
        }
      });
    group.forEach((spec, attachment) => {
      views.push({ name: spec.name, role: spec.role, target, attachment, texelType: 'float16', draw });
    });
  }
  return views;
}

type F = THREE.Node<'float'>;
/** RGB = up to three scalars (missing ones 0), A = 1. */
export const packed = (r: F, g?: F, b?: F): THREE.Node<'vec4'> => vec4(r, g ?? float(0), b ?? float(0), 1);
/** RGB = a vector, A = 1. */
export const rgbView = (v: THREE.Node<'vec3'>): THREE.Node<'vec4'> => vec4(v, 1);

interface RenderObjectLike {
  pipeline?: unknown;
  getNodeBuilderState(): { fragmentShader: string | null; vertexShader: string | null };
}
interface RendererInternals {
  _objects: { get(...args: unknown[]): RenderObjectLike };
  _renderLists: { get(scene: THREE.Scene, camera: THREE.Camera): { lightsNode: unknown } };
  _renderContexts: { get(target: THREE.RenderTarget | null, mrt: unknown): { clippingContext: unknown } };
  _mrt: unknown;
}

/**
 * The render object three used for `mesh` in the last render of `scene` into `target`: the same
 * lookup `renderer.debug.getShaderAsync()` performs after compiling, done synchronously after a
 * real render so it returns the cached object (its pipeline and generated WGSL).
 */
export function renderObjectOf(
  renderer: THREE.WebGPURenderer,
  scene: THREE.Scene,
  camera: THREE.Camera,
  target: THREE.RenderTarget,
  mesh: THREE.Mesh,
): RenderObjectLike {
  const r = renderer as unknown as RendererInternals;
  const list = r._renderLists.get(scene, camera);
  const context = r._renderContexts.get(target, r._mrt);
  return r._objects.get(mesh, mesh.material, scene, camera, list.lightsNode, context, context.clippingContext);
}

/** Device limits the material pipeline spends from, read from the device the renderer uses. */
export function deviceLimitFacts(renderer: THREE.WebGPURenderer): Record<string, number> {
  const limits = (renderer.backend as unknown as { device?: GPUDevice }).device?.limits;
  if (!limits) return {};
  return {
    [BUILT_FACTS.limitMaxSampledTexturesPerShaderStage]: limits.maxSampledTexturesPerShaderStage,
    [BUILT_FACTS.limitMaxSamplersPerShaderStage]: limits.maxSamplersPerShaderStage,
    [BUILT_FACTS.limitMaxStorageTexturesPerShaderStage]: limits.maxStorageTexturesPerShaderStage,
    [BUILT_FACTS.limitMaxColorAttachmentBytesPerSample]: limits.maxColorAttachmentBytesPerSample,
    'built.limit.max-color-attachments': limits.maxColorAttachments,
  };
}

/** An orthographic camera looking down -z at the unit square [-1, 1]^2. */
export function plateCamera(): THREE.OrthographicCamera {
  const camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.1, 10);
  camera.position.set(0, 0, 2);
  return camera;
}
