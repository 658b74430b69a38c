import { readdirSync, readFileSync } from 'node:fs';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { DEFAULT_PIXELS_PER_DEGREE, type HdrFlipOptions, hdrFlip, ldrFlip, pixelsPerDegree } from '../../server/image/flip.js';
import type { FloatImage } from '../../server/image/image.js';

// Fixtures come from tests/fixtures/flip/generate.py (flip-evaluator 1.7); see that file to regenerate.
interface FlipCase {
  options: HdrFlipOptions;
  parameters: { ppd: number; startExposure: number | null; stopExposure: number | null; numExposures: number; tonemapper: string };
  meanFlip: number;
  errorMap: number[];
}
interface FlipFixture {
  name: string;
  width: number;
  height: number;
  channels: number;
  mode: 'ldr' | 'hdr';
  reference: number[];
  test: number[];
  cases: FlipCase[];
}

const dir = new URL('../fixtures/flip/', import.meta.url);
const fixtures: FlipFixture[] = readdirSync(dir)
  .filter((f) => f.endsWith('.json'))
  .sort()
  .map((f) => JSON.parse(readFileSync(new URL(f, dir), 'utf8')) as FlipFixture);

const image = (fx: FlipFixture, data: number[]): FloatImage => ({
  width: fx.width,
  height: fx.height,
  channels: fx.channels,
  data: Float32Array.from(data),
});

function meanAbsDiff(a: Float32Array, b: number[]): number {
  expect(a.length).toBe(b.length);
  let s = 0;
  a.forEach((v, i) => (s += Math.abs(v - (b[i] as number))));
  return s / a.length;
}

describe('FLIP fixtures', () => {
  it('are present and small', () => {
    expect(fixtures.map((f) => f.name)).toEqual(['checker-blur', 'edge-dots', 'gradient-noise', 'hdr-exposure', 'ramp-hue']);
  });

  for (const fx of fixtures) {
    for (const c of fx.cases) {
      it(`${fx.name} ${JSON.stringify(c.options)} matches flip-evaluator`, () => {
        const ref = image(fx, fx.reference);
        const test = image(fx, fx.test);
        const hdr = fx.mode === 'hdr' ? hdrFlip(ref, test, c.options) : undefined;
        const res = hdr ?? ldrFlip(ref, test, c.options);
        expect(Math.abs(res.meanFlip - c.meanFlip)).toBeLessThan(1e-3);
        expect(meanAbsDiff(res.errorMap.data, c.errorMap)).toBeLessThan(1e-2);
        expect(res.errorMap).toMatchObject({ width: fx.width, height: fx.height, channels: 1 });
        if (hdr) {
          // The automatic exposure range must agree too (float32 in the reference).
          expect(hdr.startExposure).toBeCloseTo(c.parameters.startExposure as number, 4);
          expect(hdr.stopExposure).toBeCloseTo(c.parameters.stopExposure as number, 4);
          expect(hdr.numExposures).toBe(c.parameters.numExposures);
          expect(hdr.tonemapper).toBe(c.parameters.tonemapper);
        }
      });
    }
  }
});

