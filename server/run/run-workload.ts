import os from 'node:os';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import { PageCallError } from '../browser/page-session.js';
import { adapterLabel, classifyAdapter } from '../bundle/adapter-class.js';
import { buildBundle } from '../bundle/build-bundle.js';
import { limitationsOf } from '../bundle/limitations.js';
import { storeReadbacks } from '../bundle/render-target-files.js';
import { writeBundle } from '../bundle/write-bundle.js';
import { claimVerdicts } from '../gates/claim-verdicts.js';
import { effectiveGates } from '../gates/effective-gates.js';
import { evaluateConfiguration, evaluateGate } from '../gates/evaluate-gates.js';
import type { Measurement, RunResult } from '../measurement.js';
import { computeMetrics } from '../metrics/compute-metrics.js';
import { PhaseClock } from './job-phases.js';
import { measure, type Progress } from './measure.js';
import { type LoadedModule, loadModule } from './module-run.js';
import { analyseTiming } from './timing-analysis.js';
import type { WorkloadRuntime } from './workload-runtime.js';

export interface RunControl {
  /** Aborting closes the page: pending page calls fail with kind 'cancelled' and nothing is written. */
  signal?: AbortSignal;
  /** Called with the bundle id just before the bundle is written; throwing stops the write. */
  beforeWrite?: (bundleId: string) => void | Promise<void>;
  /** Who is measuring: recorded in the bundle. The CLI leaves it out. */
  producer?: { workerId: string; host: string; lane: string };
  /** About this many frames per page call instead of one block per look of the stopping rule (the bench compares both). */
  framesPerCall?: number;
  /** Called with the measurement once it is taken, before its bundle is built (the falsifier tests perturb its readbacks). */
  onMeasured?: (measurement: Measurement) => void;
  /**
   * Whether another job may follow on this runtime (absent: one may): its page is then opened while
   * this one reads back. false where none follows, since a page opened for no job costs a renderer
   * process and three's modules (about a CPU-second on a software adapter) for nothing.
   */
  jobMayFollow?: boolean;
}

/** Metrics, gates and configuration checks from one measurement: what a bundle's verdicts rest on. */
export function evaluateMeasurement(measurement: Measurement, manifest: WorkloadManifest) {
  const adapterClass = classifyAdapter(measurement.info);
  const adapter = adapterLabel(measurement.info);
  const timing = analyseTiming(measurement, manifest);
  const computed = computeMetrics(measurement, manifest, timing, adapter);
  const ctx = { adapterClass, unavailable: computed.set.unavailable };
  const gates = effectiveGates(manifest).map((g) => evaluateGate(g, computed.set.metrics[g.metric], ctx));
  const configuration = (manifest.configuration ?? []).map((c) => evaluateConfiguration(c, computed.set.metrics[c.metric], ctx));
  return { adapterClass, adapter, timing, computed, gates, configuration };
}

/** The one path from a validated manifest to a written, verified bundle (CLI and service alike). */
export async function runWorkload(
  runtime: WorkloadRuntime,
  manifest: WorkloadManifest,
  outDir: string,
  progress: Progress = () => undefined,
  control: RunControl = {},
): Promise<RunResult> {
  const { signal } = control;
  const cancelled = () => new PageCallError(`cancelled: ${String(signal?.reason ?? 'aborted')}`, 'cancelled');
  if (signal?.aborted) throw cancelled();
  const startedAt = new Date().toISOString();
  const clock = new PhaseClock();
  const launchesBefore = runtime.launches;
  const acquireStarted = performance.now();
  const { harness, driver } = await runtime.acquire();
  const launched = runtime.launches > launchesBefore;
  clock.add(
    launched ? 'browser-launch' : 'browser-reuse',
    performance.now() - acquireStarted,
    launched ? `${driver.version} launched` : `${driver.version}, already running`,
  );
  const pageStarted = performance.now();
  const { session, opened } = await runtime.page(driver, harness, manifest.graph.kind);
  clock.add('page-load', performance.now() - pageStarted, opened);
  let succeeded = false;
  let module: LoadedModule | null = null;
  const kill = () => void session.kill(cancelled());
  signal?.addEventListener('abort', kill, { once: true });
  try {
    // Cancelled while the browser launched or the page opened: the listener came too late to hear it.
    if (signal?.aborted) throw cancelled();
    if (manifest.graph.kind === 'module')
      module = await clock.time(
        'module-bundle',
        () => loadModule(manifest, harness, session),
        (m) => `${m.bundle.closure.length} source file(s) bundled and imported by the page`,
      );
    // The next job's page loads from the end of sampling: readback, extremes, metrics and the bundle
    // build are untimed, so a page loading beside them changes no measured frame.
    const measurement = await measure(session, harness, manifest, progress, clock, {
      framesPerCall: control.framesPerCall,
      onSampled: () => {
        if (control.jobMayFollow !== false) runtime.timedWorkDone?.(driver, harness);
      },
    }).catch((err: unknown) => {
      throw module ? module.explain(err, session.blockedRequests) : err;
    });
    module?.checkConfined(session.blockedRequests);
    control.onMeasured?.(measurement);
    progress(0.9, 'evaluating gates');
    // Encoded on zlib's threads while the metrics are computed here; awaited by the bundle build.
    const storedReadbacks = storeReadbacks(measurement);
    storedReadbacks.catch(() => undefined);
    const gatesStarted = performance.now();
    const { adapterClass, adapter, timing, computed, gates, configuration } = evaluateMeasurement(measurement, manifest);
    const verdicts = claimVerdicts(gates, { adapterClass, timestampQuerySupported: measurement.info.timestampQuerySupported });
    clock.add('metrics-and-gates', performance.now() - gatesStarted, `${gates.length} gates`);
    if (session.blockedRequests.length > 0) {
      measurement.events.push({
        at: new Date().toISOString(),
        event: 'requests-blocked',
        detail: session.blockedRequests.map((b) => `${b.url} (${b.blockedBy})`).join(' '),
      });
    }
    const bundleStarted = performance.now();
    const bundle = await buildBundle({
      manifest,
      measurement,
      timing,
      computed,
      gates,
      configuration,
      verdicts,
      limitations: limitationsOf(measurement, adapterClass, timing, driver.runtime, manifest.requires),
      adapterClass,
      browser: { runtime: driver.runtime, version: driver.version, flags: driver.flags, automationSurface: driver.automationSurface },
      startedAt,
      finishedAt: new Date().toISOString(),
      producer: control.producer ?? { workerId: `cli-${process.pid}`, host: os.hostname(), lane: 'local' },
      phases: clock.entries,
      bundleStarted,
      storedReadbacks,
      moduleSources: module
        ? { entry: module.bundle.closure[0]!.path, bundleSha256: module.bundle.codeSha256, files: module.bundle.closure }
        : null,
    });
    clock.entries.push(bundle.buildPhase);
    if (signal?.aborted) throw cancelled();
    await control.beforeWrite?.(bundle.bundleId);
    progress(0.95, 'writing bundle');
    const dir = await clock.time(
      'bundle-write',
      () => writeBundle(bundle, outDir),
      `${bundle.files.length + 1} files written, synced and verified`,
    );
    progress(1, 'done');
    succeeded = true;
    return { bundleId: bundle.bundleId, dir, envelope: bundle.envelope, gates, adapter, phases: clock.entries };
  } finally {
    signal?.removeEventListener('abort', kill);
    module?.close();
    // A page that ran a user's module is never kept for another job.
    await runtime.release(session, manifest.graph.kind, driver, succeeded && !signal?.aborted && !module);
  }
}
