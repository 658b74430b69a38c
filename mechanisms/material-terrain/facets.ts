import { halfSpacing } from '../shared/material-formulas.js';

/**
 * Facets of three's PlaneGeometry as a top-down orthographic view of the whole plate rasterizes
 * them: a grid of `segments` cells per side, each split along its bottom-left to top-right diagonal
 * into a top-left and a bottom-right triangle. Pure, so the facet a pixel belongs to and the plane
 * of its displaced surface follow from the pixel grid alone.
 */

/** The triangle of the pixel (x, y) of a `size` x `size` view (rows top-down), or null on a diagonal (the fill rule decides). */
export function facetOf(x: number, y: number, size: number, segments: number): string | null {
  const cell = size / segments;
  const [cx, cy] = [Math.floor((x + 0.5) / cell), Math.floor((y + 0.5) / cell)];
  const [u, v] = [(x + 0.5) / cell - cx, (y + 0.5) / cell - cy];
  if (Math.abs(u + v - 1) < 1e-9) return null;
  return `${cx},${cy},${u + v < 1 ? 'upper' : 'lower'}`;
}

export interface FacetPlane {
  /** Slope of the surface per unit x and per unit y. */
  slope: [number, number];
  /** The most half-float rounding of the heights (half their spacing each) moves either slope. */
  bound: number;
}

/**
 * Least-squares plane s = a + b x + c y through points (x, y, s), s read back in half float; null
 * when the points do not span a plane. b and c are linear in the s_i (weights M^-1 (dx_i, dy_i) of
 * the centred coordinates), so their rounding error is at most the sum of |weight| times half a spacing.
 */
export function fitFacetPlane(points: readonly [number, number, number][]): FacetPlane | null {
  if (points.length < 3) return null;
  const mean = (k: 0 | 1) => points.reduce((s, p) => s + p[k], 0) / points.length;
  const [mx, my] = [mean(0), mean(1)];
  let [sxx, sxy, syy] = [0, 0, 0];
  for (const [x, y] of points) {
    sxx += (x - mx) ** 2;
    sxy += (x - mx) * (y - my);
    syy += (y - my) ** 2;
  }
  const det = sxx * syy - sxy * sxy;
  if (!(Math.abs(det) > 1e-12 * Math.max(sxx * syy, 1e-300))) return null;
  let [b, c, bound] = [0, 0, 0];
  for (const [x, y, s] of points) {
    const wb = (syy * (x - mx) - sxy * (y - my)) / det;
    const wc = (sxx * (y - my) - sxy * (x - mx)) / det;
    b += wb * s;
    c += wc * s;
    bound += (Math.abs(wb) + Math.abs(wc)) * (halfSpacing(s) / 2);
  }
  return { slope: [b, c], bound };
}
