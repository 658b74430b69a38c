import { describe, expect, it } from 'vitest';
import type { ResolvedFramePolicy } from '../../schemas/manifest.js';
import { armSummary } from '../../server/run/timing-analysis.js';
import { medianConfidenceSequence } from '../../server/stats/confidence-sequence.js';

const policy = (confidence: number): ResolvedFramePolicy => ({
  mode: 'explicit',
  frames: 'pipelined',
  warmupFrames: 0,
  minSamples: 4,
  maxSamples: 40,
  maxSeconds: 10,
  targetRelativeHalfWidth: 0.1,
  confidence,
});

describe('armSummary', () => {
  it('summarizes hand-computed values', () => {
    // [1..5]: mean 3, median 3, p95 at h = 4 * 0.95 = 3.8 -> 4.8; stddev sqrt(10 / 4) = 1.5811388300841898
    const s = armSummary([5, 3, 1, 4, 2], policy(0.95));
    expect(s).toMatchObject({ n: 5, mean: 3, p50: 3, min: 1, max: 5 });
    expect(s.p95).toBeCloseTo(4.8, 12);
    expect(s.cv).toBeCloseTo(1.5811388300841898 / 3, 12);
  });

  it("bounds the median with the confidence sequence at the manifest's confidence, not a fixed 95%", () => {
    const times = Array.from({ length: 40 }, (_, i) => 10 + (i % 7) * 0.1);
    for (const confidence of [0.8, 0.9, 0.99]) {
      const s = armSummary(times, policy(confidence));
      expect(s.medianCi.confidence).toBe(confidence);
      expect(s.medianCi).toEqual(medianConfidenceSequence(times, { confidence, horizon: 40 }));
    }
  });

  it('gives NaN statistics and an unbounded interval for no frames, zero spread for identical ones', () => {
    const none = armSummary([], policy(0.9));
    for (const v of [none.mean, none.p50, none.p95, none.min, none.max]) expect(v).toBeNaN();
    expect([none.medianCi.low, none.medianCi.high]).toEqual([-Infinity, Infinity]);
    expect(
      armSummary(
        Array.from({ length: 40 }, () => 8),
        policy(0.9),
      ),
    ).toMatchObject({ mean: 8, p50: 8, cv: 0, medianCi: { low: 8, high: 8 } });
  });
});
