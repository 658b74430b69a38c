import { describe, expect, it } from 'vitest';
import { FRAME_POLICY_PRESETS, FramePolicyInput, resolveFramePolicy } from '../../schemas/manifest.js';

describe('resolveFramePolicy', () => {
  it('resolves a preset to its numbers, says which preset, and frames pipelined unless told', () => {
    expect(resolveFramePolicy(FramePolicyInput.parse({ mode: 'quick' }))).toEqual({
      ...FRAME_POLICY_PRESETS.quick,
      mode: 'quick',
      frames: 'pipelined',
    });
    expect(resolveFramePolicy(FramePolicyInput.parse({ mode: 'exhaustive', frames: 'isolated' }))).toMatchObject({
      mode: 'exhaustive',
      frames: 'isolated',
      maxSamples: 2000,
    });
  });

  it('keeps explicit numbers as written, marked explicit', () => {
    const explicit = {
      warmupFrames: 1,
      minSamples: 4,
      maxSamples: 9,
      maxSeconds: 3,
      targetRelativeHalfWidth: 0.2,
      targetAbsoluteHalfWidthMs: 0.5,
      confidence: 0.9,
    };
    expect(resolveFramePolicy(FramePolicyInput.parse(explicit))).toEqual({ ...explicit, mode: 'explicit', frames: 'pipelined' });
    expect(resolveFramePolicy(FramePolicyInput.parse({ ...explicit, frames: 'isolated' })).frames).toBe('isolated');
  });
});
