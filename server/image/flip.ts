/**
 * NVIDIA FLIP image difference (Andersson et al. 2020, "FLIP: A Difference Evaluator for Alternating
 * Images") and HDR-FLIP (Andersson et al. 2021, "Visualizing Errors in Rendered High Dynamic Range
 * Images"), following the reference implementation (flip-evaluator 1.7, FLIP.h) step for step so
 * that results match it to float32 rounding: same constants, separable filters, clamp-to-edge
 * borders, automatic exposure range and colour-difference remapping.
 *
 * Input convention: both functions take LINEAR RGB (our readbacks). flip-evaluator's LDR pipeline is
 * linear too (FLIP.h converts linear RGB straight to YCxCz); its Python/CLI front ends merely decode
 * sRGB files to linear first. So ldrFlip(linear) equals flip_evaluator.evaluate(linear, "LDR",
 * inputsRGB=False), or evaluate(srgbEncode(linear), "LDR", inputsRGB=True) up to rounding; an sRGB
 * image must be decoded to linear before it is passed here. Images with 1 channel are treated as
 * grey (R = G = B); channels past the third (alpha) are ignored.
 */
import { assertSameShape, type FloatImage } from './image.js';

// Constants of FLIP.h (FLIPConstants, GaussianConstants).
const QC = 0.7; // exponent on the HyAB colour difference
const PC = 0.4; // fraction of cmax below which errors map to [0, PT]
const PT = 0.95;
const W = 0.082; // feature filter width in degrees
const QF = 0.5; // exponent on the feature difference
const CSF = {
  // Contrast sensitivity Gaussians per opponent channel: Y, Cx, and Cz (a sum of two Gaussians).
  a1: [1, 1, 34.1],
  b1: [0.0047, 0.0053, 0.04],
  a2: [0, 0, 13.5],
  b2: [1e-5, 1e-5, 0.025],
} as const;

const ILLUMINANT = [0.950428545, 1, 1.088900371] as const; // D65 white in XYZ
const INV_ILLUMINANT = [1.052156925, 1, 0.91835767] as const;

/** Pixels per degree of visual angle for a viewer `distance` metres from a display `widthMetres` wide showing `widthPixels`. */
export function pixelsPerDegree(distance: number, widthPixels: number, widthMetres: number): number {
  return distance * (widthPixels / widthMetres) * (Math.PI / 180);
}

/** FLIP's default: 0.7 m from a 0.7 m wide 3840-pixel monitor, about 67.02 PPD. */
export const DEFAULT_PIXELS_PER_DEGREE = pixelsPerDegree(0.7, 3840, 0.7);

export type FlipTonemapper = 'aces' | 'hable' | 'reinhard';

// Rational tone curves (c^2 t0 + c t1 + t2) / (c^2 t3 + c t4 + t5); Reinhard's entry is used only for
// the exposure range (its tone map scales by luminance instead). ACES carries a 0.6 pre-exposure cancellation.
const TONE_COEFFICIENTS: Record<FlipTonemapper, readonly [number, number, number, number, number, number]> = {
  reinhard: [0, 1, 0, 0, 1, 1],
  aces: [0.6 * 0.6 * 2.51, 0.6 * 0.03, 0, 0.6 * 0.6 * 2.43, 0.6 * 0.59, 0.14],
  hable: [0.231683, 0.013791, 0, 0.18, 0.3, 0.018],
};

export interface FlipResult {
  /** Mean of errorMap over all pixels. */
  meanFlip: number;
  /** Per-pixel FLIP in [0, 1], 1 channel, row 0 = top. */
  errorMap: FloatImage;
}

export interface HdrFlipResult extends FlipResult {
  /** Exposure range and count actually used (computed from the reference unless given). */
  startExposure: number;
  stopExposure: number;
  numExposures: number;
  tonemapper: FlipTonemapper;
}

/** Planar linear RGB, as FLIP works on whole channels. */
interface Planes {
  w: number;
  h: number;
  r: Float64Array;
  g: Float64Array;
  b: Float64Array;
}

