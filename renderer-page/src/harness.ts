import * as THREE from 'three/webgpu';
import type { Arm, WorkloadManifest } from '../../schemas/manifest.js';
import type { PageBuildResult, PageReadback, PageRendererInfo, PageSample } from '../../schemas/page-protocol.js';
import { buildGraph } from './graphs/index.js';
import type { BuiltGraph } from './graphs/types.js';
import { rendererInfo } from './renderer-info.js';
import { timedFrame } from './timing.js';

/**
 * The page side of the driver protocol. Node calls these one at a time; each returns plain JSON
 * except readbacks, which are POSTed to our own origin as bytes.
 */

let renderer: THREE.WebGPURenderer | null = null;
let graph: BuiltGraph | null = null;
let deviceLost: string | null = null;

function active(): { renderer: THREE.WebGPURenderer; graph: BuiltGraph } {
  if (deviceLost !== null) throw new Error(`device lost: ${deviceLost}`);
  if (!renderer || !graph) throw new Error('no graph built');
  return { renderer, graph };
}

async function init(): Promise<PageRendererInfo> {
  if (!navigator.gpu) throw new Error('no WebGPU: navigator.gpu is missing (secure context and --enable-unsafe-webgpu needed)');
  // Ask for the adapter ourselves: three would otherwise fall back to WebGL without a word.
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) throw new Error('no WebGPU adapter: navigator.gpu.requestAdapter() returned null');
  const r = new THREE.WebGPURenderer({ trackTimestamp: true, antialias: false });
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

async function build(manifest: WorkloadManifest, width: number, height: number): Promise<PageBuildResult> {
  if (!renderer) throw new Error('renderer not initialised');
  graph?.dispose();
  const arms: Arm[] = manifest.comparison
    ? [manifest.comparison.baseline, manifest.comparison.candidate]
    : [{ name: 'main', features: manifest.features }];
  // Passes size themselves from the drawing buffer: make it the device-pixel size we measure at.
  renderer.setPixelRatio(1);
  renderer.setSize(width, height, false);
  graph = buildGraph({ renderer, manifest, width, height }, manifest.graph, arms);
  const started = performance.now();
  for (const arm of graph.arms) arm.draw();
  for (const view of graph.views) view.draw();
  await (renderer.backend as unknown as { device: GPUDevice }).device.queue.onSubmittedWorkDone();
  const compileMs = performance.now() - started;
  return {
    arms: graph.arms.map((a) => ({ name: a.name, features: a.features, passes: a.passes(), nodeCounts: a.nodeCounts() })),
    views: graph.views.map((v) => ({ name: v.name, arm: v.arm, role: v.role, width: v.target.width, height: v.target.height, channels: v.channels, texelType: v.texelType })),
    facts: graph.facts,
    compileMs,
  };
}

async function frames(order: string[]): Promise<PageSample[]> {
  const { renderer: r, graph: g } = active();
  const out: PageSample[] = [];
  for (const name of order) {
    const arm = g.arms.find((a) => a.name === name);
    if (!arm) throw new Error(`unknown arm ${name}`);
    out.push(await timedFrame(r, name, () => arm.draw()));
  }
  active();
  return out;
}

async function readback(ingestUrl: string): Promise<PageReadback[]> {
  const { renderer: r, graph: g } = active();
  const out: PageReadback[] = [];
  for (const view of g.views) {
    view.draw();
    const { width, height } = view.target;
    const pixels = (await r.readRenderTargetPixelsAsync(view.target, 0, 0, width, height)) as Uint8Array | Uint16Array | Float32Array;
    const bytes = new Uint8Array(pixels.buffer as ArrayBuffer, pixels.byteOffset, pixels.byteLength);
    const bytesPerTexel = pixels.BYTES_PER_ELEMENT * 4;
    // three copies with rows padded to 256 bytes and returns the padded buffer; Node unpads.
    const bytesPerRow = Math.ceil((width * bytesPerTexel) / 256) * 256;
    const response = await fetch(`${ingestUrl}/${view.name}`, { method: 'POST', body: bytes, headers: { 'content-type': 'application/octet-stream' } });
    if (!response.ok) throw new Error(`readback upload of ${view.name} failed: ${response.status}`);
    out.push({ name: view.name, arm: view.arm, role: view.role, width, height, channels: 4, texelType: view.texelType, bytesPerRow, byteLength: bytes.byteLength });
  }
  return out;
}

/** Test hook: lose the device the way a driver reset would. */
function loseDevice(): void {
  (renderer?.backend as unknown as { device?: GPUDevice } | undefined)?.device?.destroy();
}

function dispose(): void {
  graph?.dispose();
  graph = null;
}

const harness = { init, build, frames, readback, loseDevice, dispose, deviceLost: () => deviceLost };
export type Harness = typeof harness;
(window as unknown as { harness: Harness }).harness = harness;
document.documentElement.dataset.harness = 'ready';
