import type { MetricSet } from '../../mechanisms/shared/metric-set.js';
import type { FrameTrace, PerformanceEnvelope } from '../../schemas/bundle-files.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import { MDE_POWER, type Measurement, type TimingAnalysis } from '../measurement.js';
import { SEQUENCE_METHOD } from '../metrics/timing-metrics.js';
import { ifFinite, measured as M, num } from './labels.js';

/** performance-envelope.json: per-arm timing, each driven statistic, and what precision cost. */
export function performanceEnvelope(
  header: { schemaVersion: 2; bundleId: string },
  m: Measurement,
  timing: TimingAnalysis,
  metrics: MetricSet,
  adapterClass: PerformanceEnvelope['adapterClass'],
  adapter: string,
): PerformanceEnvelope {
  const src = `GPU timestamp queries (${m.info.timestampQuerySupported ? 'timestamp-query' : 'unsupported'}), ${adapter}`;
  const { policy } = m.stop;
  const authored = (v: number, unit: string, field: string) =>
    num(v, unit, 'Authored', policy.mode === 'explicit' ? `manifest framePolicy.${field}` : `framePolicy preset ${policy.mode}: ${field}`);
  const confidence = (v: number) => num(v, 'probability', 'Authored', 'manifest framePolicy confidence');
  const widths = timing.groups.map((g) => g.achieved?.relativeHalfWidth ?? Infinity).filter(Number.isFinite);
  return {
    ...header,
    adapterClass,
    timestampQuerySupported: m.info.timestampQuerySupported,
    compileMs: M(m.build.compileMs, 'ms', 'wall time of the first draw of every arm and view, pipeline compilation included'),
    framePolicy: {
      mode: policy.mode,
      warmupFrames: authored(policy.warmupFrames, 'frames', 'warmupFrames'),
      minSamples: authored(policy.minSamples, 'frames', 'minSamples'),
      maxSamples: authored(policy.maxSamples, 'frames', 'maxSamples'),
      maxSeconds: authored(policy.maxSeconds, 's', 'maxSeconds'),
      targetRelativeHalfWidth: authored(policy.targetRelativeHalfWidth, 'ratio', 'targetRelativeHalfWidth'),
      ...(policy.targetAbsoluteHalfWidthMs !== undefined
        ? { targetAbsoluteHalfWidthMs: authored(policy.targetAbsoluteHalfWidthMs, 'ms', 'targetAbsoluteHalfWidthMs') }
        : {}),
      confidence: authored(policy.confidence, 'probability', 'confidence'),
    },
    arms: timing.arms.map((a) => {
      const s = a.summary;
      if (!s) return { name: a.name, samples: M(0, 'frames', `timestamped frames, ${src}`) };
      const ci = s.medianCi;
      return {
        name: a.name,
        samples: M(s.n, 'frames', `timestamped frames, ${src}`),
        stats: {
          mean: M(s.mean, 'ms', src),
          p50: M(s.p50, 'ms', src),
          p95: M(s.p95, 'ms', src),
          min: M(s.min, 'ms', src),
          max: M(s.max, 'ms', src),
          ...ifFinite('cv', s.cv, (v) => M(v, 'ratio', `stddev / mean, ${src}`)),
          ...(Number.isFinite(ci.low) && Number.isFinite(ci.high)
            ? {
                medianCi: {
                  low: M(ci.low, 'ms', SEQUENCE_METHOD),
                  high: M(ci.high, 'ms', SEQUENCE_METHOD),
                  confidence: confidence(ci.confidence),
                },
              }
            : {}),
        },
      };
    }),
    statistics: timing.groups.map((g) => {
      const estimate = metrics.metrics[`timing.${g.metric}`];
      return {
        metric: g.metric,
        baseline: g.baseline,
        candidate: g.candidate,
        values: M(
          g.n,
          g.baseline === null ? 'frames' : 'rounds',
          g.baseline === null ? 'timestamped frames' : 'complete timestamped ABBA/BAAB rounds, one delta each',
        ),
        ...(estimate ? { estimate } : {}),
        stop: g.stop.reason,
        framesPerArm: M(g.stop.framesPerArm, 'frames', 'frames sampled per arm of this statistic'),
        ...ifFinite('achievedRelativeHalfWidth', g.achieved?.relativeHalfWidth ?? NaN, (v) => M(v, 'ratio', 'CI half-width / |estimate|')),
        ...ifFinite('achievedHalfWidthMs', g.achieved?.halfWidthMs ?? NaN, (v) => M(v, 'ms', 'CI half-width')),
        ...(g.ci
          ? {
              interval: {
                method: `${SEQUENCE_METHOD}; tuned for ${g.stop.horizon} ${g.baseline === null ? 'frames' : 'rounds'} (the frame cap)`,
                confidence: confidence(g.ci.confidence),
                ...ifFinite('low', g.ci.low, (v) => M(v, 'ms', `order statistic ${g.ci!.lowRank} of ${g.ci!.n}`)),
                ...ifFinite('high', g.ci.high, (v) => M(v, 'ms', `order statistic ${g.ci!.highRank} of ${g.ci!.n}`)),
              },
            }
          : {}),
        positionEffect: g.positionEffectMs.flatMap((ms, position) =>
          Number.isFinite(ms)
            ? [
                {
                  position: num(position, 'index', 'Measured', 'place of the frame in its round'),
                  ms: M(
                    ms,
                    'ms',
                    `median over complete rounds of the frame's excess over its round median, arm difference removed, ${src}`,
                  ),
                },
              ]
            : [],
        ),
        minimumDetectableEffect: {
          power: num(MDE_POWER, 'probability', 'Authored', 'conventional 80% power (Cohen 1988)'),
          confidence: confidence(policy.confidence),
          atFrames: g.mde.map((d, k) => ({
            framesPerArm: num(
              d.framesPerArm,
              'frames',
              k === 0 ? 'Measured' : 'Derived',
              k === 0 ? 'frames per arm this run sampled' : `${d.framesPerArm / g.stop.framesPerArm} x the frames this run sampled`,
            ),
            ...ifFinite('ms', d.ms, (v) =>
              M(
                v,
                'ms',
                `smallest shift the confidence sequence excludes 0 for with ${MDE_POWER * 100}% power, from this run's ${g.n} units about their median (binomial power of the order-statistic bound)`,
              ),
            ),
          })),
        },
      };
    }),
    stop: {
      reason: m.stop.reason,
      samples: M(m.samples.length, 'frames', 'frames sampled after warm-up, all arms'),
      seconds: M(m.stop.seconds, 's', 'wall time of the sampling phase'),
      ...(widths.length
        ? { worstRelativeHalfWidth: M(Math.max(...widths), 'ratio', 'widest relative CI half-width over the driven statistics') }
        : {}),
    },
    harness: {
      frameMode: policy.frames,
      blocks: M(m.samplingCalls, 'calls', `page calls of the sampling phase: ${m.blocks.length} block(s) of frames`),
      gpuMsSum: M(timing.gpuMsSum, 'ms', `sum of per-frame GPU timestamp time, ${src}`),
      wallMsSampling: M(m.samplingWallMs, 'ms', 'wall time of the sampling phase, driver round trips included'),
      ...ifFinite('efficiency', timing.efficiency, (v) => M(v, 'ratio', 'sum of GPU timestamp time / sampling wall time')),
      ...ifFinite('overheadMsPerFrame', m.samples.length > 0 ? (m.samplingWallMs - timing.gpuMsSum) / m.samples.length : NaN, (v) =>
        M(v, 'ms', '(sampling wall time - sum of GPU timestamp time) / frames sampled'),
      ),
      missingTimestamps: M(
        timing.missingTimestamps,
        'frames',
        'frames whose timestamp query did not resolve for that frame (never filled in)',
      ),
    },
  };
}