/** Copy RGB (or grey) into planes; FLIP is undefined on NaN/Inf, so any non-finite pixel is an error. */
function toPlanes(img: FloatImage, name: string): Planes {
  if (img.channels === 2) throw new RangeError(`${name}: 2-channel images are ambiguous: expected 1 (grey) or at least 3 (RGB) channels`);
  const n = img.width * img.height;
  const planes = { w: img.width, h: img.height, r: new Float64Array(n), g: new Float64Array(n), b: new Float64Array(n) };
  const grey = img.channels === 1;
  let nonFinite = 0;
  for (let p = 0; p < n; p++) {
    const o = p * img.channels;
    const r = img.data[o] as number;
    const g = grey ? r : (img.data[o + 1] as number);
    const b = grey ? r : (img.data[o + 2] as number);
    if (!(Number.isFinite(r) && Number.isFinite(g) && Number.isFinite(b))) nonFinite++;
    planes.r[p] = r;
    planes.g[p] = g;
    planes.b[p] = b;
  }
  if (nonFinite > 0) {
    throw new RangeError(`${name} has ${nonFinite} non-finite pixel(s); FLIP is undefined there, filter them out first`);
  }
  return planes;
}

function clampPlanes(p: Planes, lo: number, hi: number): void {
  for (const c of [p.r, p.g, p.b]) for (let i = 0; i < c.length; i++) c[i] = Math.min(Math.max(c[i] as number, lo), hi);
}

function linearRgbToXyz(r: number, g: number, b: number): [number, number, number] {
  return [
    (10135552 / 24577794) * r + (8788810 / 24577794) * g + (4435075 / 24577794) * b,
    (2613072 / 12288897) * r + (8788810 / 12288897) * g + (887015 / 12288897) * b,
    (1425312 / 73733382) * r + (8788810 / 73733382) * g + (70074185 / 73733382) * b,
  ];
}

function xyzToLinearRgb(x: number, y: number, z: number): [number, number, number] {
  return [
    3.241003275 * x - 1.537398934 * y - 0.498615861 * z,
    -0.969224334 * x + 1.875930071 * y + 0.041554224 * z,
    0.055639423 * x - 0.204011202 * y + 1.057148933 * z,
  ];
}

function xyzToCieLab(x: number, y: number, z: number): [number, number, number] {
  const delta = 6 / 29;
  const f = (t: number): number => (t > delta ** 3 ? Math.cbrt(t) : t / (3 * delta * delta) + 4 / 29);
  const fx = f(x * INV_ILLUMINANT[0]);
  const fy = f(y * INV_ILLUMINANT[1]);
  const fz = f(z * INV_ILLUMINANT[2]);
  return [116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)];
}

/** Hunt effect: chroma is perceived weaker at low lightness, so scale a and b by L/100. */
function huntLab([l, a, b]: [number, number, number]): [number, number, number] {
  return [l, 0.01 * l * a, 0.01 * l * b];
}

/** HyAB distance: city-block on L, Euclidean on (a, b), better than Euclidean for large differences. */
function hyab(p: [number, number, number], q: [number, number, number]): number {
  return Math.abs(p[0] - q[0]) + Math.hypot(p[1] - q[1], p[2] - q[2]);
}

/** Largest colour difference FLIP expects (pure green vs pure blue), after the qc exponent. */
const CMAX = hyab(huntLab(xyzToCieLab(...linearRgbToXyz(0, 1, 0))), huntLab(xyzToCieLab(...linearRgbToXyz(0, 0, 1)))) ** QC;

/** Opponent YCxCz planes (a linearised CIELab) from linear RGB. */
function toYCxCz(p: Planes): [Float64Array, Float64Array, Float64Array] {
  const n = p.w * p.h;
  const Y = new Float64Array(n);
  const Cx = new Float64Array(n);
  const Cz = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    const [x, y, z] = linearRgbToXyz(p.r[i] as number, p.g[i] as number, p.b[i] as number);
    const xn = x * INV_ILLUMINANT[0];
    const yn = y * INV_ILLUMINANT[1];
    const zn = z * INV_ILLUMINANT[2];
    Y[i] = 116 * yn - 16;
    Cx[i] = 500 * (xn - yn);
    Cz[i] = 200 * (yn - zn);
  }
  return [Y, Cx, Cz];
}

