import { describe, expect, it } from 'vitest';
import { renumberBuffers } from '../../../renderer-page/src/stable-buffer-names.js';

const stage = (ids: number[]) =>
  ids
    .map((id) => `struct NodeBuffer_${id}Struct { value : array<vec4<f32>, 6> };\nvar<uniform> NodeBuffer_${id} : NodeBuffer_${id}Struct;`)
    .join('\n');

describe('buffer names renumbered per build', () => {
  it('two builds of one graph whose buffers got other node ids emit the same code', () => {
    expect(renumberBuffers([stage([6144, 7001]), stage([7001])])).toEqual(renumberBuffers([stage([9, 12]), stage([12])]));
  });

  it('numbers by first appearance across the stages, the same buffer under one name in each', () => {
    const [vertex, fragment] = renumberBuffers([stage([50]), stage([77, 50])]);
    expect(vertex).toBe(stage([0]));
    expect(fragment).toBe(stage([1, 0]));
  });

  it('a renaming, not a merge: distinct buffers keep distinct names, an id that is already small included', () => {
    const [code] = renumberBuffers([stage([3, 0, 1])]);
    expect(code).toBe(stage([0, 1, 2]));
  });

  it('leaves other identifiers, a longer name that contains one, and absent stages alone', () => {
    expect(renumberBuffers(['var<uniform> MyNodeBuffer_5 : f32; nodeUniform3', null])).toEqual([
      'var<uniform> MyNodeBuffer_5 : f32; nodeUniform3',
      null,
    ]);
  });
});
