/**
 * Pure error metrics between two equally sized linear-light images (test `a`, reference `b`).
 *
 * Conventions shared by every function here:
 * - Only colour is compared: channels 0..2 (RGB) when an image has 3 or more channels, channel 0 as
 *   grey when it has one; alpha and further channels are ignored. Two channels are ambiguous and rejected.
 * - A pixel with any non-finite compared value (NaN, ±Inf) in either image is left out and counted in
 *   `excludedNonFinite`, so one bad texel cannot turn a whole metric into NaN. With no pixel left,
 *   `value` is NaN and `pixels` is 0.
 * - Means are over pixels x compared channels.
 */

import { mulberry32, quantile } from '../stats/statistics.js';
import { assertSameShape, type FloatImage } from './image.js';

export interface MetricResult {
  value: number;
  /** Pixels that entered the metric (for ssim: window centres averaged). */
  pixels: number;
  /** Pixels left out because a compared value was NaN or ±Inf in either image. */
  excludedNonFinite: number;
}

/** Number of compared channels (3 for RGB, 1 for grey) after checking that the images match. */
function comparedChannels(a: FloatImage, b: FloatImage): number {
  assertSameShape(a, b);
  if (a.channels === 2) throw new RangeError('2-channel images are ambiguous: expected 1 (grey) or at least 3 (RGB) channels');
  return a.channels === 1 ? 1 : 3;
}

function pixelIsFinite(data: Float32Array, offset: number, nc: number): boolean {
  for (let c = 0; c < nc; c++) if (!Number.isFinite(data[offset + c] as number)) return false;
  return true;
}

/**
 * Visit every pixel whose compared values are finite in both images; `visit` gets the data offset
 * of the pixel (same in both images) and its index.
 */
function forEachFinitePixel(
  a: FloatImage,
  b: FloatImage,
  nc: number,
  visit: (offset: number, pixel: number) => void,
): { pixels: number; excludedNonFinite: number } {
  const n = a.width * a.height;
  let excludedNonFinite = 0;
  for (let p = 0; p < n; p++) {
    const o = p * a.channels;
    if (pixelIsFinite(a.data, o, nc) && pixelIsFinite(b.data, o, nc)) visit(o, p);
    else excludedNonFinite++;
  }
  return { pixels: n - excludedNonFinite, excludedNonFinite };
}

/** Mean over pixels x channels of f(a, b), NaN when no pixel is finite. */
function meanOverChannels(a: FloatImage, b: FloatImage, f: (x: number, y: number) => number): MetricResult {
  const nc = comparedChannels(a, b);
  // Plain double sums are safe here: float32 inputs are below 3.5e38, so even squared differences
  // (< 1.2e78) summed over billions of pixels stay far from the double overflow limit.
  let sum = 0;
  const counts = forEachFinitePixel(a, b, nc, (o) => {
    for (let c = 0; c < nc; c++) sum += f(a.data[o + c] as number, b.data[o + c] as number);
  });
  return { value: counts.pixels === 0 ? NaN : sum / (counts.pixels * nc), ...counts };
}

/** Mean squared error over pixels x channels (the basis of rmse and psnr). */
export function mse(a: FloatImage, b: FloatImage): MetricResult {
  return meanOverChannels(a, b, (x, y) => (x - y) * (x - y));
}

/** Root mean squared error. */
export function rmse(a: FloatImage, b: FloatImage): MetricResult {
  const r = mse(a, b);
  return { ...r, value: Math.sqrt(r.value) };
}

/**
 * Epsilon in the relative MSE denominator. 1e-2 follows pbrt's and Falcor's relMSE: it keeps
 * near-black reference pixels from dominating while leaving bright pixels (b^2 >> 0.01) relative.
 */
export const RELATIVE_MSE_EPSILON = 1e-2;

/** Relative MSE: mean of (a - b)^2 / (b^2 + 1e-2), with `b` the reference. Not symmetric in a and b. */
export function relativeMse(a: FloatImage, b: FloatImage): MetricResult {
  return meanOverChannels(a, b, (x, y) => ((x - y) * (x - y)) / (y * y + RELATIVE_MSE_EPSILON));
}

/**
 * Peak signal-to-noise ratio in dB, 10 log10(peak^2 / mse). Identical images (mse 0) give +Infinity,
 * the limit of the formula; no finite pixel gives NaN. The default peak 1 suits [0,1] colour; pass
 * the HDR white level for HDR data.
 */
export function psnr(a: FloatImage, b: FloatImage, peak = 1): MetricResult {
  if (!(Number.isFinite(peak) && peak > 0)) throw new RangeError(`psnr peak must be finite and positive, got ${peak}`);
  const r = mse(a, b);
  const value = r.pixels === 0 ? NaN : r.value === 0 ? Infinity : 10 * Math.log10((peak * peak) / r.value);
  return { ...r, value };
}

