import type { WebGPURenderer } from 'three/webgpu';
import type { PageSample } from '../../schemas/page-protocol.js';

/** The parts of three's WebGPU timestamp pool we read; r185 keeps per-pass durations keyed `<ctx>:f<frame>`. */
interface TimestampPool {
  currentQueryIndex: number;
  frames: number[];
  timestamps: Map<string, number>;
  queryOffsets: Map<string, number>;
}

/** three keeps one pool per kind of pass: render passes and compute dispatches are timed apart. */
const POOL_TYPES = ['render', 'compute'] as const;

function pool(renderer: WebGPURenderer, type: (typeof POOL_TYPES)[number]): TimestampPool | undefined {
  const backend = renderer.backend as unknown as { timestampQueryPool?: Record<string, TimestampPool | undefined> };
  return backend.timestampQueryPool?.[type];
}

/**
 * Our frame ids start far above three's own: its animation loop sets info.frame from a per-tick
 * counter, so renders outside our timed frames (graph build, readback) carry small ids that a serial
 * from 1 would reuse, and their passes would be summed into a sampled frame.
 */
let frameSerial = 1_000_000_000;

/**
 * Render one frame and return its GPU time. three's resolve returns the *previous* value when no
 * query was written or its buffer is still mapped; we check the frame id ourselves so such a frame
 * is reported as missing (gpuMs null), never as a silent repeat.
 */
export async function timedFrame(renderer: WebGPURenderer, arm: string, draw: () => void): Promise<PageSample> {
  const frame = ++frameSerial;
  // Set just before the synchronous draw, so this frame's queries are keyed by our own id.
  (renderer.info as { frame: number }).frame = frame;
  const started = performance.now();
  draw();
  const suffix = `:f${frame}`;
  // The pools that queried this frame (render passes, compute dispatches); each must resolve it.
  const queried = POOL_TYPES.filter((t) => [...(pool(renderer, t)?.queryOffsets.keys() ?? [])].some((uid) => uid.endsWith(suffix)));
  let gpuMs: number | null = null;
  const passes: PageSample['passes'] = [];
  if (queried.length > 0) {
    let resolved = true;
    for (const type of queried) {
      await renderer.resolveTimestampsAsync(type);
      const p = pool(renderer, type)!;
      if (!p.frames.includes(frame)) resolved = false;
      for (const [uid, ms] of p.timestamps) if (uid.endsWith(suffix)) passes.push({ uid, ms });
      // What else resolved belongs to renders outside timed frames: it is never read.
      p.timestamps.clear();
    }
    if (resolved) gpuMs = passes.reduce((s, p) => s + p.ms, 0);
  } else {
    const device = (renderer.backend as unknown as { device: GPUDevice }).device;
    await device.queue.onSubmittedWorkDone();
  }
  return { arm, gpuMs, passes, wallMs: performance.now() - started };
}
