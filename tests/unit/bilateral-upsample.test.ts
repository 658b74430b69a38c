import { describe, expect, it } from 'vitest';
import { bilateralUpsample } from '../../mechanisms/gtao/bilateral-upsample.js';

const image = (width: number, height: number, values: number[]) => ({ width, height, values: Float32Array.from(values) });
const flat = (z: number) => image(4, 2, Array(8).fill(z));

describe('bilateral upsampling w = w_spatial * exp(-|z - z_c| / sigma_z)', () => {
  // A 2x1 reduced target (0 | 1) under a 4x2 frame: pixel x reads h = (x + 0.5) / 2 - 0.5 = -0.25, 0.25, 0.75, 1.25.
  const ao = image(2, 1, [0, 1]);

  it('on a flat depth it is bilinear filtering (edge texels clamped)', () => {
    expect([...bilateralUpsample(ao, flat(3), 0.1).slice(0, 4)]).toEqual([0, 0.25, 0.75, 1]);
  });

  it('across a depth step the far texel gets weight exp(-dz / sigma_z)', () => {
    // Left half at z = 1, right half at z = 1.1: for pixel 1 (x0 = 0, f = 0.25) the right texel's depth
    // texel is floor(1.5 / 0.5) = 3 (z 1.1), the centre's z 1: w = 0.25 * e^-1 against 0.75 * 1.
    const z = image(4, 2, [1, 1, 1.1, 1.1, 1, 1, 1.1, 1.1]);
    const w = 0.25 * Math.exp(-1);
    expect(bilateralUpsample(ao, z, 0.1)[1]).toBeCloseTo(w / (w + 0.75), 6);
    // Pixel 2 sits at z 1.1 and reads the left texel's depth (texel 1, z 1) the same way.
    const wl = 0.25 * Math.exp(-1);
    expect(bilateralUpsample(ao, z, 0.1)[2]).toBeCloseTo(0.75 / (wl + 0.75), 6);
  });

  it('where every weight underflows it falls back to bilinear', () => {
    const z = image(4, 2, [1, 1, 1e4, 1e4, 1, 1, 1e4, 1e4]);
    // Pixel 1: the right texel's weight exp(-1e5) is 0 but the left one's is 0.75: not an underflow.
    expect(bilateralUpsample(ao, z, 0.1)[1]).toBe(0);
    const lone = image(4, 2, [1, 5e3, 1, 1, 1, 1, 1, 1]);
    // Pixel 1 at z 5000 sees only texels at z 1: both weights underflow, so bilinear 0.25.
    expect(bilateralUpsample(ao, lone, 0.1)[1]).toBe(0.25);
  });
});