/** Largest |a - b| over pixels and channels. */
export function maxAbsError(a: FloatImage, b: FloatImage): MetricResult {
  const nc = comparedChannels(a, b);
  let max = 0;
  const counts = forEachFinitePixel(a, b, nc, (o) => {
    for (let c = 0; c < nc; c++) max = Math.max(max, Math.abs((a.data[o + c] as number) - (b.data[o + c] as number)));
  });
  return { value: counts.pixels === 0 ? NaN : max, ...counts };
}

/** Mean |a - b| over pixels and channels. */
export function meanAbsError(a: FloatImage, b: FloatImage): MetricResult {
  return meanOverChannels(a, b, (x, y) => Math.abs(x - y));
}

/** One-channel map of the per-pixel mean over channels of f(a, b); NaN marks excluded pixels. */
function perPixelMap(a: FloatImage, b: FloatImage, f: (x: number, y: number) => number): FloatImage {
  const nc = comparedChannels(a, b);
  const data = new Float32Array(a.width * a.height).fill(NaN);
  forEachFinitePixel(a, b, nc, (o, p) => {
    let s = 0;
    for (let c = 0; c < nc; c++) s += f(a.data[o + c] as number, b.data[o + c] as number);
    data[p] = s / nc;
  });
  return { width: a.width, height: a.height, channels: 1, data };
}

/** Per-pixel mean absolute RGB error (1 channel), NaN where a pixel was excluded. */
export function errorHeatmap(a: FloatImage, b: FloatImage): FloatImage {
  return perPixelMap(a, b, (x, y) => Math.abs(x - y));
}

/** Per-pixel mean squared RGB error (1 channel, NaN where excluded); its mean is mse(a, b). */
export function squaredErrorMap(a: FloatImage, b: FloatImage): FloatImage {
  return perPixelMap(a, b, (x, y) => (x - y) * (x - y));
}

/** Per-pixel relative squared error (1 channel, NaN where excluded); its mean is relativeMse(a, b). */
export function relativeSquaredErrorMap(a: FloatImage, b: FloatImage): FloatImage {
  return perPixelMap(a, b, (x, y) => ((x - y) * (x - y)) / (y * y + RELATIVE_MSE_EPSILON));
}

// ---------------------------------------------------------------------------------------------
// SSIM

/** sRGB OETF (IEC 61966-2-1) of a value already clamped to [0, 1]. */
function srgbEncode(v: number): number {
  return v <= 0.0031308 ? 12.92 * v : 1.055 * v ** (1 / 2.4) - 0.055;
}

function toneMap(v: number): number {
  return srgbEncode(Math.min(Math.max(v, 0), 1));
}

/** Display luma: each channel clamped and sRGB-encoded first, then Rec.709 weights (grey: the tone-mapped value). */
function displayLuma(img: FloatImage, nc: number, bad: Uint8Array): Float64Array {
  const n = img.width * img.height;
  const out = new Float64Array(n);
  for (let p = 0; p < n; p++) {
    if (bad[p]) continue; // stays 0; windows touching it are discarded anyway
    const o = p * img.channels;
    const d = img.data;
    out[p] =
      nc === 1
        ? toneMap(d[o] as number)
        : 0.2126 * toneMap(d[o] as number) + 0.7152 * toneMap(d[o + 1] as number) + 0.0722 * toneMap(d[o + 2] as number);
  }
  return out;
}

const SSIM_RADIUS = 5; // 11x11 window
const SSIM_SIGMA = 1.5;
const SSIM_C1 = (0.01 * 1) ** 2; // (K1 L)^2 with L = 1
const SSIM_C2 = (0.03 * 1) ** 2; // (K2 L)^2

const ssimWeights = (() => {
  const w = Array.from({ length: 2 * SSIM_RADIUS + 1 }, (_, i) => Math.exp(-((i - SSIM_RADIUS) ** 2) / (2 * SSIM_SIGMA ** 2)));
  const s = w.reduce((x, y) => x + y, 0);
  return w.map((v) => v / s);
})();

