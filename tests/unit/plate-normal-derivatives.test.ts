import { describe, expect, it } from 'vitest';
import { noiseEvaluations } from '../../mechanisms/material-plate/noise-sites.js';
import type { DecodedTarget } from '../../mechanisms/shared/decoded-target.js';
import { boxVarianceAt, derivativeNormal, quadDerivatives } from '../../mechanisms/shared/normal-derivatives.js';

/** A 2x2 one-channel target (stored in channel 0 of RGBA) with the given values, row 0 on top. */
const quad = (values: number[]): DecodedTarget => ({
  name: 'main.t',
  role: 'diagnostic',
  arm: 'main',
  width: 2,
  height: 2,
  channels: 4,
  data: Float32Array.from(values.flatMap((v) => [v, v, v, 1])),
});

describe('quad derivatives', () => {
  // Values a b / c d: fine dx on row 1 is d - c, coarse dx takes row 0's b - a for every pixel.
  const t = quad([1, 2, 5, 9]);
  it('fine differences the pixel own row and column', () => {
    expect(quadDerivatives(t, 1, 1, 0, 'fine')).toEqual([4, 7]);
    expect(quadDerivatives(t, 0, 0, 0, 'fine')).toEqual([1, 4]);
  });
  it('coarse differences the quad first row and column for all four pixels', () => {
    expect(quadDerivatives(t, 1, 1, 0, 'coarse')).toEqual([1, 4]);
  });
});

describe('derivativeNormal', () => {
  it('is n_g on a flat height', () => {
    expect(derivativeNormal(0, 0, 0.5, 0.5).map(Math.abs)).toEqual([0, 0, 1]);
  });
  it('tilts against a height rising to the right and downwards on screen', () => {
    // dh/dX = 0.5 / 0.5 = 1 (rising right): n = (-1, 0, 1)/sqrt 2. Down the screen is -Y: dh/dY = -1, n_y = +1/sqrt 2.
    const [x, y, z] = derivativeNormal(0.5, 0, 0.5, 0.5);
    expect([x, y, z].map((v) => v * Math.SQRT2)).toEqual([expect.closeTo(-1, 12), 0, expect.closeTo(1, 12)]);
    expect(derivativeNormal(0, 0.5, 0.5, 0.5)[1]! * Math.SQRT2).toBeCloseTo(1, 12);
  });
  it('refuses a pixel without size', () => {
    expect(() => derivativeNormal(0, 0, 0, 1)).toThrow(RangeError);
  });
});

describe('boxVarianceAt', () => {
  it('is (|dNdx|^2 + |dNdy|^2) / 12 over the three components', () => {
    // Every component 0 0 / 0.5 0.5: dx 0, dy 0.5 per component, v = 3 * 0.25 / 12.
    const { v, bound } = boxVarianceAt(quad([0, 0, 0.5, 0.5]), 0, 0, 'fine');
    expect(v).toBe(0.0625);
    expect(bound).toBeGreaterThan(0);
  });
  it('is zero on a constant normal, with a bound of half-float rounding only', () => {
    const { v, bound } = boxVarianceAt(quad([0.5, 0.5, 0.5, 0.5]), 1, 1, 'coarse');
    expect(v).toBe(0);
    expect(bound).toBeLessThan(1e-6);
  });
});

describe('noiseEvaluations: Perlin evaluations per fragment', () => {
  const DEFS = `fn mx_perlin_noise_float_0( p : vec2<f32> ) -> f32 { return 0.0; }
fn mx_perlin_noise_float_1( p : vec3<f32> ) -> f32 { return 0.0; }
`;
  const frag = (body: string, helpers = '') => `${DEFS}${helpers}
@fragment
fn main( @location( 0 ) uv : vec2<f32> ) -> @location( 0 ) vec4<f32> {
  var h = 0.0;
  ${body}
  return vec4<f32>( h );
}`;

  it('counts calls, not the function definitions or comments', () => {
    const wgsl = `${DEFS}// mx_perlin_noise_float_0( a ) /* for ( var i : i32 = 0; i < 8; i ++ ) {
fn main() { let a = mx_perlin_noise_float_0( uv ); let b = mx_perlin_noise_float_1(vec3<f32>( uv, 1.0 )) + mx_perlin_noise_float_0(uv * 2.0); }
/* for ( var i : i32 = 0; i < 8; i ++ ) { mx_perlin_noise_float_0( uv ); */`;
    expect(noiseEvaluations(wgsl)).toEqual({ evaluations: 3, unboundedSites: 0 });
  });

  it('a call in a 4-trip loop is 4 evaluations; nested 3 x 4 loops are 12', () => {
    expect(noiseEvaluations(frag('for ( var i : i32 = 0; i < 4; i ++ ) { h += mx_perlin_noise_float_0( uv ); }')).evaluations).toBe(4);
    const nested =
      'for ( var i : i32 = i32( 0 ); i < i32( 3 ); i ++ ) { for ( var j : u32 = 0u; j < 4u; j ++ ) { h += mx_perlin_noise_float_1( vec3<f32>( uv, 0.0 ) ); } }';
    expect(noiseEvaluations(frag(nested)).evaluations).toBe(12);
  });

  it('through the call graph: a fn with one call, called twice from a 2-trip loop, is 4; an uncalled fn is none', () => {
    const helpers = `fn height( p : vec2<f32> ) -> f32 { return mx_perlin_noise_float_0( p ); }
fn unused( p : vec2<f32> ) -> f32 { return mx_perlin_noise_float_0( p ); }
`;
    const body = 'for ( var i : i32 = 0; i < 2; i ++ ) { h += height( uv ) + height( uv * 2.0 ); }';
    expect(noiseEvaluations(frag(body, helpers))).toEqual({ evaluations: 4, unboundedSites: 0 });
  });

  it('a loop with a non-literal bound is reported, directly or through a call', () => {
    expect(noiseEvaluations(frag('for ( var i : i32 = 0; i < bands; i ++ ) { h += mx_perlin_noise_float_0( uv ); }'))).toEqual({
      evaluations: 1,
      unboundedSites: 1,
    });
    const helpers = 'fn height( p : vec2<f32> ) -> f32 { return mx_perlin_noise_float_0( p ); }\n';
    const body = 'h += mx_perlin_noise_float_0( uv ); for ( var i : i32 = 0; i < bands; i ++ ) { h += height( uv ); }';
    expect(noiseEvaluations(frag(body, helpers))).toEqual({ evaluations: 2, unboundedSites: 1 });
  });
});
