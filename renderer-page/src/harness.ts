import * as THREE from 'three/webgpu';
import { loadModule } from '../../mechanisms/module/page/build.js';
import type { BuiltArm } from '../../mechanisms/shared/page/types.js';
import { toPlanes } from '../../mechanisms/shared/readback-planes.js';
import type { ArmPlan } from '../../schemas/arm-plan.js';
import type {
  FrameMode,
  PageBuildResult,
  PageFrameBlock,
  PageProtocol,
  PageReadback,
  PageRendererInfo,
} from '../../schemas/page-protocol.js';
import { READBACK_UPLOAD } from '../../schemas/readback-upload.js';
import { buildArm } from './build-arm.js';
import { deviceLossRebuild } from './device-loss.js';
import { rendererInfo } from './renderer-info.js';
import { retainReleasedPipelines } from './retained-pipelines.js';
import { stableBufferNames } from './stable-buffer-names.js';
import { type DrawnBlock, drawBlock, type FrameDraw, timedFrames } from './timing.js';
import { viewPixels } from './view-pixels.js';

/**
 * The page side of the driver protocol. Node calls these one at a time; each returns plain JSON
 * except readbacks, which are POSTed to our own origin as bytes.
 */

let renderer: THREE.WebGPURenderer | null = null;
interface LiveArm {
  name: string;
  width: number;
  height: number;
  /** Drawn again after the build (warm-up and sampling): its views are redrawn before they are read. */
  timed: boolean;
  built: BuiltArm;
}
let arms: LiveArm[] = [];
let deviceLost: string | null = null;
let rendererHasDefaults = false;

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
 * The arm's frame and then each of its views, in one task: a same-frame view reads the passes the
 * arm's draw just ran instead of drawing them again (three's animation loop would start a new node
 * frame between tasks); every other view is a frame of its own (buildArm). The final image's view is
 * the arm's draw itself.
 */
function drawWithViews(r: THREE.WebGPURenderer, arm: LiveArm): void {
  sized(r, arm, () => {
    const drawn = new Set([arm.built.draw]);
    arm.built.draw();
    for (const view of arm.built.views) {
      if (drawn.has(view.draw)) continue;
      drawn.add(view.draw);
      view.draw();
    }
  });
}

/**
 * What the renderer is created with. The service always takes the defaults; the hard-gate tests ask
 * for the WebGL backend or a reversed depth buffer to show that both are refused.
 */
interface InitOptions {
  backend?: 'webgpu' | 'webgl';
  reversedDepth?: boolean;
}

/** A page kept warm for the next job keeps its renderer: a second init with the defaults reports the same one. */
async function init(options: InitOptions = {}): Promise<PageRendererInfo> {
  const defaults = options.backend === undefined && options.reversedDepth === undefined;
  if (renderer && deviceLost === null && defaults && rendererHasDefaults) return rendererInfo(renderer);
  stableBufferNames();
  if (!navigator.gpu) throw new Error('no WebGPU: navigator.gpu is missing (secure context and --enable-unsafe-webgpu needed)');
  // Ask for the adapter ourselves: three would otherwise fall back to WebGL without a word.
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) throw new Error('no WebGPU adapter: navigator.gpu.requestAdapter() returned null');
  const r = new THREE.WebGPURenderer({
    trackTimestamp: true,
    antialias: false,
    forceWebGL: options.backend === 'webgl',
    reversedDepthBuffer: options.reversedDepth === true,
  });
  r.onDeviceLost = (info: { message?: string; reason?: string | null }) => {
    deviceLost = `${info.reason ?? 'unknown'}: ${info.message ?? ''}`;
  };
  await r.init();
  retainReleasedPipelines(r);
  const info = rendererInfo(r);
  // The seed skills have one production path: refuse anything but the WebGPU backend.
  if (!info.isWebGPUBackend) throw new Error('WebGPU backend required: renderer fell back to another backend');
  renderer = r;
  rendererHasDefaults = defaults;
  return info;
}

