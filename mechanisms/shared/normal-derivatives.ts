import type { DecodedTarget } from './decoded-target.js';
import { halfSpacing } from './material-formulas.js';

/**
 * WGSL's dpdx/dpdy are either fine or coarse, the implementation's choice: within each 2x2 quad,
 * fine differences the quad's pair on the pixel's own row (x) or column (y), coarse the pair on
 * the quad's first row or column for all four pixels.
 */
export type QuadDerivative = 'fine' | 'coarse';
export const QUAD_DERIVATIVES: readonly QuadDerivative[] = ['fine', 'coarse'];

/** The fit of a per-pixel check under each quad derivative (fine, coarse) and the one the adapter's derivatives match best. */
export function bestQuadFit(mask: Uint8Array, width: number, check: (i: number, x: number, y: number, mode: QuadDerivative) => number) {
  const fits = QUAD_DERIVATIVES.map((mode) => {
    let worst = Number.NEGATIVE_INFINITY;
    let pixels = 0;
    for (let i = 0; i < mask.length; i++) {
      if (!mask[i]) continue;
      worst = Math.max(worst, check(i, i % width, Math.floor(i / width), mode));
      pixels++;
    }
    return { mode, worst, pixels };
  });
  const best = fits.reduce((a, b) => (b.worst < a.worst ? b : a));
  const note = `${best.mode} 2x2-quad differences (the better fit: ${fits.map((f) => `${f.mode} ${f.worst.toPrecision(3)}`).join(', ')})`;
  return { ...best, note };
}

/**
 * Screen derivatives (d/dx, d/dy) of channel `c` of a readback at (x, y), as the quad takes them.
 * Readback rows run top-down as framebuffer rows do, so +y is one row down.
 */
export function quadDerivatives(t: DecodedTarget, x: number, y: number, c: number, mode: QuadDerivative): [number, number] {
  const at = (u: number, v: number) => t.data[(v * t.width + u) * t.channels + c]!;
  const [x0, y0] = [x & ~1, y & ~1];
  const [row, column] = mode === 'fine' ? [y, x] : [y0, x0];
  return [at(x0 + 1, row) - at(x0, row), at(column, y0 + 1) - at(column, y0)];
}

/**
 * The seed's derivative normal n = normalize(n_g - d_x h t - d_y h b) of a plate facing the
 * camera (n_g = +z, t = +x, b = +y in view space), from the height's screen differences (dhx
 * per pixel right, dhy per pixel down) and the pixel's size in world units (px, py).
 */
export function derivativeNormal(dhx: number, dhy: number, px: number, py: number): [number, number, number] {
  if (!(px > 0 && py > 0)) throw new RangeError(`pixel size must be positive, got ${px} x ${py}`);
  const [sx, sy] = [dhx / px, -dhy / py];
  const len = Math.hypot(sx, sy, 1);
  return [-sx / len, -sy / len, 1 / len];
}

/**
 * The seed's box statistic v = (|dNdx|^2 + |dNdy|^2) / 12 of a unit-normal readback at one pixel,
 * and the most that half-float rounding of the normal (each component within 2^-12 of its value,
 * |n_c| <= 1, so a difference within 2^-11) and of v itself moves it.
 */
export function boxVarianceAt(n: DecodedTarget, x: number, y: number, mode: QuadDerivative): { v: number; bound: number } {
  const delta = 2 ** -11;
  let v = 0;
  let widened = 0;
  for (let c = 0; c < 3; c++) {
    for (const d of quadDerivatives(n, x, y, c, mode)) {
      v += d * d;
      widened += (Math.abs(d) + delta) ** 2;
    }
  }
  v /= 12;
  return { v, bound: widened / 12 - v + halfSpacing(widened / 12) / 2 };
}
