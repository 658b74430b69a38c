import type { WebGPURenderer } from 'three/webgpu';
import type { FrameMode, PageFrameBlock, PageSample } from '../../schemas/page-protocol.js';

/** The parts of three's WebGPU timestamp pool we read; r185 keeps per-pass durations keyed `<pass>:f<frame>`. */
interface TimestampPool {
  currentQueryIndex: number;
  maxQueries: number;
  timestamps: Map<string, number>;
  queryOffsets: Map<string, number>;
}

/** three keeps one pool per kind of pass: render passes and compute dispatches are timed apart. */
const POOL_TYPES = ['render', 'compute'] as const;
type PoolType = (typeof POOL_TYPES)[number];

function pool(renderer: WebGPURenderer, type: PoolType): TimestampPool | undefined {
  const backend = renderer.backend as unknown as { timestampQueryPool?: Record<string, TimestampPool | undefined> };
  return backend.timestampQueryPool?.[type];
}

/**
 * Our frame ids start far above three's own: its animation loop sets info.frame from a per-tick
 * counter, so renders outside our timed frames (graph build, readback) carry small ids that a serial
 * from 1 would reuse, and their passes would be summed into a sampled frame.
 */
let frameSerial = 1_000_000_000;

export interface FrameDraw {
  arm: string;
  draw: () => void;
}

/**
 * Resolve one pool and keep what it measured. Before the pool forgets its queries, each one keyed
 * by a frame of this block is listed under that frame: one pass over the pool per resolve, rather
 * than one per frame drawn. Queries of renders outside timed frames resolve too; they are never
 * read, because no timed frame lists their ids.
 */
async function collect(renderer: WebGPURenderer, type: PoolType, into: Map<string, number>, uidsOf: Map<number, string[]>): Promise<void> {
  const p = pool(renderer, type);
  if (!p || p.currentQueryIndex === 0) return;
  for (const uid of p.queryOffsets.keys()) uidsOf.get(Number(uid.slice(uid.lastIndexOf(':f') + 2)))?.push(uid);
  await renderer.resolveTimestampsAsync(type);
  for (const [uid, ms] of p.timestamps) into.set(uid, ms);
  p.timestamps.clear();
}

/** Queries the pools have handed out so far: a frame's share is the difference across its draw. */
const queriesHandedOut = (renderer: WebGPURenderer) => POOL_TYPES.reduce((n, t) => n + (pool(renderer, t)?.currentQueryIndex ?? 0), 0);

interface DrawnFrame {
  arm: string;
  uids: string[];
  cpuMs: number;
  startedAt: number;
  endedAt: number;
}

/**
 * A block whose frames are all submitted: `resolved` settles once the GPU has run them and their
 * timestamps are read, `result` then assembles the block. Drawing the next block before reading
 * this one keeps the GPU busy while the driver looks at this one (`pipelinedBlocks`).
 */
export interface DrawnBlock {
  readonly resolved: Promise<void>;
  result(): Promise<PageFrameBlock>;
}

/** The block whose final resolve has not settled yet: a pool holds one block's queries at a time. */
let unresolved: DrawnBlock | null = null;

/**
 * Render a block of frames; each one's GPU time is attributed by its own frame id once the block
 * is resolved.
 *
 * `pipelined` submits the frames back to back, as an application's render loop does, and resolves
 * the timestamp queries once at the end; `isolated` drains the queue after every frame, so each is
 * measured on an idle GPU. three's query pool holds a fixed number of queries (2048 in r185): when
 * the next frame might not fit, the queries so far are resolved first (one wait in the block).
 * Between frames the loop does no more than set the frame id and draw: which queries belong to
 * which frame is read from the pools when they are resolved.
 *
 * The block's final resolve is submitted only once the block before it was read (three resolves a
 * whole pool and lets one resolve run at a time), so the caller draws the next block first and
 * then awaits this one's `result`: the resolve of this block then waits on the GPU alone.
 *
 * A frame whose every pass did not come back with its own timestamp is reported as missing (gpuMs
 * null), never as a value left over from another frame: three returns the previous value when a
 * query was not written or its buffer was still mapped.
 */