async function build(plan: ArmPlan): Promise<PageBuildResult> {
  if (!renderer) throw new Error('renderer not initialised');
  const r = renderer;
  await dropAhead();
  // The previous job's arms stay until these are drawn: three shares a pipeline between render
  // objects with the same shaders and state, and releases it only when no object uses it, so
  // whatever this graph shares with the last one on this page is not compiled again.
  const previous = arms;
  r.setPixelRatio(1);
  arms = plan.arms.map((arm) => {
    r.setSize(arm.width, arm.height, false);
    return { name: arm.name, width: arm.width, height: arm.height, timed: arm.timed, built: buildArm(r, arm) };
  });
  const device = (r.backend as unknown as { device: GPUDevice }).device;
  const started = performance.now();
  const compiled: number[] = [];
  for (const arm of arms) {
    const armStarted = performance.now();
    drawWithViews(r, arm);
    await device.queue.onSubmittedWorkDone();
    compiled.push(performance.now() - armStarted);
  }
  const compileMs = performance.now() - started;
  for (const arm of previous) arm.built.dispose();
  return {
    arms: plan.arms.map((p, i) => {
      const a = arms[i]!.built;
      return {
        name: p.name,
        features: p.features,
        passes: a.passes(),
        nodeCounts: a.nodeCounts(),
        facts: a.facts,
        views: a.views.map((v) => ({
          name: v.name,
          role: v.role,
          width: v.target.width,
          height: v.target.height,
          channels: 4,
          texelType: v.texelType,
        })),
        compileMs: compiled[i]!,
      };
    }),
    compileMs,
  };
}

function frameDraws(r: THREE.WebGPURenderer, order: string[]): FrameDraw[] {
  return order.map((name) => {
    const arm = arms.find((a) => a.name === name);
    if (!arm) throw new Error(`unknown arm ${name}`);
    return { arm: name, draw: () => sized(r, arm, () => arm.built.draw()) };
  });
}

/** The block the last `framesAhead` call drew, not yet read. */
let ahead: DrawnBlock | null = null;

/** Wait out and forget a block left in flight (a job that ended between its calls). */
async function dropAhead(): Promise<void> {
  const left = ahead;
  ahead = null;
  await left?.resolved.catch(() => undefined);
}

/** Render the arms in `order` (the driver's choice, one entry per frame) as one block. */
async function frames(order: string[], mode: FrameMode): Promise<PageFrameBlock> {
  const r = active();
  await dropAhead();
  const block = await timedFrames(r, frameDraws(r, order), mode);
  active();
  return block;
}

/**
 * Render `order` as one block and return the block the previous call drew (null on the first):
 * the GPU renders this block while the driver looks at the last one, so no look leaves it idle.
 * An empty order draws nothing and returns the last block.
 */
async function framesAhead(order: string[], mode: FrameMode): Promise<PageFrameBlock | null> {
  const r = active();
  const previous = ahead;
  ahead = order.length > 0 ? await drawBlock(r, frameDraws(r, order), mode) : null;
  const block = previous ? await previous.result() : null;
  active();
  return block;
}

