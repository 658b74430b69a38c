/**
 * Whether an effect is legible without its bloom, and whether the bloom only expands the structure
 * the raw effect already has. Inputs are per-pixel luminances of one W x H frame without bloom
 * (raw), with bloom (bloomed) and without the effect at all (base). The effect is read as its
 * log contrast ln(frame / base) (Weber-Fechner: equal luminance ratios look equally different),
 * both luminances floored at 1e-6.
 */
export interface BloomLegibility {
  /**
   * The structure term of SSIM (Wang et al. 2004), sigma_xy / (sigma_x sigma_y), of the raw and the
   * bloomed effect over 7 x 7 windows every 3 pixels, averaged with the bloomed effect's window
   * variance as weight: 1 when the bloom follows the raw effect's structure everywhere it adds
   * any; 0 in a window where the raw effect is flat. NaN when the bloomed effect is flat everywhere.
   */
  structure: number;
  /** The raw effect's peak log contrast over the bloomed effect's: how visible its strongest feature is without bloom; NaN when the bloomed effect brightens nothing. */
  peakRatio: number;
}

/** Window half-size and stride of the structure term, in pixels. */
const RADIUS = 3;
const FLOOR = 1e-6;

export function bloomLegibility(
  raw: ArrayLike<number>,
  bloomed: ArrayLike<number>,
  base: ArrayLike<number>,
  width: number,
): BloomLegibility {
  const n = raw.length;
  if (bloomed.length !== n || base.length !== n || !(width >= 1) || n % width)
    throw new RangeError('raw, bloomed and base need one value per pixel of a width-wide frame each');
  const contrast = (frame: ArrayLike<number>) =>
    Float64Array.from({ length: n }, (_, i) => Math.log(Math.max(frame[i]!, FLOOR) / Math.max(base[i]!, FLOOR)));
  const x = contrast(raw);
  const y = contrast(bloomed);
  const peak = (v: Float64Array) => v.reduce((m, c) => Math.max(m, c), 0);
  const bloomedPeak = peak(y);
  return { structure: structureTerm(x, y, width), peakRatio: bloomedPeak > 0 ? peak(x) / bloomedPeak : Number.NaN };
}

function structureTerm(x: Float64Array, y: Float64Array, width: number): number {
  const height = x.length / width;
  const r = Math.min(RADIUS, Math.floor((Math.min(width, height) - 1) / 2));
  let weighted = 0;
  let weights = 0;
  for (let cy = r; cy < height - r; cy += Math.max(r, 1))
    for (let cx = r; cx < width - r; cx += Math.max(r, 1)) {
      let mx = 0;
      let my = 0;
      const count = (2 * r + 1) ** 2;
      for (let j = -r; j <= r; j++)
        for (let i = -r; i <= r; i++) {
          mx += x[(cy + j) * width + cx + i]!;
          my += y[(cy + j) * width + cx + i]!;
        }
      mx /= count;
      my /= count;
      let sxy = 0;
      let sxx = 0;
      let syy = 0;
      for (let j = -r; j <= r; j++)
        for (let i = -r; i <= r; i++) {
          const dx = x[(cy + j) * width + cx + i]! - mx;
          const dy = y[(cy + j) * width + cx + i]! - my;
          sxy += dx * dy;
          sxx += dx * dx;
          syy += dy * dy;
        }
      if (!(syy > 0)) continue;
      weighted += sxx > 0 ? (sxy / Math.sqrt(sxx * syy)) * syy : 0;
      weights += syy;
    }
  return weights > 0 ? weighted / weights : Number.NaN;
}
