import * as THREE from 'three/webgpu';
import type { ArmPlan } from '../../schemas/arm-plan.js';
import type { PageBuildResult, PageReadback, PageRendererInfo, PageSample } from '../../schemas/page-protocol.js';
import { buildArm } from './graphs/index.js';
import type { BuiltArm } from './graphs/types.js';
import { rendererInfo } from './renderer-info.js';
import { timedFrame } from './timing.js';

/**
 * The page side of the driver protocol. Node calls these one at a time; each returns plain JSON
 * except readbacks, which are POSTed to our own origin as bytes.
 */

let renderer: THREE.WebGPURenderer | null = null;
interface LiveArm {
  name: string;
  width: number;
  height: number;
  built: BuiltArm;
}
let arms: LiveArm[] = [];
let deviceLost: string | null = null;

function active(): THREE.WebGPURenderer {
  if (deviceLost !== null) throw new Error(`device lost: ${deviceLost}`);
  if (!renderer || arms.length === 0) throw new Error('no graph built');
  return renderer;
}

/** Passes size themselves from the drawing buffer: make it the arm's device-pixel size first. */
function sized(r: THREE.WebGPURenderer, arm: LiveArm, draw: () => void): void {
  const size = r.getDrawingBufferSize(new THREE.Vector2());
  if (size.x !== arm.width || size.y !== arm.height) r.setSize(arm.width, arm.height, false);
  draw();
}

/**
 * What the renderer is created with. The service always takes the defaults; the hard-gate tests ask
 * for the WebGL backend or a reversed depth buffer to show that both are refused.
 */
interface InitOptions {
  backend?: 'webgpu' | 'webgl';
  reversedDepth?: boolean;
}

async function init(options: InitOptions = {}): Promise<PageRendererInfo> {
  if (!navigator.gpu) throw new Error('no WebGPU: navigator.gpu is missing (secure context and --enable-unsafe-webgpu needed)');
  // Ask for the adapter ourselves: three would otherwise fall back to WebGL without a word.
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) throw new Error('no WebGPU adapter: navigator.gpu.requestAdapter() returned null');
  const r = new THREE.WebGPURenderer({ trackTimestamp: true, antialias: false, forceWebGL: options.backend === 'webgl', reversedDepthBuffer: options.reversedDepth === true });
  r.onDeviceLost = (info: { message?: string; reason?: string | null }) => {
    deviceLost = `${info.reason ?? 'unknown'}: ${info.message ?? ''}`;
  };
  await r.init();
  const info = rendererInfo(r);
  // The seed skills have one production path: refuse anything but the WebGPU backend.
  if (!info.isWebGPUBackend) throw new Error('WebGPU backend required: renderer fell back to another backend');
  renderer = r;
  return info;
}

async function build(plan: ArmPlan): Promise<PageBuildResult> {
  if (!renderer) throw new Error('renderer not initialised');
  const r = renderer;
  dispose();
  r.setPixelRatio(1);
  arms = plan.arms.map((arm) => {
    r.setSize(arm.width, arm.height, false);
    return { name: arm.name, width: arm.width, height: arm.height, built: buildArm(r, arm) };
  });
  const started = performance.now();
  for (const arm of arms) sized(r, arm, () => {
    arm.built.draw();
    for (const view of arm.built.views) view.draw();
  });
  await (r.backend as unknown as { device: GPUDevice }).device.queue.onSubmittedWorkDone();
  const compileMs = performance.now() - started;
  return {
    arms: plan.arms.map((p, i) => {
      const a = arms[i]!.built;
      return {
        name: p.name,
        features: p.features,
        passes: a.passes(),
        nodeCounts: a.nodeCounts(),
        facts: a.facts,
        views: a.views.map((v) => ({ name: v.name, role: v.role, width: v.target.width, height: v.target.height, channels: 4, texelType: v.texelType })),
      };
    }),
    compileMs,
  };
}

async function frames(order: string[]): Promise<PageSample[]> {
  const r = active();
  const out: PageSample[] = [];
  for (const name of order) {
    const arm = arms.find((a) => a.name === name);
    if (!arm) throw new Error(`unknown arm ${name}`);
    out.push(await timedFrame(r, name, () => sized(r, arm, () => arm.built.draw())));
  }
  active();
  return out;
}

async function readback(ingestUrl: string): Promise<PageReadback[]> {
  const r = active();
  const out: PageReadback[] = [];
  for (const arm of arms) for (const view of arm.built.views) {
    sized(r, arm, () => view.draw());
    const { width, height } = view.target;
    const pixels = (await r.readRenderTargetPixelsAsync(view.target, 0, 0, width, height)) as Uint8Array | Uint16Array | Float32Array;
    const bytes = new Uint8Array(pixels.buffer as ArrayBuffer, pixels.byteOffset, pixels.byteLength);
    const bytesPerTexel = pixels.BYTES_PER_ELEMENT * 4;
    // three copies with rows padded to 256 bytes and returns the padded buffer; Node unpads.
    const bytesPerRow = Math.ceil((width * bytesPerTexel) / 256) * 256;
    const key = `${arm.name}.${view.name}`;
    const slot = `r${out.length}`;
    const response = await fetch(`${ingestUrl}/${slot}`, { method: 'POST', body: bytes, headers: { 'content-type': 'application/octet-stream' } });
    if (!response.ok) throw new Error(`readback upload of ${key} failed: ${response.status}`);
    out.push({ name: key, slot, arm: arm.name, role: view.role, width, height, channels: 4, texelType: view.texelType, bytesPerRow, byteLength: bytes.byteLength });
  }
  return out;
}

/** Test hook: lose the device the way a driver reset would. */
function loseDevice(): void {
  (renderer?.backend as unknown as { device?: GPUDevice } | undefined)?.device?.destroy();
}

function dispose(): void {
  for (const arm of arms) arm.built.dispose();
  arms = [];
}

const harness = { init, build, frames, readback, loseDevice, dispose, deviceLost: () => deviceLost };
export type Harness = typeof harness;
(window as unknown as { harness: Harness }).harness = harness;
document.documentElement.dataset.harness = 'ready';