/** frame-trace.json: every sampled frame, raw. */
export function frameTrace(
  header: { schemaVersion: 2; bundleId: string },
  m: Measurement,
  manifest: WorkloadManifest,
  adapter: string,
): FrameTrace {
  const src = `GPU timestamp queries, ${adapter}`;
  return {
    ...header,
    roundOrder: `pairs: ABBA or BAAB per round, a fair coin from mixSeed(manifest seed ${manifest.seed}, group, round) (server/run/sampling-plan.ts roundOrder); single arms: two frames`,
    samples: m.samples.map((s, i) => ({
      index: num(i, 'index', 'Measured', 'sampling order'),
      round: num(s.round, 'index', 'Measured', 'sampling round'),
      position: num(s.position, 'index', 'Measured', 'place of the frame in its round'),
      group: num(s.group, 'index', 'Measured', 'timed statistic this frame belongs to (performance-envelope statistics order)'),
      block: num(s.block, 'index', 'Measured', 'page call (block of rounds) that rendered this frame'),
      arm: s.arm,
      ...(s.gpuMs !== null ? { gpuMs: M(s.gpuMs, 'ms', src) } : {}),
      cpuMs: M(s.cpuMs, 'ms', 'page wall time of the draw call: encoding and submission'),
      wallMs: M(
        s.wallMs,
        'ms',
        m.stop.policy.frames === 'isolated'
          ? "page wall time from this frame's turn to the queue drained"
          : "page wall time from this frame's turn to the next frame's (the last frame: to its block's timestamps resolved)",
      ),
      passes: s.passes.map((p) => ({ uid: p.uid, ms: M(p.ms, 'ms', src) })),
    })),
  };
}
