/** The four reduced-scale texels around a full-resolution pixel, as offsets from the lower-left one. */
export const BILATERAL_TAPS = [
  [0, 0],
  [1, 0],
  [0, 1],
  [1, 1],
] as const;

/** Below this summed weight every tap underflowed: the page and this mirror fall back to bilinear. */
const UNDERFLOW = 1e-30;

export interface ScalarImage {
  width: number;
  height: number;
  values: Float32Array;
}

/**
 * The seed's bilateral upsampling w = w_spatial * exp(-|z - z_c| / sigma_z), computed on the CPU
 * from the reduced-scale AO target and the full-resolution view distances, with the page's texel
 * mapping (`page/upsample.ts`): pixel (x, y) reads the texels around h = (p + 0.5) * r - 0.5
 * (r = reduced / full size), each texel's depth from full-resolution texel floor((t + 0.5) / r).
 */
export function bilateralUpsample(ao: ScalarImage, viewZ: ScalarImage, sigmaZ: number): Float32Array {
  const out = new Float32Array(viewZ.width * viewZ.height);
  const rx = ao.width / viewZ.width;
  const ry = ao.height / viewZ.height;
  const z = (px: number, py: number) => viewZ.values[py * viewZ.width + px]!;
  for (let y = 0; y < viewZ.height; y++)
    for (let x = 0; x < viewZ.width; x++) {
      const hx = (x + 0.5) * rx - 0.5;
      const hy = (y + 0.5) * ry - 0.5;
      const x0 = Math.floor(hx);
      const y0 = Math.floor(hy);
      const fx = hx - x0;
      const fy = hy - y0;
      const zc = z(x, y);
      let weighted = 0;
      let weights = 0;
      let bilinear = 0;
      for (const [dx, dy] of BILATERAL_TAPS) {
        const tx = Math.min(Math.max(x0 + dx, 0), ao.width - 1);
        const ty = Math.min(Math.max(y0 + dy, 0), ao.height - 1);
        const a = ao.values[ty * ao.width + tx]!;
        const spatial = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy);
        const px = Math.min(Math.floor((tx + 0.5) / rx), viewZ.width - 1);
        const py = Math.min(Math.floor((ty + 0.5) / ry), viewZ.height - 1);
        const w = spatial * Math.exp(-Math.abs(z(px, py) - zc) / sigmaZ);
        weighted += w * a;
        weights += w;
        bilinear += spatial * a;
      }
      out[y * viewZ.width + x] = weights > UNDERFLOW ? weighted / weights : bilinear;
    }
  return out;
}
