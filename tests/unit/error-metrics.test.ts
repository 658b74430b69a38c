import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import {
  errorHeatmap,
  type MetricResult,
  maxAbsError,
  meanAbsError,
  mse,
  psnr,
  RELATIVE_MSE_EPSILON,
  relativeMse,
  relativeSquaredErrorMap,
  rmse,
  squaredErrorMap,
  ssim,
  ssimMap,
  tileBootstrap,
} from '../../server/image/error-metrics.js';
import { ldrFlip } from '../../server/image/flip.js';
import type { FloatImage } from '../../server/image/image.js';
import { mulberry32 } from '../../server/stats/statistics.js';

const img = (width: number, height: number, channels: number, values: ArrayLike<number>): FloatImage => ({
  width,
  height,
  channels,
  data: Float32Array.from(values),
});

/** width x height RGB image from f(x, y) -> [r, g, b]. */
function rgb(width: number, height: number, f: (x: number, y: number) => [number, number, number]): FloatImage {
  const data = new Float32Array(width * height * 3);
  for (let y = 0; y < height; y++) for (let x = 0; x < width; x++) data.set(f(x, y), 3 * (y * width + x));
  return { width, height, channels: 3, data };
}

function noisy(src: FloatImage, sigma: number, seed: number): FloatImage {
  const rand = mulberry32(seed);
  return { ...src, data: src.data.map((v) => v + sigma * (rand() + rand() + rand() - 1.5)) };
}

// 2x2 RGB: test a is black; reference b has known per-channel differences (all exact in binary).
const a2 = img(2, 2, 3, new Array(12).fill(0));
const b2 = img(2, 2, 3, [0.5, 0.5, 0.5, 0.25, 0, 0, 0, 0, 0, 1, 0, 0.5]);
// Squared differences sum to 3 * 0.25 + 0.0625 + 0 + 1.25 = 2.0625 over 12 values.
const MSE2 = 2.0625 / 12;

describe('hand-computed 2x2 images', () => {
  it('rmse, mse, psnr, mean and max abs error', () => {
    expect(mse(a2, b2)).toEqual({ value: MSE2, pixels: 4, excludedNonFinite: 0 });
    expect(rmse(a2, b2).value).toBeCloseTo(Math.sqrt(MSE2), 15);
    expect(psnr(a2, b2).value).toBeCloseTo(10 * Math.log10(1 / MSE2), 12); // 7.6479 dB
    expect(psnr(a2, b2, 2).value).toBeCloseTo(10 * Math.log10(4 / MSE2), 12);
    expect(meanAbsError(a2, b2).value).toBeCloseTo(3.25 / 12, 15);
    expect(maxAbsError(a2, b2).value).toBe(1);
  });

  it('relative MSE divides by the reference (second argument) squared plus 1e-2', () => {
    expect(RELATIVE_MSE_EPSILON).toBe(0.01);
    const r = (d: number): number => (d * d) / (d * d + 0.01); // a = 0, so (a - b)^2 = b^2
    const expected = (3 * r(0.5) + r(0.25) + r(1) + r(0.5)) / 12;
    expect(relativeMse(a2, b2).value).toBeCloseTo(expected, 14);
    // Swapped, the reference is black and the denominator is just epsilon.
    expect(relativeMse(b2, a2).value).toBeCloseTo(MSE2 / 0.01, 10);
  });

  it('error maps hold the per-pixel channel mean', () => {
    expect(Array.from(errorHeatmap(a2, b2).data)).toEqual([0.5, Math.fround(0.25 / 3), 0, 0.5]);
    expect(errorHeatmap(a2, b2)).toMatchObject({ width: 2, height: 2, channels: 1 });
    expect(Array.from(squaredErrorMap(a2, b2).data)).toEqual([0.25, Math.fround(0.0625 / 3), 0, Math.fround(1.25 / 3)]);
    expect(relativeSquaredErrorMap(a2, b2).data[3]).toBeCloseTo((1 / 1.01 + 0.25 / 0.26) / 3, 6);
  });

  it('ignores alpha and reads one channel as grey', () => {
    const withAlpha = (src: FloatImage, alpha: number): FloatImage => {
      const out = new Float32Array(16);
      for (let p = 0; p < 4; p++) out.set([...src.data.subarray(3 * p, 3 * p + 3), alpha * p], 4 * p);
      return img(2, 2, 4, out);
    };
    expect(mse(withAlpha(a2, 1), withAlpha(b2, -3))).toEqual(mse(a2, b2));
    expect(maxAbsError(img(2, 2, 1, [0, 0.5, 1, 0]), img(2, 2, 1, [0, 0, 0, 0.25])).value).toBe(1);
    expect(mse(img(2, 2, 1, [0, 0.5, 1, 0]), img(2, 2, 1, [0, 0, 0, 0.25])).value).toBe((0.25 + 1 + 0.0625) / 4);
  });

  it('rejects mismatched sizes, channel counts and 2-channel images', () => {
    expect(() => rmse(a2, img(1, 4, 3, b2.data))).toThrow(RangeError);
    expect(() => rmse(a2, img(2, 2, 4, new Array(16).fill(0)))).toThrow(RangeError);
    expect(() => rmse(img(2, 2, 2, new Array(8).fill(0)), img(2, 2, 2, new Array(8).fill(0)))).toThrow(/2-channel/);
    expect(() => rmse(a2, img(2, 2, 3, new Array(11).fill(0)))).toThrow(/needs 12 values/);
    expect(() => ssim(a2, img(2, 1, 3, new Array(6).fill(0)))).toThrow(RangeError);
    expect(() => psnr(a2, b2, 0)).toThrow(RangeError);
  });
});