export async function drawBlock(renderer: WebGPURenderer, frames: FrameDraw[], mode: FrameMode): Promise<DrawnBlock> {
  const device = (renderer.backend as unknown as { device: GPUDevice }).device;
  const resolvedMs = new Map<string, number>();
  const uidsOf = new Map<number, string[]>();
  const drawn: DrawnFrame[] = [];
  const before = unresolved;
  let mostQueriesPerFrame = 2;
  let resolves = 0;
  const started = performance.now();
  for (const [i, f] of frames.entries()) {
    // A frame's turn starts here, a pool rotation included: the turns add up to the block.
    const turnStarted = i === 0 ? started : performance.now();
    for (const type of POOL_TYPES) {
      const p = pool(renderer, type);
      if (p && p.currentQueryIndex + mostQueriesPerFrame > p.maxQueries) {
        await before?.resolved;
        await collect(renderer, type, resolvedMs, uidsOf);
        resolves++;
      }
    }
    const frame = ++frameSerial;
    const uids: string[] = [];
    uidsOf.set(frame, uids);
    const queriesBefore = queriesHandedOut(renderer);
    // Set just before the synchronous draw, so this frame's queries are keyed by our own id.
    (renderer.info as { frame: number }).frame = frame;
    const frameStarted = performance.now();
    f.draw();
    const cpuMs = performance.now() - frameStarted;
    mostQueriesPerFrame = Math.max(mostQueriesPerFrame, queriesHandedOut(renderer) - queriesBefore);
    if (mode === 'isolated') await device.queue.onSubmittedWorkDone();
    drawn.push({ arm: f.arm, uids, cpuMs, startedAt: turnStarted, endedAt: performance.now() });
  }
  let ended = Number.NaN;
  // Both pools resolve at once, and frames that wrote no query (no timestamp-query feature) are
  // still waited for: the block's wall time must cover their GPU work.
  const resolved = (async () => {
    await before?.resolved;
    await Promise.all([...POOL_TYPES.map((type) => collect(renderer, type, resolvedMs, uidsOf)), device.queue.onSubmittedWorkDone()]);
    resolves++;
    ended = performance.now();
  })();
  const block: DrawnBlock = {
    resolved,
    async result() {
      await resolved;
      return assemble(mode, drawn, resolvedMs, started, ended, resolves);
    },
  };
  unresolved = block;
  resolved.then(
    () => {
      if (unresolved === block) unresolved = null;
    },
    () => undefined,
  );
  return block;
}

function assemble(
  mode: FrameMode,
  drawn: DrawnFrame[],
  resolved: Map<string, number>,
  started: number,
  ended: number,
  resolves: number,
): PageFrameBlock {
  const samples = drawn.map((d, i): PageSample => {
    const passes = d.uids.filter((uid) => resolved.has(uid)).map((uid) => ({ uid, ms: resolved.get(uid)! }));
    const complete = d.uids.length > 0 && passes.length === d.uids.length;
    // Pipelined, a frame's wall time is its turn in the loop: until the next frame's turn (the
    // last one until the block's queries are resolved).
    const until = mode === 'isolated' ? d.endedAt : (drawn[i + 1]?.startedAt ?? ended);
    return {
      arm: d.arm,
      gpuMs: complete ? passes.reduce((s, p) => s + p.ms, 0) : null,
      passes,
      cpuMs: d.cpuMs,
      wallMs: until - d.startedAt,
    };
  });
  return { mode, samples, wallMs: ended - started, resolves };
}

/** Render a block and read it: the GPU is drained before the call returns. */
export async function timedFrames(renderer: WebGPURenderer, frames: FrameDraw[], mode: FrameMode): Promise<PageFrameBlock> {
  return (await drawBlock(renderer, frames, mode)).result();
}
