import type { WebGPURenderer } from 'three/webgpu';
import type { PageSample } from '../../schemas/page-protocol.js';

/** The parts of three's WebGPU timestamp pool we read; r185 keeps per-pass durations keyed `<ctx>:f<frame>`. */
interface TimestampPool {
  currentQueryIndex: number;
  frames: number[];
  timestamps: Map<string, number>;
}

function renderPool(renderer: WebGPURenderer): TimestampPool | undefined {
  const backend = renderer.backend as unknown as { timestampQueryPool?: Record<string, TimestampPool | undefined> };
  return backend.timestampQueryPool?.render;
}

let frameSerial = 0;

/**
 * Render one frame and return its GPU time. three's resolve returns the *previous* value when no
 * query was written or its buffer is still mapped; we check the frame id ourselves so such a frame
 * is reported as missing (gpuMs null), never as a silent repeat.
 */
export async function timedFrame(renderer: WebGPURenderer, arm: string, draw: () => void): Promise<PageSample> {
  const frame = ++frameSerial;
  // Without an animation loop three never advances info.frame; our own id keys this frame's queries.
  (renderer.info as { frame: number }).frame = frame;
  const started = performance.now();
  draw();
  const pool = renderPool(renderer);
  let gpuMs: number | null = null;
  const passes: PageSample['passes'] = [];
  if (pool && pool.currentQueryIndex > 0) {
    await renderer.resolveTimestampsAsync('render');
    if (pool.frames.includes(frame)) {
      const suffix = `:f${frame}`;
      for (const [uid, ms] of pool.timestamps) {
        if (uid.endsWith(suffix)) {
          passes.push({ uid, ms });
          pool.timestamps.delete(uid);
        }
      }
      gpuMs = passes.reduce((s, p) => s + p.ms, 0);
    }
  } else {
    const device = (renderer.backend as unknown as { device: GPUDevice }).device;
    await device.queue.onSubmittedWorkDone();
  }
  return { arm, gpuMs, passes, wallMs: performance.now() - started };
}