describe('identical images', () => {
  const ref = rgb(16, 16, (x, y) => [x / 15, y / 15, ((x * 7 + y * 3) % 11) / 10]);
  it('give rmse 0, psnr +Infinity, ssim exactly 1', () => {
    const copy = { ...ref, data: ref.data.slice() };
    expect(rmse(ref, copy)).toEqual({ value: 0, pixels: 256, excludedNonFinite: 0 });
    expect(psnr(ref, copy).value).toBe(Infinity);
    expect(relativeMse(ref, copy).value).toBe(0);
    expect(maxAbsError(ref, copy).value).toBe(0);
    expect(ssim(ref, copy)).toEqual({ value: 1, pixels: 36, excludedNonFinite: 0 });
    const hdr = noisy(
      rgb(20, 14, () => [3, 0.5, 40]),
      5,
      7,
    );
    expect(ssim(hdr, { ...hdr, data: hdr.data.slice() }).value).toBe(1);
  });
});

describe('non-finite pixels', () => {
  it('are excluded and counted, never propagated', () => {
    const a = img(2, 2, 3, [NaN, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]);
    const b = img(2, 2, 3, [0.5, 0.5, 0.5, 0.25, 0, 0, 0, 0, 0, 1, Infinity, 0.5]);
    // Pixels 0 (NaN in a) and 3 (Inf in b) drop out; only pixel 1 differs among the rest.
    expect(mse(a, b)).toEqual({ value: 0.0625 / 6, pixels: 2, excludedNonFinite: 2 });
    expect(maxAbsError(a, b)).toEqual({ value: 0.25, pixels: 2, excludedNonFinite: 2 });
    const heat = Array.from(errorHeatmap(a, b).data);
    expect(Number.isNaN(heat[0])).toBe(true);
    expect(Number.isNaN(heat[3])).toBe(true);
    expect(heat[2]).toBe(0);
  });

  it('all-NaN input gives NaN with pixels 0 and every pixel excluded', () => {
    const nan = img(16, 16, 3, new Array(16 * 16 * 3).fill(NaN));
    const ok = rgb(16, 16, () => [0.2, 0.3, 0.4]);
    const expected = { value: NaN, pixels: 0, excludedNonFinite: 256 };
    for (const f of [rmse, mse, relativeMse, psnr, maxAbsError, meanAbsError, ssim] as const) {
      expect(f(nan, ok)).toEqual(expected);
      expect(f(ok, nan)).toEqual(expected);
    }
    expect(errorHeatmap(nan, ok).data.every(Number.isNaN)).toBe(true);
  });

  it('only drop the SSIM windows that touch them', () => {
    const a = rgb(16, 16, (x, y) => [x / 15, y / 15, 0.5]);
    const b = { ...a, data: a.data.slice() };
    b.data[0] = NaN; // pixel (0, 0) lies only in the window centred at (5, 5)
    expect(ssim(a, b)).toEqual({ value: 1, pixels: 35, excludedNonFinite: 1 });
  });
});

describe('huge values', () => {
  it('stay finite at 1e30 and beyond', () => {
    const big = Math.fround(1e30);
    const a = img(2, 2, 3, new Array(12).fill(1e30));
    const zero = img(2, 2, 3, new Array(12).fill(0));
    expect(rmse(a, zero).value).toBe(big);
    expect(maxAbsError(a, zero).value).toBe(big);
    expect(meanAbsError(a, zero).value).toBe(big);
    expect(psnr(a, zero).value).toBeCloseTo(-20 * Math.log10(big), 10);
    expect(relativeMse(a, zero).value / ((big * big) / 0.01)).toBeCloseTo(1, 12);
    expect(relativeMse(zero, a).value).toBeCloseTo(1, 12);
    expect(rmse(a, a).value).toBe(0);
    // Opposite float32 extremes: the difference (6.8e38) exceeds float32 but not double.
    const max = 3.4028234663852886e38;
    const r = rmse(img(1, 1, 3, [max, max, max]), img(1, 1, 3, [-max, -max, -max]));
    expect(r).toEqual({ value: 2 * max, pixels: 1, excludedNonFinite: 0 });
    expect(ssim(img(12, 12, 3, new Array(432).fill(1e30)), img(12, 12, 3, new Array(432).fill(1))).value).toBe(1); // both tone-map to white
  });
});

