import * as THREE from 'three/webgpu';
import type { PlannedArm } from '../../schemas/arm-plan.js';
import type { DeviceLossRun, FrameExecutionRecord, ProbeReadback } from '../../schemas/device-loss.js';
import { buildArm } from './build-arm.js';
import { viewPixels } from './view-pixels.js';

/**
 * Device loss inside a page run, on a renderer of its own (the job's renderer is left alone):
 * one arm built and drawn under generation 1, its device destroyed, the loss recorded from the
 * GPUDeviceLostInfo, then the arm rebuilt under a fresh renderer and device (generation 2) and
 * drawn again. `rebuild: false` draws the second frame on the dead renderer instead.
 */

const deviceOf = (r: THREE.WebGPURenderer) => (r.backend as unknown as { device: GPUDevice }).device;

async function fresh(arm: PlannedArm): Promise<THREE.WebGPURenderer> {
  const r = new THREE.WebGPURenderer({ antialias: false });
  await r.init();
  r.setPixelRatio(1);
  r.setSize(arm.width, arm.height, false);
  return r;
}

function base64(bytes: Uint8Array): string {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s);
}

/**
 * The arm built with Math.random drawn from the arm's seed (mulberry32): stock DenoiseNode fills its
 * noise texture from Math.random when constructed, so only a seeded build gives the rebuild the same inputs.
 */
function seededBuild(r: THREE.WebGPURenderer, arm: PlannedArm) {
  const random = Math.random;
  let state = arm.seed >>> 0;
  Math.random = () => {
    state = (state + 0x6d2b79f5) >>> 0;
    let t = Math.imul(state ^ (state >>> 15), 1 | state);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  try {
    return buildArm(r, arm);
  } finally {
    Math.random = random;
  }
}

async function drawAndRead(r: THREE.WebGPURenderer, arm: PlannedArm, generation: number): Promise<ProbeReadback[]> {
  const built = seededBuild(r, arm);
  built.draw();
  const out: ProbeReadback[] = [];
  for (const view of built.views) {
    view.draw();
    const { width, height } = view.target;
    const pixels = await viewPixels(r, view);
    const bytes = new Uint8Array(pixels.buffer as ArrayBuffer, pixels.byteOffset, pixels.byteLength);
    const bytesPerRow = Math.ceil((width * pixels.BYTES_PER_ELEMENT * 4) / 256) * 256;
    out.push({ view: view.name, generation, width, height, texelType: view.texelType, bytesPerRow, base64: base64(bytes) });
  }
  built.dispose();
  return out;
}

/** The promise, or a rejection naming `what` when it has not settled in `ms`. */
function within<T>(p: Promise<T>, ms: number, what: string): Promise<T> {
  return Promise.race([
    p,
    new Promise<never>((_, reject) => setTimeout(() => reject(new Error(`${what} did not settle within ${ms} ms`)), ms)),
  ]);
}

export async function deviceLossRebuild(arm: PlannedArm, rebuild: boolean): Promise<DeviceLossRun> {
  const first = await fresh(arm);
  const before = await drawAndRead(first, arm, 1);
  const device = deviceOf(first);
  device.destroy();
  const info = await within(device.lost, 5000, 'device.lost');
  const targets = before.map((b) => b.view);
  const record: FrameExecutionRecord = {
    generation: 1,
    overallStatus: 'device-lost',
    targetStatusById: Object.fromEntries(targets.map((t) => [t, 'device-lost'])),
    // What would have followed the frame on this device: its views' readbacks and the history it feeds.
    cancelledActions: targets.map((t) => `readback:${t}`),
    leaseDispositionById: Object.fromEntries(targets.map((t) => [`target:${t}`, 'lost-generation'])),
    lostReason: info.reason ?? null,
    lostMessage: info.message,
  };
  let after: ProbeReadback[] = [];
  let afterError: string | null = null;
  try {
    const r = rebuild ? await fresh(arm) : first;
    if (r !== first && deviceOf(r) === device) throw new Error('the rebuilt renderer got the lost device back');
    after = await within(drawAndRead(r, arm, rebuild ? 2 : 1), 10000, 'the frame after the loss');
    if (rebuild) r.dispose();
  } catch (err) {
    afterError = err instanceof Error ? err.message : String(err);
    after = [];
  }
  first.dispose();
  return { before, record, after, afterError };
}