/** SSIM index at every usable window centre (NaN elsewhere), plus the counts behind it. */
function ssimIndex(a: FloatImage, b: FloatImage): { map: Float64Array; windows: number; excludedNonFinite: number } {
  const nc = comparedChannels(a, b);
  const { width: w, height: h } = a;
  const bad = new Uint8Array(w * h);
  let excludedNonFinite = 0;
  for (let p = 0; p < w * h; p++) {
    const o = p * a.channels;
    if (!(pixelIsFinite(a.data, o, nc) && pixelIsFinite(b.data, o, nc))) {
      bad[p] = 1;
      excludedNonFinite++;
    }
  }
  const ya = displayLuma(a, nc, bad);
  const yb = displayLuma(b, nc, bad);

  // Summed-area table of bad pixels: a window is usable when its box sum is 0.
  const sat = new Int32Array((w + 1) * (h + 1));
  for (let y = 0; y < h; y++) {
    let row = 0;
    for (let x = 0; x < w; x++) {
      row += bad[y * w + x] as number;
      sat[(y + 1) * (w + 1) + x + 1] = (sat[y * (w + 1) + x + 1] as number) + row;
    }
  }
  const badIn = (x0: number, y0: number, x1: number, y1: number): number =>
    (sat[y1 * (w + 1) + x1] as number) -
    (sat[y0 * (w + 1) + x1] as number) -
    (sat[y1 * (w + 1) + x0] as number) +
    (sat[y0 * (w + 1) + x0] as number);

  const r = SSIM_RADIUS;
  const vw = w - 2 * r;
  const map = new Float64Array(w * h).fill(NaN);
  if (vw < 1 || h - 2 * r < 1) return { map, windows: 0, excludedNonFinite };

  // Horizontal pass of the five moments over valid columns, for every row.
  const [ma, mb, maa, mbb, mab] = Array.from({ length: 5 }, () => new Float64Array(vw * h)) as [
    Float64Array,
    Float64Array,
    Float64Array,
    Float64Array,
    Float64Array,
  ];
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < vw; x++) {
      let sa = 0,
        sb = 0,
        saa = 0,
        sbb = 0,
        sab = 0;
      for (let k = 0; k <= 2 * r; k++) {
        const wk = ssimWeights[k] as number;
        const va = ya[y * w + x + k] as number;
        const vb = yb[y * w + x + k] as number;
        sa += wk * va;
        sb += wk * vb;
        // Products are formed before weighting so that swapping a and b gives bit-identical sums.
        saa += wk * (va * va);
        sbb += wk * (vb * vb);
        sab += wk * (va * vb);
      }
      const i = y * vw + x;
      ma[i] = sa;
      mb[i] = sb;
      maa[i] = saa;
      mbb[i] = sbb;
      mab[i] = sab;
    }
  }

  let windows = 0;
  for (let cy = r; cy < h - r; cy++) {
    for (let x = 0; x < vw; x++) {
      if (excludedNonFinite > 0 && badIn(x, cy - r, x + 2 * r + 1, cy + r + 1) > 0) continue;
      let mua = 0,
        mub = 0,
        eaa = 0,
        ebb = 0,
        eab = 0;
      for (let k = 0; k <= 2 * r; k++) {
        const wk = ssimWeights[k] as number;
        const i = (cy - r + k) * vw + x;
        mua += wk * (ma[i] as number);
        mub += wk * (mb[i] as number);
        eaa += wk * (maa[i] as number);
        ebb += wk * (mbb[i] as number);
        eab += wk * (mab[i] as number);
      }
      // E[x^2] - mu^2 can round slightly negative on flat windows; the true variance is >= 0.
      const va = Math.max(0, eaa - mua * mua);
      const vb = Math.max(0, ebb - mub * mub);
      const cov = eab - mua * mub;
      const s = ((2 * (mua * mub) + SSIM_C1) * (2 * cov + SSIM_C2)) / ((mua * mua + mub * mub + SSIM_C1) * (va + vb + SSIM_C2));
      // Rounding can also leave |cov| a few ulps above sqrt(va vb); keep the index in its [-1, 1] range.
      map[cy * w + x + r] = Math.min(1, Math.max(-1, s));
      windows++;
    }
  }
  return { map, windows, excludedNonFinite };
}

/**
 * Mean SSIM (Wang et al. 2004) of the display luma of a and b: 11x11 Gaussian window (sigma 1.5,
 * normalised), K1 = 0.01, K2 = 0.03, L = 1. Only windows lying wholly inside the image and free of
 * non-finite pixels count (MATLAB's 'valid' filtering), so images smaller than 11x11 give NaN with
 * pixels 0. Identical images give exactly 1. Symmetric in a and b.
 */
export function ssim(a: FloatImage, b: FloatImage): MetricResult {
  const { map, windows, excludedNonFinite } = ssimIndex(a, b);
  let sum = 0;
  for (const v of map) if (!Number.isNaN(v)) sum += v;
  return { value: windows === 0 ? NaN : sum / windows, pixels: windows, excludedNonFinite };
}

