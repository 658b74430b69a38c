import type * as THREE from 'three/webgpu';
import { describe, expect, it } from 'vitest';
import { nextFrame, nodeFrameOf, ownFrame } from '../../../mechanisms/shared/page/node-frame.js';

/** A renderer with only three's node frame: update() advances the frame id. */
function fakeRenderer(): THREE.WebGPURenderer {
  const nodeFrame = {
    frameId: 0,
    update() {
      this.frameId++;
    },
  };
  return { _nodes: { nodeFrame } } as unknown as THREE.WebGPURenderer;
}

describe('ownFrame', () => {
  it('gives a draw that starts no frame a new one on every call', () => {
    const r = fakeRenderer();
    const seen: number[] = [];
    const draw = ownFrame(r, () => seen.push(nodeFrameOf(r).frameId));
    draw();
    draw();
    draw();
    expect(seen).toEqual([1, 2, 3]);
  });

  it('leaves a draw that starts its own frame to it after its first call', () => {
    const r = fakeRenderer();
    const seen: number[] = [];
    const draw = ownFrame(r, () => {
      nextFrame(r);
      seen.push(nodeFrameOf(r).frameId);
    });
    draw();
    draw();
    draw();
    // The first call is given a frame as well; then one frame per call, the draw's own.
    expect(seen).toEqual([2, 3, 4]);
  });
});