/** Packed texels as the bundle stores them: byte planes with a row delta, deflated (the server's codec decodes them). */
async function encoded(packed: Uint8Array, width: number, height: number, bytesPerTexel: number): Promise<Uint8Array<ArrayBuffer>> {
  const planes = toPlanes(packed, width, height, bytesPerTexel);
  const stream = new Blob([planes as Uint8Array<ArrayBuffer>]).stream().pipeThrough(new CompressionStream('deflate'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

/** The parts back to back, as one body: a Uint8Array, which both runtimes' fetch accept. */
function concatenated(parts: Uint8Array[]): Uint8Array<ArrayBuffer> {
  const out = new Uint8Array(parts.reduce((n, p) => n + p.byteLength, 0));
  let offset = 0;
  for (const p of parts) {
    out.set(p, offset);
    offset += p.byteLength;
  }
  return out;
}

/** Rows of `width` texels out of a GPU copy whose rows are `bytesPerRow` apart. */
function unpadded(bytes: Uint8Array, width: number, height: number, bytesPerTexel: number, bytesPerRow: number): Uint8Array {
  const rowBytes = width * bytesPerTexel;
  if (bytesPerRow === rowBytes) return bytes.subarray(0, rowBytes * height);
  const out = new Uint8Array(rowBytes * height);
  for (let y = 0; y < height; y++) out.set(bytes.subarray(y * bytesPerRow, y * bytesPerRow + rowBytes), y * rowBytes);
  return out;
}

/**
 * Read back every view, encoded in the page as the bundle stores it: a render target's bytes cross
 * to the driver compressed (a smooth float image to a fraction of its size), all of them in one
 * upload (READBACK_UPLOAD). A timed arm and its views are redrawn first, in one task (drawWithViews), so
 * they show the graph after its sampled frames; an untimed arm (a reference, an extreme) was drawn
 * only by the build, which drew each of its views into its own target, so those are read as drawn
 * there rather than drawn again (at full size a view's draw is a whole frame of the graph).
 */
async function readback(ingestUrl: string): Promise<PageReadback[]> {
  const r = active();
  const out: PageReadback[] = [];
  // Each view is encoded while the next one renders; the upload waits for all of them.
  const bodies: Promise<Uint8Array<ArrayBuffer>>[] = [];
  for (const arm of arms) {
    const armStarted = performance.now();
    if (arm.timed) drawWithViews(r, arm);
    for (const [i, view] of arm.built.views.entries()) {
      // The arm's redraw is counted in its first view's time.
      const started = i === 0 ? armStarted : performance.now();
      const { width, height } = view.target;
      const pixels = await viewPixels(r, view);
      const bytes = new Uint8Array(pixels.buffer as ArrayBuffer, pixels.byteOffset, pixels.byteLength);
      const bytesPerTexel = pixels.BYTES_PER_ELEMENT * 4;
      // three copies with rows padded to 256 bytes and returns the padded buffer.
      const packed = unpadded(bytes, width, height, bytesPerTexel, Math.ceil((width * bytesPerTexel) / 256) * 256);
      const meta: PageReadback = {
        name: `${arm.name}.${view.name}`,
        slot: `r${out.length}`,
        arm: arm.name,
        role: view.role,
        width,
        height,
        channels: 4,
        texelType: view.texelType,
        bytesPerRow: width * bytesPerTexel,
        byteLength: packed.byteLength,
        storedByteLength: 0,
        ms: 0,
      };
      const body = encoded(packed, width, height, bytesPerTexel).then((b) => {
        meta.storedByteLength = b.byteLength;
        return b;
      });
      // Handled by Promise.all below; until then a failure must not count as an unhandled rejection.
      body.catch(() => undefined);
      bodies.push(body);
      meta.ms = performance.now() - started;
      out.push(meta);
    }
  }
  const response = await fetch(`${ingestUrl}/${READBACK_UPLOAD}`, {
    method: 'POST',
    body: concatenated(await Promise.all(bodies)),
    headers: { 'content-type': 'application/octet-stream' },
  });
  if (!response.ok) throw new Error(`readback upload of ${out.length} views failed: ${response.status}`);
  return out;
}

/** Test hook: lose the device the way a driver reset would. */
function loseDevice(): void {
  (renderer?.backend as unknown as { device?: GPUDevice } | undefined)?.device?.destroy();
}

/** Test hook: shrink three's timestamp query pools, so a short block must rotate them (0: no frame gets a query). */
function limitTimestampQueries(max: number): void {
  const pools = (active().backend as unknown as { timestampQueryPool: Record<string, { maxQueries: number } | undefined> })
    .timestampQueryPool;
  for (const p of Object.values(pools)) if (p) p.maxQueries = max;
}

async function dispose(): Promise<void> {
  await dropAhead();
  for (const arm of arms) arm.built.dispose();
  arms = [];
}

const harness = {
  init,
  build,
  frames,
  framesAhead,
  readback,
  loadModule,
  loseDevice,
  deviceLossRebuild,
  limitTimestampQueries,
  dispose,
  deviceLost: () => deviceLost,
} satisfies PageProtocol & Record<string, unknown>;
export type Harness = typeof harness;
(window as unknown as { harness: Harness }).harness = harness;
document.documentElement.dataset.harness = 'ready';
