import type * as THREE from 'three/webgpu';
import { executedReads, textureReads } from '../../../server/derived/wgsl-executed.js';

type CreateShaderModule = GPUDevice['createShaderModule'];

/**
 * The first call of `draw` with every shader module the device creates meanwhile recorded, and
 * the texture reads of the GTAO and reconstruction fragment stages counted from that WGSL into
 * `facts` (three labels a module `<stage>_<material name>`: `fragment_GTAO`, `fragment_RTT`). A
 * stage three reused from an earlier arm's identical code is not created again and gets no facts.
 */
export function countShaderReadsOnFirstDraw(renderer: THREE.WebGPURenderer, draw: () => void, facts: Record<string, number>): () => void {
  let first = true;
  return () => {
    if (!first) return draw();
    first = false;
    const device = (renderer.backend as unknown as { device: GPUDevice }).device;
    const modules = new Map<string, string>();
    const original: CreateShaderModule = device.createShaderModule;
    device.createShaderModule = ((d: GPUShaderModuleDescriptor) => {
      if (d.label) modules.set(d.label, d.code);
      return original.call(device, d);
    }) as CreateShaderModule;
    try {
      draw();
    } finally {
      device.createShaderModule = original;
    }
    const depth = (r: { type: string }) => r.type === 'texture_depth_2d';
    const gtao = modules.get('fragment_GTAO');
    if (gtao !== undefined) facts['built.wgsl.gtao-depth-read-sites'] = executedReads(textureReads(gtao), depth).sites;
    const rtt = modules.get('fragment_RTT');
    if (rtt !== undefined) {
      const reads = textureReads(rtt);
      const d = executedReads(reads, depth);
      const filtered = executedReads(reads, (r) => r.op === 'sample');
      if (d.unbounded === 0) facts['built.wgsl.denoise-depth-reads'] = d.executions;
      if (filtered.unbounded === 0) facts['built.wgsl.denoise-filtered-samples'] = filtered.executions;
    }
  };
}
