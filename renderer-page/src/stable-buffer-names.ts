import * as THREE from 'three/webgpu';

/** three names an unnamed uniform or storage buffer in WGSL after its node's global id. */
const BUFFER_NAME = /\bNodeBuffer_(\d+)/g;

/**
 * The shaders of one build with their buffer names numbered by first appearance (vertex, fragment,
 * compute): a renaming within the build, consistent across its stages, so two builds of the same
 * graph emit the same code whatever node ids their buffers got.
 */
export function renumberBuffers(stages: (string | null)[]): (string | null)[] {
  const order = new Map<string, number>();
  for (const code of stages) for (const m of code?.matchAll(BUFFER_NAME) ?? []) if (!order.has(m[1]!)) order.set(m[1]!, order.size);
  return stages.map((code) => code?.replace(BUFFER_NAME, (_all, id: string) => `NodeBuffer_${order.get(id)}`) ?? null);
}

const STAGES = ['vertexShader', 'fragmentShader', 'computeShader'] as const;
type Builder = Record<(typeof STAGES)[number], string | undefined>;
let installed = false;

/**
 * three caches a GPU program by its code, and names each buffer (a BloomNode's kernel weights, an
 * InstancedMesh's matrices) after a node id that is new for every node it builds: so a second arm or
 * job of the same graph compiled every such shader again (18 of lens-flare-bloom's per sweep arm).
 * Renumbered per build, equal graphs share their programs and pipelines; the code is unchanged but
 * for those names.
 */
export function stableBufferNames(): void {
  if (installed) return;
  installed = true;
  const proto = THREE.WGSLNodeBuilder.prototype as unknown as Builder & { buildCode(): void };
  const buildCode = proto.buildCode;
  proto.buildCode = function (this: Builder) {
    buildCode.call(this);
    const renamed = renumberBuffers(STAGES.map((stage) => this[stage] ?? null));
    STAGES.forEach((stage, i) => {
      if (typeof this[stage] === 'string') this[stage] = renamed[i]!;
    });
  };
}
