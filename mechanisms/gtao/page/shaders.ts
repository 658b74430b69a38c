import type * as THREE from 'three/webgpu';
import { executedTotal, textureReads } from '../../shared/wgsl-executed.js';
import { GTAO_FACTS } from '../facts.js';

interface Stage {
  stage: string;
  name: string;
  code: string;
}
type GetForRender = (renderObject: unknown, promises?: unknown) => { fragmentProgram?: Stage } | undefined;

/**
 * The first call of `draw` with the fragment stage of every object it draws recorded (three asks
 * its pipeline cache for each render object it draws, so a stage reused from an earlier arm or job
 * is seen too), and the texture reads of the GTAO and reconstruction fragment stages counted from
 * their WGSL into `facts`. Stages are known by material name: `GTAO`, and `RTT` for rtt(denoise).
 */
export function countShaderReadsOnFirstDraw(renderer: THREE.WebGPURenderer, draw: () => void, facts: Record<string, number>): () => void {
  let first = true;
  return () => {
    if (!first) return draw();
    first = false;
    const pipelines = (renderer as unknown as { _pipelines: { getForRender: GetForRender } })._pipelines;
    const original = pipelines.getForRender;
    const stages = new Map<string, string>();
    pipelines.getForRender = function (...args) {
      const pipeline = original.apply(this, args);
      const f = pipeline?.fragmentProgram;
      if (f) stages.set(f.name, f.code);
      return pipeline;
    };
    try {
      draw();
    } finally {
      pipelines.getForRender = original;
    }
    const depth = (r: { type: string }) => r.type === 'texture_depth_2d';
    const gtao = stages.get('GTAO');
    if (gtao !== undefined) facts[GTAO_FACTS.wgslGtaoDepthReadSites] = executedTotal(textureReads(gtao), depth).sites;
    const rtt = stages.get('RTT');
    if (rtt !== undefined) {
      const reads = textureReads(rtt);
      const d = executedTotal(reads, depth);
      const filtered = executedTotal(reads, (r) => r.op === 'sample');
      if (d.unbounded === 0) facts[GTAO_FACTS.wgslDenoiseDepthReads] = d.executions;
      if (filtered.unbounded === 0) facts[GTAO_FACTS.wgslDenoiseFilteredSamples] = filtered.executions;
    }
  };
}
