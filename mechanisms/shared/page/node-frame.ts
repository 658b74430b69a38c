import type * as THREE from 'three/webgpu';

interface NodeFrame {
  frameId: number;
  update(): void;
}

/** three's node frame: FRAME-type nodes (PassNode, GTAONode, BloomNode, TRAANode) run once per frame id. */
export const nodeFrameOf = (renderer: THREE.WebGPURenderer): NodeFrame =>
  (renderer as unknown as { _nodes: { nodeFrame: NodeFrame } })._nodes.nodeFrame;

/**
 * Start a new node frame. three's animation loop does so once per animation tick, so two draws in
 * one task would reuse the first one's passes: a timed frame, or a probe that changes the scene and
 * redraws, must advance the frame itself.
 */
export function nextFrame(renderer: THREE.WebGPURenderer): void {
  nodeFrameOf(renderer).update();
}

/**
 * `draw` as a node frame of its own, as an application's render loop gives every frame: a block of
 * timed frames, or an arm's views drawn in one task, would otherwise run a pass (a bloom's scene
 * pass) once and reuse it. A draw that starts its own frame (GTAO's do, at a rotation phase they
 * track) is left to it: whether it does is seen on its first call, which is given a frame as well.
 */
export function ownFrame(renderer: THREE.WebGPURenderer, draw: () => void): () => void {
  let startsOwn: boolean | undefined;
  return () => {
    if (startsOwn !== true) nextFrame(renderer);
    const before = nodeFrameOf(renderer).frameId;
    draw();
    startsOwn ??= nodeFrameOf(renderer).frameId !== before;
  };
}
