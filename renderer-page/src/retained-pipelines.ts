import type { WebGPURenderer } from 'three/webgpu';

/** Released programs and pipelines a renderer keeps for a later job (SwiftShader compiles one in 0.1-1 s); bounded, so a page that builds many graphs does not grow without end. */
export const RETAINED_PER_RENDERER = 512;

interface Program {
  code: string;
  stage: string;
  usedTimes: number;
}
interface Pipeline {
  cacheKey: string;
  usedTimes: number;
}
interface Pipelines {
  programs: Record<string, Map<string, Program>>;
  caches: Map<string, Pipeline>;
  _releasePipeline(p: Pipeline): void;
  _releaseProgram(p: Program): void;
}

const patched = new WeakSet<Pipelines>();

/**
 * three forgets a program or pipeline once no render object uses it, so a page kept warm recompiled
 * every shader the job before last used (a GTAO run of the shipped workloads created 271 shader
 * modules, 81 of them distinct). A renderer now keeps what it released, up to
 * RETAINED_PER_RENDERER, and three's own cache lookups find it again; past that the oldest entry
 * still unused is forgotten as three would have. Entries reused meanwhile are left alone.
 */
export function retainReleasedPipelines(renderer: WebGPURenderer): void {
  const pipelines = (renderer as unknown as { _pipelines: Pipelines | null })._pipelines;
  if (!pipelines || patched.has(pipelines)) return;
  patched.add(pipelines);
  // What the renderer released and still holds, oldest first (a Map keeps insertion order).
  const held = new Map<Program | Pipeline, () => void>();
  const retire = (entry: Program | Pipeline, drop: () => void) => {
    held.delete(entry);
    held.set(entry, drop);
    for (const [old, dropOld] of held) {
      if (held.size <= RETAINED_PER_RENDERER) break;
      held.delete(old);
      if (old.usedTimes === 0) dropOld();
    }
  };
  const releasePipeline = pipelines._releasePipeline.bind(pipelines);
  const releaseProgram = pipelines._releaseProgram.bind(pipelines);
  pipelines._releasePipeline = (p) => retire(p, () => pipelines.caches.get(p.cacheKey) === p && releasePipeline(p));
  pipelines._releaseProgram = (p) => retire(p, () => pipelines.programs[p.stage]?.get(p.code) === p && releaseProgram(p));
}
