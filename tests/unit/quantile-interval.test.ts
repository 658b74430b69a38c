import { describe, expect, it } from 'vitest';
import { MetricSet } from '../../mechanisms/shared/metric-set.js';
import type { Measurement } from '../../server/measurement.js';
import { frameQuantileMetrics } from '../../server/metrics/frame-quantiles.js';
import { binomialCdf } from '../../server/stats/confidence-sequence.js';
import { quantileInterval } from '../../server/stats/quantile-interval.js';

describe('order-statistic interval of a quantile (Conover 1999)', () => {
  const ramp = Array.from({ length: 100 }, (_, i) => i + 1);
  it('p95 of 1..100 at 90%: ranks 91 and 99 by hand from Binomial(100, 0.95)', () => {
    // P(B <= 90) = 0.0282 <= 0.05 < P(B <= 91) = 0.0631: lower rank 91; P(B <= 97) = 0.8817 < 0.95 <= P(B <= 98) = 0.9629: upper rank 99.
    expect(binomialCdf(90, 100, 0.95)).toBeLessThanOrEqual(0.05);
    expect(binomialCdf(91, 100, 0.95)).toBeGreaterThan(0.05);
    const ci = quantileInterval(ramp, 0.95, 0.9);
    expect(ci).toMatchObject({ low: 91, high: 99, n: 100 });
    expect(ci.estimate).toBeCloseTo(95.05, 10);
  });
  it('too few frames leave the upper side unbounded: q^n must reach (1 - confidence) / 2', () => {
    expect(quantileInterval(ramp.slice(0, 58), 0.95, 0.95).high).toBe(Infinity);
    expect(quantileInterval(ramp.slice(0, 72), 0.95, 0.95).high).toBe(72);
  });
  it('zero variance gives a zero-width interval; one frame bounds nothing above', () => {
    expect(quantileInterval(new Array(100).fill(2), 0.95, 0.95)).toMatchObject({ estimate: 2, low: 2, high: 2 });
    expect(quantileInterval([3], 0.95, 0.95)).toMatchObject({ estimate: 3, low: -Infinity, high: Infinity });
  });
  it('refuses q or confidence outside (0, 1) and non-finite values', () => {
    expect(() => quantileInterval(ramp, 1, 0.9)).toThrow(RangeError);
    expect(() => quantileInterval(ramp, 0.95, 1)).toThrow(RangeError);
    expect(() => quantileInterval([1, Number.NaN], 0.95, 0.9)).toThrow(RangeError);
  });
});

describe('frame p95 metrics', () => {
  const frame = (arm: string, gpuMs: number | null, cpuMs: number) => ({ arm, gpuMs, cpuMs, passes: [], wallMs: 0 });
  const measurement = (samples: ReturnType<typeof frame>[]) =>
    ({ samples, stop: { policy: { confidence: 0.95 } } }) as unknown as Measurement;
  it('GPU p95 from timestamps and CPU p95 from draw-call time, each over its own arm only', () => {
    const samples = [...Array.from({ length: 100 }, (_, i) => frame('main', 10 + i / 100, 1)), frame('other', 99, 99)];
    const out = new MetricSet();
    frameQuantileMetrics(measurement(samples), ['timing.main.p95', 'cpu.main.p95', 'view.main.hdr.mean'], 'test', out);
    expect(out.metrics['timing.main.p95']!.value).toBeCloseTo(10.9405, 6);
    expect(out.metrics['cpu.main.p95']).toMatchObject({ value: 1, ci: { low: { value: 1 }, high: { value: 1 } } });
    expect(Object.keys(out.metrics)).toEqual(['timing.main.p95', 'cpu.main.p95']);
  });
  it('frames without a timestamp give no GPU p95, and too few frames no bounded one', () => {
    const out = new MetricSet();
    frameQuantileMetrics(measurement(Array.from({ length: 100 }, () => frame('main', null, 2))), ['timing.main.p95'], 'test', out);
    frameQuantileMetrics(measurement(Array.from({ length: 10 }, () => frame('main', 1, 2))), ['cpu.main.p95'], 'test', out);
    expect(out.metrics).toEqual({});
    expect(out.unavailable.map((u) => u.reason)).toEqual([
      'no frame of arm main has a GPU timestamp time',
      expect.stringMatching(/needs at least 72 frames/),
    ]);
  });
});
