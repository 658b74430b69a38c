import { describe, expect, it } from 'vitest';
import { executedTotal, textureReads } from '../../mechanisms/shared/wgsl-executed.js';

const WGSL = `
@binding( 0 ) @group( 1 ) var depthTex : texture_depth_2d;
@binding( 1 ) @group( 1 ) var aoTex : texture_2d<f32>;
@binding( 2 ) @group( 1 ) var aoTex_sampler : sampler;
fn main( @location( 0 ) uv : vec2<f32> ) -> vec4<f32> {
  var d = textureLoad( depthTex, vec2<i32>( 0 ), 0 ); // textureLoad( aoTex ) in a comment is not a read
  var a = textureSample( aoTex, aoTex_sampler, uv );
  for ( var i : i32 = 0; i < 16; i ++ ) {
    a += textureSample( aoTex, aoTex_sampler, uv );
    if ( a.x > 0.5 ) { d += textureLoad( depthTex, vec2<i32>( i ), 0 ); }
    for ( var j : u32 = 1u; j <= 2u; j ++ ) { d += textureLoad( depthTex, vec2<i32>( 1 ), 0 ); }
  }
  for ( var k : i32 = 0; k < count; k ++ ) { d += textureLoad( depthTex, vec2<i32>( 2 ), 0 ); }
  return a;
}`;

describe('textureReads: executed texture reads of a WGSL stage', () => {
  const reads = textureReads(WGSL);

  it('counts each call site times its enclosing constant loops, branches as taken, comments skipped', () => {
    expect(reads.map((r) => [r.op, r.binding, r.type, r.executions])).toEqual([
      ['load', 'depthTex', 'texture_depth_2d', 1],
      ['sample', 'aoTex', 'texture_2d<f32>', 1],
      ['sample', 'aoTex', 'texture_2d<f32>', 16],
      ['load', 'depthTex', 'texture_depth_2d', 16],
      ['load', 'depthTex', 'texture_depth_2d', 32],
      ['load', 'depthTex', 'texture_depth_2d', 1],
    ]);
  });

  it('sums by binding: centre plus 16 taps; a loop with a non-literal bound is reported, not trusted', () => {
    expect(executedTotal(reads, (r) => r.binding === 'aoTex')).toEqual({ executions: 17, sites: 2, unbounded: 0 });
    expect(executedTotal(reads, (r) => r.type === 'texture_depth_2d')).toEqual({ executions: 50, sites: 4, unbounded: 1 });
  });

  it('no reads in a stage without textures; unbalanced braces are an error', () => {
    expect(textureReads('fn main() { return; }')).toEqual([]);
    expect(() => textureReads('fn main() { for ( var i : i32 = 0; i < 4; i ++ ) { textureLoad( t, 0 );')).toThrow(/unbalanced/);
  });

  it('reads in a module fn count once per execution of its calls from the entry point', () => {
    const wgsl = `fn tap( uv : vec2<f32> ) -> vec4<f32> { return textureSample( aoTex, aoTex_sampler, uv ); }
fn never( uv : vec2<f32> ) -> vec4<f32> { return textureSample( aoTex, aoTex_sampler, uv ); }
@fragment
fn main( @location( 0 ) uv : vec2<f32> ) -> @location( 0 ) vec4<f32> {
  var a = tap( uv );
  for ( var i : i32 = 0; i < 8; i ++ ) { a += tap( uv ); }
  return a;
}`;
    expect(textureReads(wgsl).map((r) => r.executions)).toEqual([9, 0]);
  });
});
