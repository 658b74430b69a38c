import { readFileSync } from 'node:fs';

/**
 * The cheapest real render: the aurora slab at 32x18 with few ray steps and 2-4 samples, no warm-up.
 * Its gates may fail at these settings; the job still measures and writes a bundle, which is what
 * the fault, load and queue tests need. `framePolicy` overrides widen it where a test needs a long
 * sampling phase to act in.
 */
export function cheapAurora(framePolicy: Record<string, number> = {}): Record<string, unknown> {
  const m = JSON.parse(readFileSync('workloads/vfx/aurora-slab.json', 'utf8')) as Record<string, Record<string, unknown>>;
  return {
    ...m,
    resolution: { width: 32, height: 18, dpr: 1 },
    graph: { ...m.graph, steps: 8, referenceSteps: [16] },
    framePolicy: { ...m.framePolicy, warmupFrames: 0, minSamples: 2, maxSamples: 4, ...framePolicy },
  };
}

/**
 * The cheap aurora without its five extreme renders, for tests of a job's life (processes killed,
 * leases lapsing, queues and stores failing) that read what became of a job, never its extremes:
 * each job, and each retry of one, renders one arm instead of six.
 */
export function cheapAuroraJob(framePolicy: Record<string, number> = {}): Record<string, unknown> {
  const { extremes: _extremes, ...m } = cheapAurora(framePolicy);
  return m;
}

/**
 * The fewest frames the schema allows for a test whose gates read no timing (two samples per sampled
 * arm, the stopping rule's minimum), with one warm-up frame: the paired-trace gate (`ab-traces-warmed`)
 * holds a sampled arm to be drawn once before it is timed.
 */
export const FEWEST_FRAMES = {
  warmupFrames: 1,
  minSamples: 2,
  maxSamples: 2,
  maxSeconds: 5,
  targetRelativeHalfWidth: 0.5,
  confidence: 0.95,
};

/**
 * The cheap aurora job with a sampling phase of `maxSeconds` whatever the host's pace: time for a
 * test to kill, cancel or stop mid-job, or to outlast a lease. At 128x72 its frames took 4.3 ms on
 * this 2-core machine (1370-1406 in 6 s), so the 5000-frame cap would take 20 s: the time cap ends the
 * phase. At 32x18, 5000 frames took 2.5 s in a fast hour, and a 6 s phase ended early.
 */
export function longSamplingJob(maxSeconds = 2): Record<string, unknown> {
  return {
    ...cheapAuroraJob({ minSamples: 5000, maxSamples: 5000, maxSeconds }),
    resolution: { width: 128, height: 72, dpr: 1 },
  };
}

export const postJson = (base: string, body: unknown, headers: Record<string, string> = {}) =>
  fetch(`${base}/v1/workloads`, {
    method: 'POST',
    body: typeof body === 'string' ? body : JSON.stringify(body),
    headers: { 'content-type': 'application/json', ...headers },
  });