/**
 * Per-window SSIM index placed at each window centre (1 channel), NaN within 5 px of the border and
 * wherever a window touches a non-finite pixel; its mean over finite values is ssim(a, b). For a
 * tile bootstrap of 1 - SSIM, map v to 1 - v.
 */
export function ssimMap(a: FloatImage, b: FloatImage): FloatImage {
  const { map } = ssimIndex(a, b);
  return { width: a.width, height: a.height, channels: 1, data: Float32Array.from(map) };
}

// ---------------------------------------------------------------------------------------------
// Tile bootstrap

/** A per-pixel error map (1 channel, NaN or ±Inf where a pixel has no value), e.g. squaredErrorMap. */
export type PixelErrorMap = (a: FloatImage, b: FloatImage) => FloatImage;

export interface TileBootstrapOptions {
  /** Tile edge in pixels; edge tiles may be smaller. */
  tile: number;
  /** Bootstrap replicates (default 2000, as bootstrapCi). */
  iterations?: number;
  seed: number;
  /** Two-sided confidence level (default 0.95). */
  confidence?: number;
}

export interface TileBootstrapCi {
  /** Mean of the map over all finite pixels. */
  estimate: number;
  low: number;
  high: number;
  confidence: number;
  iterations: number;
  /** Tiles with at least one finite map value (the resampling units). */
  tiles: number;
  /** Map pixels with a finite value. */
  pixels: number;
  /** Map pixels without one: excluded input pixels, and for ssimMap also the 5-pixel border. */
  excludedNonFinite: number;
}

/**
 * Percentile-bootstrap CI of the image mean of a per-pixel metric, resampling whole tiles with
 * replacement (mulberry32(seed)). Errors in rendered images are spatially correlated, so tiles,
 * not pixels, are the roughly independent units; resampling pixels would understate the spread.
 * Each replicate is the ratio sum(values) / sum(counts) over the drawn tiles, which weights
 * partial edge tiles and tiles with excluded pixels by what they contain. For rmse or psnr, map
 * the mse bounds through the (monotone) transform.
 */
export function tileBootstrap(a: FloatImage, b: FloatImage, metric: PixelErrorMap, opts: TileBootstrapOptions): TileBootstrapCi {
  const { tile, seed } = opts;
  const iterations = opts.iterations ?? 2000;
  const confidence = opts.confidence ?? 0.95;
  if (!Number.isInteger(tile) || tile < 1) throw new RangeError(`tile must be a positive integer, got ${tile}`);
  if (!Number.isInteger(iterations) || iterations < 1) throw new RangeError(`iterations must be an integer >= 1, got ${iterations}`);
  if (!(confidence > 0 && confidence < 1)) throw new RangeError(`confidence must be in (0, 1), got ${confidence}`);
  assertSameShape(a, b);
  const map = metric(a, b);
  if (map.width !== a.width || map.height !== a.height || map.channels !== 1 || map.data.length !== a.width * a.height) {
    throw new RangeError(`metric must return a ${a.width}x${a.height} single-channel map, got ${map.width}x${map.height}x${map.channels}`);
  }

  const tx = Math.ceil(a.width / tile);
  const ty = Math.ceil(a.height / tile);
  const sums: number[] = [];
  const counts: number[] = [];
  let excludedNonFinite = 0;
  for (let j = 0; j < ty; j++) {
    for (let i = 0; i < tx; i++) {
      let s = 0;
      let n = 0;
      for (let y = j * tile; y < Math.min((j + 1) * tile, a.height); y++) {
        for (let x = i * tile; x < Math.min((i + 1) * tile, a.width); x++) {
          const v = map.data[y * a.width + x] as number;
          if (Number.isFinite(v)) {
            s += v;
            n++;
          } else excludedNonFinite++;
        }
      }
      if (n > 0) {
        sums.push(s);
        counts.push(n);
      }
    }
  }
  const pixels = counts.reduce((x, y) => x + y, 0);
  const base = { confidence, iterations, tiles: sums.length, pixels, excludedNonFinite };
  if (pixels === 0) return { ...base, estimate: NaN, low: NaN, high: NaN };
  const estimate = sums.reduce((x, y) => x + y, 0) / pixels;

  const rand = mulberry32(seed);
  const k = sums.length;
  const replicates = new Array<number>(iterations);
  for (let r = 0; r < iterations; r++) {
    let s = 0;
    let n = 0;
    for (let t = 0; t < k; t++) {
      const pick = Math.floor(rand() * k);
      s += sums[pick] as number;
      n += counts[pick] as number;
    }
    replicates[r] = s / n;
  }
  const alpha = (1 - confidence) / 2;
  return { ...base, estimate, low: quantile(replicates, alpha), high: quantile(replicates, 1 - alpha) };
}