describe('ssim', () => {
  it('of flat images is the luminance term of Wang et al. with sRGB-encoded luma', () => {
    const enc = (v: number): number => 1.055 * v ** (1 / 2.4) - 0.055;
    const a = rgb(12, 11, () => [0.5, 0.5, 0.5]);
    const b = rgb(12, 11, () => [0.25, 0.25, 0.25]);
    const [x, y] = [enc(Math.fround(0.5)), enc(Math.fround(0.25))];
    const c1 = 0.01 ** 2;
    const r = ssim(a, b);
    expect(r.pixels).toBe(2); // (12 - 10) x (11 - 10) valid windows
    expect(r.value).toBeCloseTo((2 * x * y + c1) / (x * x + y * y + c1), 12);
  });

  it('map holds the window indices at their centres and averages to ssim', () => {
    const ref = rgb(24, 20, (x, y) => [x / 23, y / 19, 0.4]);
    const test = noisy(ref, 0.1, 9);
    test.data[3 * (10 * 24 + 12)] = NaN;
    const map = ssimMap(test, ref);
    expect(map).toMatchObject({ width: 24, height: 20, channels: 1 });
    const finite = Array.from(map.data).filter(Number.isFinite);
    const r = ssim(test, ref);
    expect(finite).toHaveLength(r.pixels);
    expect(r.pixels).toBe(14 * 10 - 11 * 10); // windows around the NaN pixel are gone
    expect(finite.reduce((s, v) => s + v, 0) / finite.length).toBeCloseTo(r.value, 6);
    expect(Number.isNaN(map.data[0])).toBe(true); // border
    expect(Number.isFinite(map.data[5 * 24 + 5])).toBe(true); // first window centre
    const ci = tileBootstrap(
      test,
      ref,
      (x, y) => {
        const m = ssimMap(x, y);
        return { ...m, data: m.data.map((v) => 1 - v) };
      },
      { tile: 8, iterations: 200, seed: 2 },
    );
    expect(ci.estimate).toBeCloseTo(1 - r.value, 6);
    expect(ci.pixels).toBe(r.pixels);
  });

  it('needs at least one 11x11 window', () => {
    const a = rgb(10, 30, () => [0.5, 0.5, 0.5]);
    expect(ssim(a, a)).toEqual({ value: NaN, pixels: 0, excludedNonFinite: 0 });
  });

  it('falls with noise and is symmetric', () => {
    const ref = rgb(32, 24, (x, y) => [(x / 31) ** 2, y / 23, 0.3]);
    const slight = ssim(ref, noisy(ref, 0.02, 1)).value;
    const heavy = ssim(ref, noisy(ref, 0.2, 1)).value;
    expect(slight).toBeLessThan(1);
    expect(heavy).toBeLessThan(slight);
    expect(ssim(noisy(ref, 0.2, 1), ref).value).toBe(heavy);
    // An inverted image correlates negatively.
    const inv = { ...ref, data: ref.data.map((v) => 1 - v) };
    expect(ssim(noisy(ref, 0.05, 3), inv).value).toBeLessThan(0);
  });
});

describe('properties', () => {
  const w = 13,
    h = 12;
  const anyPixels = fc.float32Array({ minLength: w * h * 3, maxLength: w * h * 3 }); // includes NaN, ±Inf, -0, extremes
  const toImg = (d: Float32Array): FloatImage => ({ width: w, height: h, channels: 3, data: d });
  const same = (x: MetricResult, y: MetricResult): boolean =>
    Object.is(x.value, y.value) && x.pixels === y.pixels && x.excludedNonFinite === y.excludedNonFinite;

  it('rmse(a, a) = 0 (or NaN with no finite pixel) and rmse is symmetric', () => {
    fc.assert(
      fc.property(anyPixels, anyPixels, (a, b) => {
        const self = rmse(toImg(a), toImg(a));
        const selfOk = self.pixels === 0 ? Number.isNaN(self.value) : self.value === 0;
        const ab = rmse(toImg(a), toImg(b));
        return selfOk && same(ab, rmse(toImg(b), toImg(a))) && ab.pixels + ab.excludedNonFinite === w * h;
      }),
    );
  });

  it('ssim lies in [-1, 1] (NaN only when no window is left)', () => {
    fc.assert(
      fc.property(anyPixels, anyPixels, (a, b) => {
        const r = ssim(toImg(a), toImg(b));
        return r.pixels === 0 ? Number.isNaN(r.value) : r.value >= -1 && r.value <= 1;
      }),
    );
  });

  it('ssim lies in [-1, 1] for finite images near flat', () => {
    const nearFlat = fc.float32Array({
      minLength: w * h * 3,
      maxLength: w * h * 3,
      noNaN: true,
      noDefaultInfinity: true,
      min: 0.5,
      max: Math.fround(0.5000001),
    });
    fc.assert(fc.property(nearFlat, nearFlat, (a, b) => Math.abs(ssim(toImg(a), toImg(b)).value) <= 1));
  });
});

