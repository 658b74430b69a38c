import { describe, expect, it } from 'vitest';
import { MetricSet } from '../../mechanisms/shared/metric-set.js';
import type { Measurement } from '../../server/measurement.js';
import { samplingRecordMetrics, unmatchedRounds, warmupFramesPerArm } from '../../server/metrics/sampling-record.js';

const groups = [{ metric: 'delta-ao', baseline: 'a', candidate: 'b', thresholds: [] }];
const frame = (arm: string, round: number, position: number, group = 0) => ({ arm, round, position, group, gpuMs: 1, block: 0 });
const abba = (round: number) => ['a', 'b', 'b', 'a'].map((arm, p) => frame(arm, round, p));
const baab = (round: number) => ['b', 'a', 'a', 'b'].map((arm, p) => frame(arm, round, p));
const record = (warmup: string[], samples: ReturnType<typeof frame>[]) =>
  ({ warmup: { arms: warmup }, samples, groups }) as unknown as Measurement;

describe('sampling record', () => {
  it('counts warm-up frames per sampled arm, ignoring arms never sampled', () => {
    expect([...warmupFramesPerArm(record(['a', 'b', 'a', 'x'], abba(0)))]).toEqual([
      ['a', 2],
      ['b', 1],
    ]);
  });

  it('accepts ABBA and BAAB rounds and counts an AABB round, a missing frame and a foreign arm', () => {
    expect(unmatchedRounds(record([], [...abba(0), ...baab(1)]))).toEqual({ rounds: 0, paired: 2 });
    const aabb = ['a', 'a', 'b', 'b'].map((arm, p) => frame(arm, 2, p));
    const short = abba(3).slice(0, 3);
    const foreign = ['a', 'c', 'c', 'a'].map((arm, p) => frame(arm, 4, p));
    expect(unmatchedRounds(record([], [...abba(0), ...aabb, ...short, ...foreign]))).toEqual({ rounds: 3, paired: 4 });
  });

  it('puts the fewest warm-up frames and the unmatched rounds, or says why not', () => {
    const out = new MetricSet();
    samplingRecordMetrics(record(['a', 'b'], abba(0)), 'test', out);
    expect(out.metrics['sampling.warmup-frames-min']?.value).toBe(1);
    expect(out.metrics['sampling.unmatched-rounds']?.value).toBe(0);
    const none = new MetricSet();
    samplingRecordMetrics(record(['a'], []), 'test', none);
    expect(none.metrics['sampling.warmup-frames-min']).toBeUndefined();
    expect(none.unavailable).toContainEqual({ metric: 'sampling.unmatched-rounds', reason: 'no frame was sampled' });
  });
});
