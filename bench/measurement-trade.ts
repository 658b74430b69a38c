import { readFile } from 'node:fs/promises';
import { WorkloadManifest } from '../schemas/manifest.js';
import { readBundleFile } from '../server/bundle/bundle-file.js';
import type { RenderRuntime } from '../server/run/render-runtime.js';
import { runWorkload } from '../server/run/run-workload.js';
import { bootstrapCi, median, pairDeltas, unpairedMedianDifferenceCi } from '../server/stats/statistics.js';

/** What interleaved pairing buys, and what a 5% CI costs in seconds, on the GTAO comparison. */
export async function measurementTrade(runtime: RenderRuntime, out: string): Promise<void> {
  const base = WorkloadManifest.parse(JSON.parse(await readFile('workloads/ao/gtao-wall-receiver.json', 'utf8')));
  const { extremes: _extremes, ...withoutExtremes } = base;

  console.log('\n## Paired vs unpaired CI half-width at equal frame counts (GTAO deltaAO, 64 frames per arm)');
  // A precision target no run reaches, so both statistics see exactly the same frames.
  const fixed = {
    ...withoutExtremes,
    framePolicy: { warmupFrames: 6, minSamples: 64, maxSamples: 64, maxSeconds: 600, targetRelativeHalfWidth: 0.001, confidence: 0.95 },
  };
  const run = await runWorkload(runtime, WorkloadManifest.parse(fixed), out);
  const trace = await readBundleFile(run.dir, 'frame-trace.json');
  const byRound = new Map<number, { a: number[]; b: number[] }>();
  for (const s of trace.samples) {
    if (!s.gpuMs) continue;
    const r = byRound.get(s.round.value) ?? { a: [], b: [] };
    (s.arm === 'no-ao' ? r.a : r.b).push(s.gpuMs.value);
    byRound.set(s.round.value, r);
  }
  const rounds = [...byRound.values()].filter((r) => r.a.length === r.b.length);
  const baseline = rounds.flatMap((r) => r.a);
  const candidate = rounds.flatMap((r) => r.b);
  const paired = bootstrapCi(pairDeltas(baseline, candidate), median, { seed: 1 });
  const unpaired = unpairedMedianDifferenceCi(baseline, candidate, { seed: 1 });
  const half = (ci: { low: number; high: number }) => (ci.high - ci.low) / 2;
  console.log(
    `frames per arm ${baseline.length}: paired ±${half(paired).toFixed(3)} ms, unpaired ±${half(unpaired).toFixed(3)} ms, unpaired/paired ${(half(unpaired) / half(paired)).toFixed(2)}x`,
  );

  console.log('\n## Seconds to reach a 5% relative CI on the paired deltaAO');
  // Without timing gates, so sampling runs to the precision target instead of stopping once they are decided.
  const target = {
    ...withoutExtremes,
    gates: withoutExtremes.gates.filter((g) => !g.metric.startsWith('timing.')),
    framePolicy: { warmupFrames: 6, minSamples: 16, maxSamples: 2000, maxSeconds: 120, targetRelativeHalfWidth: 0.05, confidence: 0.95 },
  };
  const t0 = performance.now();
  const r2 = await runWorkload(runtime, WorkloadManifest.parse(target), out);
  const perf = await readBundleFile(r2.dir, 'performance-envelope.json');
  console.log(
    `${perf.stop.reason} after ${perf.stop.seconds.value.toFixed(2)} s of sampling (${perf.statistics[0]?.framesPerArm.value} frames per arm, CI ±${((perf.stop.worstRelativeHalfWidth?.value ?? NaN) * 100).toFixed(1)}%), ${((performance.now() - t0) / 1000).toFixed(2)} s POST-free end to end`,
  );
}
