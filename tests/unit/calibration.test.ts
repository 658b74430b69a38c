import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { type ResolvedFramePolicy, WorkloadManifest } from '../../schemas/manifest.js';
import { type AaRun, aaManifest, calibrationSummary, mdeFrameCounts } from '../../server/run/calibration.js';
import { clopperPearson } from '../../server/stats/confidence-sequence.js';

const gtao = WorkloadManifest.parse(JSON.parse(readFileSync('workloads/ao/gtao-wall-receiver.json', 'utf8')));

describe('aaManifest', () => {
  it('measures the workload arm against an identical copy, gated both ways, nothing else', () => {
    const aa = aaManifest(gtao, 3);
    expect(aa.comparison!.baseline).toEqual({ ...gtao.comparison!.candidate, name: 'a' });
    expect(aa.comparison!.candidate).toEqual({ ...gtao.comparison!.candidate, name: 'b' });
    expect(aa.gates.map((g) => [g.metric, g.comparison, g.threshold.value])).toEqual([
      ['timing.aa', '>', 0],
      ['timing.aa', '<', 0],
    ]);
    expect(aa.extremes).toBeUndefined();
    expect(aa.sweep).toBeUndefined();
    expect(aa.graph).toEqual(gtao.graph);
    expect(aa.framePolicy).toEqual(gtao.framePolicy);
    // each run draws its own round orders
    expect(aa.seed).toBe(gtao.seed + 3);
  });

  it('uses the graph features of a workload without a comparison', () => {
    const aurora = WorkloadManifest.parse(JSON.parse(readFileSync('workloads/vfx/aurora-slab.json', 'utf8')));
    expect(aaManifest(aurora, 0).comparison!.baseline).toEqual({ name: 'a', features: aurora.features });
  });
});

describe('clopperPearson', () => {
  it('matches the exact binomial interval', () => {
    // 1 of 20 at 95%: [0.00127, 0.2487]; 0 of 20: upper 1 - 0.025^(1/20) = 0.1684
    const one = clopperPearson(1, 20, 0.95);
    expect(one.low).toBeCloseTo(0.0012651, 6);
    expect(one.high).toBeCloseTo(0.2487328, 6);
    expect(clopperPearson(0, 20, 0.95)).toEqual({ low: 0, high: expect.closeTo(1 - 0.025 ** (1 / 20), 9) });
    expect(clopperPearson(20, 20, 0.95).high).toBe(1);
    expect(() => clopperPearson(3, 2, 0.95)).toThrow(RangeError);
  });
});

describe('calibrationSummary', () => {
  const policy: ResolvedFramePolicy = {
    mode: 'explicit',
    frames: 'pipelined',
    warmupFrames: 0,
    minSamples: 16,
    maxSamples: 80,
    maxSeconds: 40,
    targetRelativeHalfWidth: 0.1,
    confidence: 0.95,
  };
  const run = (decided: boolean, offset: number, first: number): AaRun => ({
    bundleId: 'b',
    dir: '/x',
    envelopeSha256: 'sha256:00',
    decided,
    stop: decided ? 'gates-decided' : 'frame-cap',
    framesPerArm: 80,
    estimate: offset,
    // 40 round deltas evenly over [-2, 2) shifted by the run's offset
    units: Array.from({ length: 40 }, (_, i) => offset + (i - 19.5) / 10),
    positionEffectMs: [first, -first / 3, -first / 3, undefined],
    framePolicy: {} as AaRun['framePolicy'],
  });

  it('counts false decisions with an exact interval, takes the median position effect, and pools units about each run median', () => {
    const runs = [run(true, 5, 0.9), run(false, -3, 0.6), run(false, 0, 0.3), run(false, 1, 1.2)];
    const s = calibrationSummary(runs, policy);
    expect(s).toMatchObject({ runs: 4, falseDecisions: 1, rate: 0.25, nominal: expect.closeTo(0.05, 12) });
    expect(s.interval).toEqual(clopperPearson(1, 4, 0.95));
    // medians of [0.9, 0.6, 0.3, 1.2] = 0.75 and of [-0.3, -0.2, -0.1, -0.4] = -0.25; position 3 was never measured
    expect(s.positionEffectMs.map((p) => p.position)).toEqual([0, 1, 2]);
    expect(s.positionEffectMs[0]!.ms).toBeCloseTo(0.75, 12);
    expect(s.positionEffectMs[1]!.ms).toBeCloseTo(-0.25, 12);
    // offsets between runs do not widen the MDE: the same as one run's units alone, four times over
    const alone = calibrationSummary([run(false, 0, 0), run(false, 0, 0), run(false, 0, 0), run(false, 0, 0)], policy);
    s.mde.forEach((d, i) => expect(d.ms).toBeCloseTo(alone.mde[i]!.ms, 9));
    expect(Number.isFinite(s.mde.at(-1)!.ms)).toBe(true);
    expect(s.mde.map((d) => d.framesPerArm)).toEqual(mdeFrameCounts(policy));
    for (let i = 1; i < s.mde.length; i++) expect(s.mde[i]!.ms).toBeLessThanOrEqual(s.mde[i - 1]!.ms);
  });

  it('covers frame counts from the minimum to four times the cap', () => {
    expect(mdeFrameCounts(policy)).toEqual([16, 32, 64, 80, 128, 256]);
  });
});