/**
 * 1D CSF kernels. The 2D CSF Gaussians are separable; the Cz filter is a sum of two, so it is
 * applied as two separable passes whose results are added (FLIP's separatedConvolutions.pdf).
 */
function spatialFilters(ppd: number): { y: Float64Array; cx: Float64Array; cz1: Float64Array; cz2: Float64Array } {
  const maxB = Math.max(...CSF.b1, ...CSF.b2);
  const radius = Math.ceil(3 * Math.sqrt(maxB / (2 * Math.PI * Math.PI)) * ppd);
  const width = 2 * radius + 1;
  const gauss = (x2: number, a: number, b: number): number => a * Math.sqrt(Math.PI / b) * Math.exp((-Math.PI * Math.PI * x2) / b);
  const gaussSqrt = (x2: number, a: number, b: number): number =>
    Math.sqrt(a * Math.sqrt(Math.PI / b)) * Math.exp((-Math.PI * Math.PI * x2) / b);
  const y = new Float64Array(width);
  const cx = new Float64Array(width);
  const cz1 = new Float64Array(width);
  const cz2 = new Float64Array(width);
  for (let i = 0; i < width; i++) {
    const d = (i - radius) / ppd; // degrees
    const x2 = d * d;
    y[i] = gauss(x2, CSF.a1[0], CSF.b1[0]);
    cx[i] = gauss(x2, CSF.a1[1], CSF.b1[1]);
    cz1[i] = gaussSqrt(x2, CSF.a1[2], CSF.b1[2]);
    cz2[i] = gaussSqrt(x2, CSF.a2[2], CSF.b2[2]);
  }
  const sum = (k: Float64Array): number => k.reduce((s, v) => s + v, 0);
  const sy = sum(y);
  const scx = sum(cx);
  // Both Cz kernels share one factor so that the summed 2D filter (k1 k1^T + k2 k2^T) has unit sum.
  const scz = Math.hypot(sum(cz1), sum(cz2));
  for (let i = 0; i < width; i++) {
    y[i] = (y[i] as number) / sy;
    cx[i] = (cx[i] as number) / scx;
    cz1[i] = (cz1[i] as number) / scz;
    cz2[i] = (cz2[i] as number) / scz;
  }
  return { y, cx, cz1, cz2 };
}

/** Gaussian and its 1st/2nd derivatives (std dev 0.5 w ppd); derivative lobes normalised to +1 and -1. */
function featureFilters(ppd: number): { g: Float64Array; dg: Float64Array; ddg: Float64Array } {
  const sd = 0.5 * W * ppd;
  const radius = Math.ceil(3 * sd);
  const width = 2 * radius + 1;
  const g = new Float64Array(width);
  const dg = new Float64Array(width);
  const ddg = new Float64Array(width);
  let gSum = 0,
    dgPos = 0,
    dgNeg = 0,
    ddgPos = 0,
    ddgNeg = 0;
  for (let i = 0; i < width; i++) {
    const x = i - radius;
    const gi = Math.exp(-(x * x) / (2 * sd * sd));
    const dgi = -x * gi;
    const ddgi = ((x * x) / (sd * sd) - 1) * gi;
    g[i] = gi;
    dg[i] = dgi;
    ddg[i] = ddgi;
    gSum += gi;
    if (dgi > 0) dgPos += dgi;
    else dgNeg -= dgi;
    if (ddgi > 0) ddgPos += ddgi;
    else ddgNeg -= ddgi;
  }
  for (let i = 0; i < width; i++) {
    g[i] = (g[i] as number) / gSum;
    dg[i] = (dg[i] as number) / ((dg[i] as number) > 0 ? dgPos : dgNeg);
    ddg[i] = (ddg[i] as number) / ((ddg[i] as number) > 0 ? ddgPos : ddgNeg);
  }
  return { g, dg, ddg };
}

