import { describe, expect, it } from 'vitest';
import { RETAINED_PER_RENDERER, retainReleasedPipelines } from '../../../renderer-page/src/retained-pipelines.js';

/** three's Pipelines as far as releasing goes: release drops the cache entry, as r185 does. */
function fakeRenderer() {
  const pipelines = {
    programs: { vertex: new Map<string, { code: string; stage: string; usedTimes: number }>() },
    caches: new Map<string, { cacheKey: string; usedTimes: number }>(),
    _releasePipeline(p: { cacheKey: string }) {
      this.caches.delete(p.cacheKey);
    },
    _releaseProgram(p: { code: string }) {
      this.programs.vertex.delete(p.code);
    },
  };
  return { renderer: { _pipelines: pipelines } as never, pipelines };
}

describe('released programs and pipelines kept for later jobs', () => {
  it('a released pipeline and program stay where three looks them up', () => {
    const { renderer, pipelines } = fakeRenderer();
    retainReleasedPipelines(renderer);
    const pipeline = { cacheKey: 'k', usedTimes: 0 };
    const program = { code: 'fn main() {}', stage: 'vertex', usedTimes: 0 };
    pipelines.caches.set('k', pipeline);
    pipelines.programs.vertex.set(program.code, program);
    pipelines._releasePipeline(pipeline);
    pipelines._releaseProgram(program);
    expect(pipelines.caches.get('k')).toBe(pipeline);
    expect(pipelines.programs.vertex.get(program.code)).toBe(program);
  });

  it('past the bound the oldest unused entry is forgotten, one reused meanwhile is kept', () => {
    const { renderer, pipelines } = fakeRenderer();
    retainReleasedPipelines(renderer);
    retainReleasedPipelines(renderer);
    const entries = Array.from({ length: RETAINED_PER_RENDERER + 2 }, (_, i) => ({ cacheKey: `k${i}`, usedTimes: 0 }));
    for (const e of entries) pipelines.caches.set(e.cacheKey, e);
    entries[1]!.usedTimes = 1;
    for (const e of entries) pipelines._releasePipeline(e);
    expect(pipelines.caches.has('k0')).toBe(false);
    expect(pipelines.caches.has('k1')).toBe(true);
    expect(pipelines.caches.has('k2')).toBe(true);
    expect(pipelines.caches.size).toBe(RETAINED_PER_RENDERER + 1);
  });
});