describe('tileBootstrap', () => {
  const ref = rgb(40, 30, (x, y) => [x / 39, y / 29, 0.5]);
  const test = noisy(ref, 0.1, 11);

  it('estimates the image mean with a CI that brackets it, deterministically per seed', () => {
    const ci = tileBootstrap(test, ref, squaredErrorMap, { tile: 8, iterations: 500, seed: 42 });
    expect(ci.estimate).toBeCloseTo(mse(test, ref).value, 6);
    expect(ci.low).toBeLessThan(ci.estimate);
    expect(ci.high).toBeGreaterThan(ci.estimate);
    expect(ci).toMatchObject({ tiles: 5 * 4, pixels: 1200, excludedNonFinite: 0, iterations: 500, confidence: 0.95 });
    expect(tileBootstrap(test, ref, squaredErrorMap, { tile: 8, iterations: 500, seed: 42 })).toEqual(ci);
    const wider = tileBootstrap(test, ref, squaredErrorMap, { tile: 8, iterations: 500, seed: 42, confidence: 0.99 });
    expect(wider.high - wider.low).toBeGreaterThan(ci.high - ci.low);
  });

  it('collapses for a uniform error and handles partial edge tiles', () => {
    const shifted = { ...ref, data: ref.data.map((v) => v + 0.25) };
    const ci = tileBootstrap(shifted, ref, errorHeatmap, { tile: 7, iterations: 100, seed: 1 });
    expect(ci.tiles).toBe(6 * 5); // ceil(40 / 7) x ceil(30 / 7)
    expect(ci.estimate).toBeCloseTo(0.25, 6);
    // Only float32 rounding of ref + 0.25 separates the tile means.
    expect(ci.low).toBeCloseTo(ci.estimate, 8);
    expect(ci.high).toBeCloseTo(ci.estimate, 8);
  });

  it('excludes non-finite map values and accepts any per-pixel map such as FLIP', () => {
    const bad = { ...test, data: test.data.slice() };
    bad.data.fill(NaN, 0, 3 * 40 * 8); // the first 8 rows: a whole row of tiles
    const ci = tileBootstrap(bad, ref, relativeSquaredErrorMap, { tile: 8, iterations: 200, seed: 3 });
    expect(ci).toMatchObject({ tiles: 5 * 3, pixels: 40 * 22, excludedNonFinite: 40 * 8 });
    expect(ci.estimate).toBeCloseTo(relativeMse(bad, ref).value, 6);
    const flip = tileBootstrap(test, ref, (t, r) => ldrFlip(r, t).errorMap, { tile: 10, iterations: 200, seed: 5 });
    expect(flip.estimate).toBeCloseTo(ldrFlip(ref, test).meanFlip, 6);
    expect(flip.low).toBeLessThanOrEqual(flip.estimate);
  });

  it('returns NaN without finite pixels and validates its options', () => {
    const nan = { ...ref, data: ref.data.map(() => NaN) };
    expect(tileBootstrap(nan, ref, squaredErrorMap, { tile: 8, seed: 1 })).toMatchObject({
      estimate: NaN,
      low: NaN,
      high: NaN,
      tiles: 0,
      pixels: 0,
      excludedNonFinite: 1200,
    });
    expect(() => tileBootstrap(test, ref, squaredErrorMap, { tile: 0, seed: 1 })).toThrow(RangeError);
    expect(() => tileBootstrap(test, ref, squaredErrorMap, { tile: 4, iterations: 0, seed: 1 })).toThrow(RangeError);
    expect(() => tileBootstrap(test, ref, squaredErrorMap, { tile: 4, seed: 1, confidence: 1 })).toThrow(RangeError);
    expect(() => tileBootstrap(test, ref, (x) => x, { tile: 4, seed: 1 })).toThrow(/single-channel map/);
  });
});