/** Convolve rows with `kernel`, replicating edge pixels as the reference does (clamp-to-edge). */
function filterX(src: Float64Array, w: number, h: number, kernel: Float64Array): Float64Array {
  const r = (kernel.length - 1) / 2;
  const out = new Float64Array(w * h);
  for (let y = 0; y < h; y++) {
    const row = y * w;
    for (let x = 0; x < w; x++) {
      let s = 0;
      if (x >= r && x + r < w) {
        // Interior: no clamping needed (most pixels, so worth the branch).
        for (let k = 0; k < kernel.length; k++) s += (kernel[k] as number) * (src[row + x - r + k] as number);
      } else {
        for (let k = -r; k <= r; k++) s += (kernel[k + r] as number) * (src[row + Math.min(Math.max(x + k, 0), w - 1)] as number);
      }
      out[row + x] = s;
    }
  }
  return out;
}

/** Convolve columns with `kernel`, clamp-to-edge; accumulates whole rows so memory is read in order. */
function filterY(src: Float64Array, w: number, h: number, kernel: Float64Array): Float64Array {
  const r = (kernel.length - 1) / 2;
  const out = new Float64Array(w * h);
  for (let y = 0; y < h; y++) {
    const dst = y * w;
    for (let k = -r; k <= r; k++) {
      const wk = kernel[k + r] as number;
      const from = Math.min(Math.max(y + k, 0), h - 1) * w;
      for (let x = 0; x < w; x++) out[dst + x] = (out[dst + x] as number) + wk * (src[from + x] as number);
    }
  }
  return out;
}

/** CSF-filtered YCxCz planes of one image. */
function filteredYCxCz(ycxcz: [Float64Array, Float64Array, Float64Array], w: number, h: number, f: ReturnType<typeof spatialFilters>) {
  const [Y, Cx, Cz] = ycxcz;
  const sep = (src: Float64Array, k: Float64Array): Float64Array => filterY(filterX(src, w, h, k), w, h, k);
  const cz1 = sep(Cz, f.cz1);
  const cz2 = sep(Cz, f.cz2);
  for (let i = 0; i < cz1.length; i++) cz1[i] = (cz1[i] as number) + (cz2[i] as number);
  return [sep(Y, f.y), sep(Cx, f.cx), cz1] as const;
}

/** Filtered YCxCz pixel -> clamped linear RGB -> Hunt-adjusted CIELab. */
function perceivedLab(Y: number, Cx: number, Cz: number): [number, number, number] {
  const yy = (Y + 16) / 116;
  const [r, g, b] = xyzToLinearRgb((yy + Cx / 500) * ILLUMINANT[0], yy * ILLUMINANT[1], (yy - Cz / 200) * ILLUMINANT[2]);
  const c = (v: number): number => Math.min(Math.max(v, 0), 1); // filtering can leave the RGB gamut
  return huntLab(xyzToCieLab(...linearRgbToXyz(c(r), c(g), c(b))));
}

/** Edge and point strengths of the normalised Y plane. */
function features(
  Y: Float64Array,
  w: number,
  h: number,
  f: ReturnType<typeof featureFilters>,
): { edge: Float64Array; point: Float64Array } {
  const yn = Y.map((v) => (v + 16) / 116); // to [0, 1]
  const gx = filterX(yn, w, h, f.g);
  const dx = filterY(filterX(yn, w, h, f.dg), w, h, f.g);
  const ddx = filterY(filterX(yn, w, h, f.ddg), w, h, f.g);
  const dy = filterY(gx, w, h, f.dg);
  const ddy = filterY(gx, w, h, f.ddg);
  const edge = new Float64Array(w * h);
  const point = new Float64Array(w * h);
  for (let i = 0; i < w * h; i++) {
    edge[i] = Math.hypot(dx[i] as number, dy[i] as number);
    point[i] = Math.hypot(ddx[i] as number, ddy[i] as number);
  }
  return { edge, point };
}

