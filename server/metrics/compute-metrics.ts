import { auroraProbeMetrics } from '../../mechanisms/aurora-probe/metrics.js';
import { auroraSlabMetrics } from '../../mechanisms/aurora-slab/metrics.js';
import { fluidFireMetrics } from '../../mechanisms/fluid-fire/metrics.js';
import { gtaoMetrics } from '../../mechanisms/gtao/metrics.js';
import { hologramMetrics } from '../../mechanisms/hologram/metrics.js';
import { lensFlareMetrics } from '../../mechanisms/lens-flare/metrics.js';
import { materialAtlasMetrics } from '../../mechanisms/material-atlas/metrics.js';
import { materialColorMetrics } from '../../mechanisms/material-color/metrics.js';
import { materialInstancesMetrics } from '../../mechanisms/material-instances/metrics.js';
import { materialLayersMetrics } from '../../mechanisms/material-layers/metrics.js';
import { materialLeasesMetrics } from '../../mechanisms/material-leases/metrics.js';
import { materialLedgerMetrics } from '../../mechanisms/material-ledger/metrics.js';
import { materialPhysicsMetrics } from '../../mechanisms/material-physics/metrics.js';
import { materialPlateMetrics } from '../../mechanisms/material-plate/metrics.js';
import { materialProbeMetrics } from '../../mechanisms/material-probe/metrics.js';
import { materialSlotsMetrics } from '../../mechanisms/material-slots/metrics.js';
import { materialTerrainMetrics } from '../../mechanisms/material-terrain/metrics.js';
import { moduleMetrics } from '../../mechanisms/module/metrics.js';
import { reentryMetrics } from '../../mechanisms/reentry/metrics.js';
import type { MechanismKind } from '../../mechanisms/registry.js';
import { type DecodedTarget, decodeTarget, scanReadback } from '../../mechanisms/shared/decoded-target.js';
import { memoized } from '../../mechanisms/shared/memo.js';
import { type MechanismMetrics, MetricSet } from '../../mechanisms/shared/metric-set.js';
import { sparkPoolMetrics } from '../../mechanisms/spark-pool/metrics.js';
import { extremeIdOf, primaryArmName } from '../../schemas/arm-plan.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import { halfOverflowOf, nonFiniteOf, type ScanResult } from '../image/readback.js';
import type { Measurement, TimingAnalysis } from '../measurement.js';
import { deviceLossMetrics } from './device-loss.js';
import { frameQuantileMetrics } from './frame-quantiles.js';
import { genericMetrics } from './generic-metrics.js';
import { pipelineMetrics } from './pipeline-metrics.js';
import { samplingRecordMetrics } from './sampling-record.js';
import { type SweepOutcome, sweepMetrics } from './sweep-metrics.js';
import { timingMetrics } from './timing-metrics.js';

/** Each registered mechanism's own metrics: a kind without them does not compile. */
const MECHANISMS: { [K in MechanismKind]: MechanismMetrics } = {
  'material-plate': materialPlateMetrics,
  'material-probe': materialProbeMetrics,
  'material-color': materialColorMetrics,
  'material-ledger': materialLedgerMetrics,
  'material-instances': materialInstancesMetrics,
  'material-terrain': materialTerrainMetrics,
  'material-atlas': materialAtlasMetrics,
  'material-physics': materialPhysicsMetrics,
  'material-slots': materialSlotsMetrics,
  'material-layers': materialLayersMetrics,
  'material-leases': materialLeasesMetrics,
  gtao: gtaoMetrics,
  'aurora-slab': auroraSlabMetrics,
  'aurora-probe': auroraProbeMetrics,
  'lens-flare': lensFlareMetrics,
  hologram: hologramMetrics,
  'spark-pool': sparkPoolMetrics,
  'fluid-fire': fluidFireMetrics,
  reentry: reentryMetrics,
  module: moduleMetrics,
};

