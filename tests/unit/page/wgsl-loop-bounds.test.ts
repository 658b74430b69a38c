import { describe, expect, it } from 'vitest';
import { constantLoopBounds } from '../../../mechanisms/fluid-fire/page/dispatches.js';

describe('constantLoopBounds', () => {
  it("reads the bound of each loop counting from 0 to a constant, as three's Loop(n) emits it", () => {
    const wgsl = `fn main() {
      for ( var i : i32 = 0; i < 22; i ++ ) { x += 1.0; }
      for ( var j : u32 = 0u; j < 4u; j ++ ) { }
    }`;
    expect(constantLoopBounds(wgsl)).toEqual([22, 4]);
  });
  it('ignores loops with another start, a non-constant bound or a bound on another variable', () => {
    const wgsl = `for ( var i : i32 = 1; i < 22; i ++ ) {}
      for ( var i : i32 = 0; i < n; i ++ ) {}
      for ( var i : i32 = 0; k < 8; i ++ ) {}`;
    expect(constantLoopBounds(wgsl)).toEqual([]);
    expect(constantLoopBounds('')).toEqual([]);
  });
});