/** The LDR-FLIP map of two linear RGB images already clamped to [0, 1]. */
function ldrFlipMap(ref: Planes, test: Planes, ppd: number): Float64Array {
  const { w, h } = ref;
  const refYcc = toYCxCz(ref);
  const testYcc = toYCxCz(test);

  const sf = spatialFilters(ppd);
  const [rY, rCx, rCz] = filteredYCxCz(refYcc, w, h, sf);
  const [tY, tCx, tCz] = filteredYCxCz(testYcc, w, h, sf);

  const ff = featureFilters(ppd);
  const rf = features(refYcc[0], w, h, ff);
  const tf = features(testYcc[0], w, h, ff);

  const pccmax = PC * CMAX;
  const out = new Float64Array(w * h);
  for (let i = 0; i < w * h; i++) {
    const labR = perceivedLab(rY[i] as number, rCx[i] as number, rCz[i] as number);
    const labT = perceivedLab(tY[i] as number, tCx[i] as number, tCz[i] as number);
    let colour = hyab(labR, labT) ** QC;
    // Small differences spread over [0, PT]; the rest are compressed into (PT, 1].
    colour = colour < pccmax ? (colour * PT) / pccmax : PT + ((colour - pccmax) / (CMAX - pccmax)) * (1 - PT);

    const edgeDiff = Math.abs((rf.edge[i] as number) - (tf.edge[i] as number));
    const pointDiff = Math.abs((rf.point[i] as number) - (tf.point[i] as number));
    const feature = (Math.max(edgeDiff, pointDiff) / Math.SQRT2) ** QF;
    // Feature differences raise the colour error towards 1 (an exponent below 1).
    out[i] = colour ** (1 - feature);
  }
  return out;
}

function checkPpd(ppd: number): void {
  if (!(Number.isFinite(ppd) && ppd > 0)) throw new RangeError(`pixelsPerDegree must be finite and positive, got ${ppd}`);
}

function result(map: Float64Array, w: number, h: number): FlipResult {
  let sum = 0;
  for (const v of map) sum += v;
  return { meanFlip: sum / map.length, errorMap: { width: w, height: h, channels: 1, data: Float32Array.from(map) } };
}

/**
 * LDR-FLIP of `test` against `reference`, both linear RGB (see the module comment); values are
 * clamped to [0, 1] first, as the reference does. Throws a RangeError on shape mismatch or on any
 * non-finite pixel.
 */
export function ldrFlip(reference: FloatImage, test: FloatImage, opts: { pixelsPerDegree?: number } = {}): FlipResult {
  const ppd = opts.pixelsPerDegree ?? DEFAULT_PIXELS_PER_DEGREE;
  checkPpd(ppd);
  assertSameShape(reference, test);
  const ref = toPlanes(reference, 'reference');
  const tst = toPlanes(test, 'test');
  clampPlanes(ref, 0, 1);
  clampPlanes(tst, 0, 1);
  return result(ldrFlipMap(ref, tst, ppd), ref.w, ref.h);
}

export interface HdrFlipOptions {
  pixelsPerDegree?: number;
  /** Exposure range in stops; each bound left out is computed from the reference as FLIP does. */
  startExposure?: number;
  stopExposure?: number;
  /** Number of exposures; default max(2, ceil(stop - start)). */
  numExposures?: number;
  tonemapper?: FlipTonemapper;
}

