import type * as THREE from 'three/webgpu';
import { executedReads, textureReads } from '../../../server/derived/wgsl-executed.js';

type CreateShaderModule = GPUDevice['createShaderModule'];

/** Every WGSL code this page's recorded draws created, by module label (one page measures one job). */
const created = new Map<string, Set<string>>();

/**
 * The code an arm's stage ran: the one created during its first draw, or, when three reused an
 * earlier arm's identical program, the only code ever created under that label (none is ambiguous).
 */
function stageCode(label: string, during: Map<string, string>): string | undefined {
  const own = during.get(label);
  if (own !== undefined) return own;
  const all = created.get(label);
  return all?.size === 1 ? [...all][0] : undefined;
}

/**
 * The first call of `draw` with every shader module the device creates meanwhile recorded, and
 * the texture reads of the GTAO and reconstruction fragment stages counted from that WGSL into
 * `facts` (three labels a module `<stage>_<material name>`: `fragment_GTAO`, `fragment_RTT`). A
 * stage three reused from an earlier arm's identical code is not created again: see stageCode.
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
      if (d.label) {
        modules.set(d.label, d.code);
        created.set(d.label, (created.get(d.label) ?? new Set()).add(d.code));
      }
      return original.call(device, d);
    }) as CreateShaderModule;
    try {
      draw();
    } finally {
      device.createShaderModule = original;
    }
    const depth = (r: { type: string }) => r.type === 'texture_depth_2d';
    const gtao = stageCode('fragment_GTAO', modules);
    if (gtao !== undefined) facts['built.wgsl.gtao-depth-read-sites'] = executedReads(textureReads(gtao), depth).sites;
    const rtt = stageCode('fragment_RTT', modules);
    if (rtt !== undefined) {
      const reads = textureReads(rtt);
      const d = executedReads(reads, depth);
      const filtered = executedReads(reads, (r) => r.op === 'sample');
      if (d.unbounded === 0) facts['built.wgsl.denoise-depth-reads'] = d.executions;
      if (filtered.unbounded === 0) facts['built.wgsl.denoise-filtered-samples'] = filtered.executions;
    }
  };
}