/** The mechanism that computes a graph kind's own metrics from its inputs. */
export const mechanismOf = (kind: MechanismKind): MechanismMetrics => MECHANISMS[kind];

export interface ComputedMetrics {
  set: MetricSet;
  targets: DecodedTarget[];
  scans: Map<string, ScanResult>;
  sweep: SweepOutcome | null;
}

/** Readback health over a set of targets: non-finite values and half-float overflow. */
export function readbackMetrics(
  prefix: string,
  targets: DecodedTarget[],
  scans: Map<string, ScanResult>,
  adapter: string,
  out: MetricSet,
): void {
  if (targets.length === 0) {
    // No readback is no evidence of health: zero NaNs over zero values would be a PASS from nothing.
    for (const k of ['non-finite-values', 'half-overflow']) out.missing(`${prefix}.${k}`, 'no readback target was captured');
    return;
  }
  const list = targets.map((t) => t.name).join(', ');
  const sum = (f: (s: ScanResult) => number) => targets.reduce((n, t) => n + f(scans.get(t.name)!), 0);
  out.put(
    `${prefix}.non-finite-values`,
    sum(nonFiniteOf),
    'values',
    'Measured',
    `NaN and Inf values over ${targets.length} readback targets (${list}), ${adapter}`,
  );
  out.put(
    `${prefix}.half-overflow`,
    sum(halfOverflowOf),
    'values',
    'Measured',
    `values beyond half-float range (Inf in float16 targets, |x| > 65504 in float32 ones) over ${list}, ${adapter}`,
  );
}

// A readback is never changed once measured: evaluating a measurement again (a gate re-run on a
// stored run, a falsifier that replaces one readback) decodes and scans only readbacks it has not seen.
const decodedOnce = memoized(decodeTarget);
const scannedOnce = memoized(scanReadback);

/** Every metric a run can gate on: readback health, timing, graph structure, then the mechanism's own. */
export function computeMetrics(m: Measurement, manifest: WorkloadManifest, timing: TimingAnalysis, adapter: string): ComputedMetrics {
  const set = new MetricSet();
  const targets = m.readbacks.map(decodedOnce);
  const scans = new Map(m.readbacks.map((r) => [r.name, scannedOnce(r)]));
  const roleOf = new Map(m.plan.arms.map((a) => [a.name, a]));

  readbackMetrics(
    'readback',
    targets.filter((t) => roleOf.get(t.arm)?.role !== 'extreme'),
    scans,
    adapter,
    set,
  );
  for (const arm of m.plan.arms.filter((a) => a.role === 'extreme')) {
    readbackMetrics(
      `extremes.${extremeIdOf(arm.name)}`,
      targets.filter((t) => t.arm === arm.name),
      scans,
      adapter,
      set,
    );
  }
  timingMetrics(timing, adapter, set);
  pipelineMetrics(m, set);
  samplingRecordMetrics(m, adapter, set);
  deviceLossMetrics(m.deviceLoss, adapter, set);

  const byName = new Map(targets.map((t) => [t.name, t]));
  // A view an arm takes from another (its plan's viewsFrom) reads as that arm's readback under its own name.
  for (const a of m.plan.arms) {
    for (const view of a.viewsFrom?.views ?? []) {
      const drawn = byName.get(`${a.viewsFrom!.arm}.${view}`);
      if (drawn) byName.set(`${a.name}.${view}`, drawn);
    }
  }
  const sweep = sweepMetrics(m, manifest, byName, set, adapter);
  const inputs = { manifest, build: m.build, targets: byName, adapter, primary: primaryArmName(manifest) };
  MECHANISMS[manifest.graph.kind](inputs, set);
  const requested = [...manifest.gates, ...(manifest.configuration ?? [])].map((g) => g.metric);
  frameQuantileMetrics(m, requested, adapter, set);
  genericMetrics({ ...inputs, scans, requested }, set);
  return { set, targets, scans, sweep };
}