function luminance(r: number, g: number, b: number): number {
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

/**
 * HDR-FLIP's automatic exposure range: start exposes the brightest reference luminance, stop the
 * median, to the input that the tone curve maps to 0.85.
 */
function autoExposures(ref: Planes, tm: FlipTonemapper): { start: number; stop: number } {
  const tc = TONE_COEFFICIENTS[tm];
  const t = 0.85;
  const a = tc[0] - t * tc[3];
  const b = tc[1] - t * tc[4];
  const c = tc[2] - t * tc[5];
  let xMax: number;
  if (a === 0) xMax = -c / b;
  else {
    const d1 = -0.5 * (b / a);
    xMax = d1 + Math.sqrt(d1 * d1 - c / a);
  }
  const n = ref.w * ref.h;
  const lum = new Float64Array(n);
  let yMax = -Infinity;
  for (let i = 0; i < n; i++) {
    lum[i] = luminance(ref.r[i] as number, ref.g[i] as number, ref.b[i] as number);
    yMax = Math.max(yMax, lum[i] as number);
  }
  lum.sort();
  // Element n/2 of the sorted list, as std::nth_element at size/2 (the upper median for even n);
  // floored at float epsilon so a mostly black reference still gives a finite stop exposure.
  const yMedian = Math.max(lum[Math.floor(n / 2)] as number, 2 ** -23);
  return { start: Math.log2(xMax / yMax), stop: Math.log2(xMax / yMedian) };
}

function toneMap(p: Planes, tm: FlipTonemapper): void {
  const n = p.w * p.h;
  if (tm === 'reinhard') {
    for (let i = 0; i < n; i++) {
      const f = 1 / (1 + luminance(p.r[i] as number, p.g[i] as number, p.b[i] as number));
      p.r[i] = (p.r[i] as number) * f;
      p.g[i] = (p.g[i] as number) * f;
      p.b[i] = (p.b[i] as number) * f;
    }
    return;
  }
  const tc = TONE_COEFFICIENTS[tm];
  const curve = (x: number): number => (x * x * tc[0] + x * tc[1] + tc[2]) / (x * x * tc[3] + x * tc[4] + tc[5]);
  for (const c of [p.r, p.g, p.b]) for (let i = 0; i < n; i++) c[i] = curve(c[i] as number);
}

/**
 * HDR-FLIP: LDR-FLIP of the exposed, tone-mapped and clamped images at numExposures evenly spaced
 * exposures from start to stop (in stops), keeping the per-pixel maximum. Inputs are linear RGB
 * radiance; negative values, which the reference does not define, are clamped to 0 first. Throws a
 * RangeError on shape mismatch, non-finite pixels, start > stop, or when the automatic range is
 * undefined because the reference has no positive luminance.
 */
export function hdrFlip(reference: FloatImage, test: FloatImage, opts: HdrFlipOptions = {}): HdrFlipResult {
  const ppd = opts.pixelsPerDegree ?? DEFAULT_PIXELS_PER_DEGREE;
  checkPpd(ppd);
  const tonemapper = opts.tonemapper ?? 'aces';
  if (!Object.hasOwn(TONE_COEFFICIENTS, tonemapper)) throw new RangeError(`unknown tonemapper ${String(tonemapper)}`);
  assertSameShape(reference, test);
  const ref = toPlanes(reference, 'reference');
  const tst = toPlanes(test, 'test');
  clampPlanes(ref, 0, Infinity);
  clampPlanes(tst, 0, Infinity);

  let start = opts.startExposure;
  let stop = opts.stopExposure;
  for (const [k, v] of [
    ['startExposure', start],
    ['stopExposure', stop],
  ] as const) {
    if (v !== undefined && !Number.isFinite(v)) throw new RangeError(`${k} must be finite, got ${v}`);
  }
  if (start === undefined || stop === undefined) {
    const auto = autoExposures(ref, tonemapper);
    start ??= auto.start;
    stop ??= auto.stop;
    // log2(x / 0) for a black reference: the reference tool would go on with an infinite range.
    if (!Number.isFinite(start) || !Number.isFinite(stop)) {
      throw new RangeError('automatic exposure range needs a reference with positive luminance; pass startExposure and stopExposure');
    }
  }
  if (start > stop) throw new RangeError(`startExposure ${start} must not exceed stopExposure ${stop}`);
  const numExposures = opts.numExposures ?? Math.max(2, Math.ceil(stop - start));
  if (!Number.isInteger(numExposures) || numExposures < 1) {
    throw new RangeError(`numExposures must be a positive integer, got ${numExposures}`);
  }

  const n = ref.w * ref.h;
  const map = new Float64Array(n); // starts at 0 and keeps the max, as setMaxExposure does
  const step = numExposures > 1 ? (stop - start) / (numExposures - 1) : 0;
  for (let e = 0; e < numExposures; e++) {
    const m = 2 ** (start + e * step);
    const exposed = [ref, tst].map((p) => {
      const q: Planes = { w: p.w, h: p.h, r: p.r.map((v) => v * m), g: p.g.map((v) => v * m), b: p.b.map((v) => v * m) };
      toneMap(q, tonemapper);
      clampPlanes(q, 0, 1);
      return q;
    }) as [Planes, Planes];
    const ldr = ldrFlipMap(exposed[0], exposed[1], ppd);
    for (let i = 0; i < n; i++) if ((ldr[i] as number) > (map[i] as number)) map[i] = ldr[i] as number;
  }
  return { ...result(map, ref.w, ref.h), startExposure: start, stopExposure: stop, numExposures, tonemapper };
}
