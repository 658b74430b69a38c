import type * as THREE from 'three/webgpu';
import { describe, expect, it } from 'vitest';
import { armFrame, sameFrameDraw } from '../../../mechanisms/gtao/page/views.js';

/** three's node frame as the views see it: the frame id FRAME nodes are run once in, and what each render drew in. */
function fakeRenderer() {
  const nodeFrame = { frameId: 0, update: () => void nodeFrame.frameId++ };
  const renderer = { _nodes: { nodeFrame }, setRenderTarget: () => undefined } as unknown as THREE.WebGPURenderer;
  const drawnIn: Record<'arm' | 'view', number[]> = { arm: [], view: [] };
  const pipeline = (name: keyof typeof drawnIn) =>
    ({ render: () => drawnIn[name].push(nodeFrame.frameId) }) as unknown as THREE.RenderPipeline;
  const target = {} as THREE.RenderTarget;
  const arm = armFrame(renderer, target, pipeline('arm'));
  const view = sameFrameDraw(renderer, arm, target, pipeline('view'));
  return { nodeFrame, arm, view, drawnIn };
}

describe('views of an arm frame', () => {
  it('a view drawn right after the arm draws in its frame, so it reads the passes that draw ran', () => {
    const f = fakeRenderer();
    f.arm.draw();
    f.view();
    f.view();
    expect(f.drawnIn.view).toEqual(f.drawnIn.arm.concat(f.drawnIn.arm));
  });

  it('a view drawn alone, or after the animation loop started a frame, starts a frame of its own', () => {
    const f = fakeRenderer();
    f.view();
    expect(f.drawnIn.view).toEqual([1]);
    f.arm.draw();
    f.nodeFrame.update();
    f.view();
    expect(f.drawnIn.arm).toEqual([2]);
    expect(f.drawnIn.view).toEqual([1, 4]);
  });

  it('each arm draw is a new frame', () => {
    const f = fakeRenderer();
    f.arm.draw();
    f.arm.draw();
    expect(f.drawnIn.arm).toEqual([1, 2]);
  });
});
