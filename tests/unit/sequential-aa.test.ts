import { describe, expect, it } from 'vitest';
import type { ResolvedFramePolicy } from '../../schemas/manifest.js';
import type { TimingGroup } from '../../server/measurement.js';
import { groupValues, sampleUntilStopped } from '../../server/run/sampling-plan.js';
import { groupMde } from '../../server/run/timing-analysis.js';
import { mulberry32 } from '../../server/stats/statistics.js';

/**
 * Simulated runs through the real sampling loop, order generator, stop rule and confidence
 * sequence. Frame times model what SwiftShader traces show, and worse: an 18.5 ms frame, drift
 * (a linear creep plus a slow oscillation), a first frame per round 0.9 ms slower whichever arm
 * it is, and heavy tails (Student t with 3 degrees of freedom plus 3% spikes of several ms).
 */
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
// The gates of the A/A manifest the problem was found with: timing > 0 and timing < 0.
const group: TimingGroup = {
  metric: 'aa',
  baseline: 'a',
  candidate: 'b',
  thresholds: [
    { comparison: '>', value: 0 },
    { comparison: '<', value: 0 },
  ],
};

function frameModel(seed: number, delta: number) {
  const rand = mulberry32(seed);
  const normal = () => Math.sqrt(-2 * Math.log(1 - rand())) * Math.cos(2 * Math.PI * rand());
  const studentT3 = () => normal() / Math.sqrt((normal() ** 2 + normal() ** 2 + normal() ** 2) / 3);
  let frame = 0;
  return (arm: string, position: number) => {
    const drift = 0.004 * frame + 0.4 * Math.sin(frame / 37);
    frame++;
    const spike = rand() < 0.03 ? -4 * Math.log(1 - rand()) : 0;
    return 18.5 + drift + (position === 0 ? 0.9 : 0) + 0.25 * studentT3() + spike + (arm === 'b' ? delta : 0);
  };
}

/** One run: sample until the stop rule says so; decided when the reported interval excludes 0. */
async function simulatedRun(seed: number, delta: number) {
  const time = frameModel(seed, delta);
  const { samples, stops } = await sampleUntilStopped({
    groups: [group],
    policy,
    seed,
    roundsPerLook: 1,
    render: async (arms) => arms.map((arm, k) => ({ arm, gpuMs: time(arm, k % 4) })),
    elapsedSeconds: () => 0,
  });
  const ci = stops[0]!.ci!;
  return { stop: stops[0]!, units: groupValues(samples, 0, group), up: ci.low > 0, down: ci.high < 0 };
}

describe('timing verdicts under optional stopping (simulated)', () => {
  it('decides identical arms no more often than the declared 5% (500 A/A runs)', async () => {
    const runs = await Promise.all(Array.from({ length: 500 }, (_, i) => simulatedRun(1000 + i, 0)));
    const decided = runs.filter((r) => r.up || r.down).length;
    // Every decision is a stop on 'gates-decided' or a bounded interval at the cap: the same interval either way.
    for (const r of runs) expect(r.stop.reason === 'gates-decided').toBe(r.up || r.down);
    // nominal 5% plus 2 sigma of Monte Carlo error over 500 runs: sqrt(0.05 * 0.95 / 500) = 0.0097
    expect(decided / 500).toBeLessThanOrEqual(0.05 + 2 * 0.0097);
  });

  it('decides a delta as large as the MDE with the promised 80% power', async () => {
    // The MDE at the frame cap, as the performance envelope computes it, from a long A/A pilot's units.
    const pilot = (await Promise.all(Array.from({ length: 40 }, (_, i) => simulatedRun(90_000 + i, 0)))).flatMap((r) => r.units);
    const mde = groupMde(pilot, group, policy.maxSamples, policy);
    expect(Number.isFinite(mde)).toBe(true);
    const decidedAt = async (delta: number, runs = 500) =>
      (await Promise.all(Array.from({ length: runs }, (_, i) => simulatedRun(5000 + i, delta)))).filter((r) => r.up).length / runs;
    // 80% less 2 sigma of Monte Carlo error: sqrt(0.8 * 0.2 / 500) = 0.018
    expect(await decidedAt(mde)).toBeGreaterThanOrEqual(0.8 - 2 * 0.018);
    // and the MDE is not a vacuous bound: half of it is decided far less often
    expect(await decidedAt(mde / 2, 200)).toBeLessThan(0.6);
  });
});