describe('ldrFlip', () => {
  const fx = fixtures.find((f) => f.name === 'gradient-noise') as FlipFixture;

  it('defaults to about 67.02 pixels per degree', () => {
    expect(DEFAULT_PIXELS_PER_DEGREE).toBeCloseTo(67.0206, 4);
    expect(pixelsPerDegree(0.7, 3840, 0.7)).toBe(DEFAULT_PIXELS_PER_DEGREE);
  });

  it('gives exactly 0 for identical images', () => {
    const ref = image(fx, fx.reference);
    const res = ldrFlip(ref, image(fx, fx.reference));
    expect(res.meanFlip).toBe(0);
    expect(res.errorMap.data.every((v) => v === 0)).toBe(true);
    expect(hdrFlip(ref, image(fx, fx.reference)).meanFlip).toBe(0);
  });

  it('clamps LDR inputs to [0, 1] and ignores alpha; grey inputs act as R = G = B', () => {
    const w = 16,
      h = 12;
    const rgba = (f: (x: number, y: number) => number, alpha: number): FloatImage => {
      const data = new Float32Array(w * h * 4);
      for (let p = 0; p < w * h; p++) data.set([f(p % w, Math.floor(p / w)), 0.3, 0.6, alpha], 4 * p);
      return { width: w, height: h, channels: 4, data };
    };
    const base = ldrFlip(
      rgba((x) => x / w, 1),
      rgba((x, y) => ((x + y) % 3 === 0 ? 1 : 0.2), 1),
    ).meanFlip;
    // Values beyond [0, 1] behave as their clamped values; alpha changes nothing.
    expect(
      ldrFlip(
        rgba((x) => x / w, 0),
        rgba((x, y) => ((x + y) % 3 === 0 ? 7 : 0.2), 0.5),
      ).meanFlip,
    ).toBe(base);
    const grey = (v: number[]): FloatImage => ({ width: 2, height: 2, channels: 1, data: Float32Array.from(v) });
    const rgb = (v: number[]): FloatImage => ({ width: 2, height: 2, channels: 3, data: Float32Array.from(v.flatMap((x) => [x, x, x])) });
    expect(ldrFlip(grey([0, 0.5, 1, 0.2]), grey([0.1, 0.5, 0.9, 0.2])).meanFlip).toBe(
      ldrFlip(rgb([0, 0.5, 1, 0.2]), rgb([0.1, 0.5, 0.9, 0.2])).meanFlip,
    );
  });

  it('rejects non-finite pixels, naming the count, and mismatched shapes', () => {
    const ref = image(fx, fx.reference);
    const bad = image(fx, fx.test);
    bad.data[0] = NaN;
    bad.data[4] = Infinity; // pixel 1
    bad.data[5] = -Infinity; // same pixel
    expect(() => ldrFlip(ref, bad)).toThrow(/test has 2 non-finite pixel/);
    expect(() => hdrFlip(bad, ref)).toThrow(RangeError);
    expect(() => ldrFlip(ref, { ...ref, width: 16, data: ref.data.subarray(0, 16 * 32 * 3) })).toThrow(RangeError);
    expect(() => ldrFlip(ref, ref, { pixelsPerDegree: 0 })).toThrow(RangeError);
  });

  it('stays in [0, 1] for arbitrary images', () => {
    const w = 12,
      h = 10;
    const pixels = fc.float32Array({ minLength: w * h * 3, maxLength: w * h * 3, noNaN: true, noDefaultInfinity: true, min: -2, max: 3 });
    fc.assert(
      fc.property(pixels, pixels, fc.double({ min: 5, max: 80, noNaN: true }), (a, b, ppd) => {
        const res = ldrFlip(
          { width: w, height: h, channels: 3, data: a },
          { width: w, height: h, channels: 3, data: b },
          { pixelsPerDegree: ppd },
        );
        return res.errorMap.data.every((v) => v >= 0 && v <= 1) && res.meanFlip >= 0 && res.meanFlip <= 1;
      }),
      { numRuns: 40 },
    );
  });
});

describe('hdrFlip', () => {
  const fx = fixtures.find((f) => f.name === 'hdr-exposure') as FlipFixture;

  it('stays in [0, 1] for arbitrary HDR images', () => {
    const w = 12,
      h = 10;
    const pixels = fc.float32Array({ minLength: w * h * 3, maxLength: w * h * 3, noNaN: true, noDefaultInfinity: true, min: 0, max: 1000 });
    const tm = fc.constantFrom('aces' as const, 'hable' as const, 'reinhard' as const);
    fc.assert(
      fc.property(pixels, pixels, tm, (a, b, tonemapper) => {
        a[0] = 1; // a positive luminance, so the automatic exposure range exists
        const res = hdrFlip({ width: w, height: h, channels: 3, data: a }, { width: w, height: h, channels: 3, data: b }, { tonemapper });
        return res.errorMap.data.every((v) => v >= 0 && v <= 1);
      }),
      { numRuns: 20 },
    );
  });

  it('validates the exposure range', () => {
    const ref = image(fx, fx.reference);
    const test = image(fx, fx.test);
    expect(() => hdrFlip(ref, test, { startExposure: 2, stopExposure: 1 })).toThrow(/must not exceed/);
    expect(() => hdrFlip(ref, test, { numExposures: 0 })).toThrow(RangeError);
    const black: FloatImage = { ...ref, data: new Float32Array(ref.data.length) };
    expect(() => hdrFlip(black, test)).toThrow(/positive luminance/);
    // With an explicit range a black reference is fine.
    expect(hdrFlip(black, black, { startExposure: 0, stopExposure: 1 }).meanFlip).toBe(0);
    const one = hdrFlip(ref, test, { startExposure: 0, stopExposure: 0, numExposures: 1 });
    expect(one.numExposures).toBe(1);
    expect(one.meanFlip).toBeGreaterThan(0);
  });
});
