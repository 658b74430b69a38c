import type { GraphKind, WorkloadManifest } from '../../schemas/manifest.js';
import { scanValues, type ScanResult } from '../image/readback.js';
import type { Measurement } from '../run/measure.js';
import type { TimingAnalysis } from '../run/timing-analysis.js';
import { auroraSlabMetrics } from './aurora-slab.js';
import { decodeTarget, type DecodedTarget } from './decoded-target.js';
import { gtaoMetrics } from './gtao.js';
import { materialPlateMetrics } from './material-plate.js';
import { MetricSet, type MetricInputs } from './metric-set.js';

const MECHANISMS: Record<GraphKind, (inputs: MetricInputs, out: MetricSet) => void> = {
  'material-plate': materialPlateMetrics,
  gtao: gtaoMetrics,
  'aurora-slab': auroraSlabMetrics,
};

export interface ComputedMetrics {
  set: MetricSet;
  targets: DecodedTarget[];
  scans: Map<string, ScanResult>;
}

/** Every metric a run can gate on: readback health, timing, graph structure, then the mechanism's own. */
export function computeMetrics(m: Measurement, manifest: WorkloadManifest, timing: TimingAnalysis, adapter: string): ComputedMetrics {
  const set = new MetricSet();
  const targets = m.readbacks.map(decodeTarget);
  const scans = new Map(targets.map((t, i) => [t.name, scanValues(t.data, t.channels, { type: m.readbacks[i]!.texelType })]));

  let nonFinite = 0;
  for (const s of scans.values()) nonFinite += s.nan + s.posInf + s.negInf;
  set.put('readback.non-finite-values', nonFinite, 'values', 'Measured', `NaN and Inf values counted over ${targets.length} readback targets (${targets.map((t) => t.name).join(', ')}), ${adapter}`);

  for (const arm of timing.arms) {
    if (arm.summary) {
      const { p50, medianCi } = arm.summary;
      set.put(`timing.${arm.name}.p50`, p50, 'ms', 'Measured', `median GPU timestamp time per frame of arm ${arm.name} over ${arm.summary.n} frames, ${adapter}`, {
        low: { value: medianCi.low, unit: 'ms', label: 'Measured', source: 'seeded percentile bootstrap of the median' },
        high: { value: medianCi.high, unit: 'ms', label: 'Measured', source: 'seeded percentile bootstrap of the median' },
        confidence: { value: medianCi.confidence, unit: 'probability', label: 'Authored', source: 'manifest framePolicy.confidence' },
      });
    } else set.missing(`timing.${arm.name}.p50`, 'no frame of this arm produced a GPU timestamp');
  }
  if (manifest.comparison) {
    const key = `timing.${manifest.comparison.metric}`;
    const d = timing.delta;
    if (d?.ci) {
      const src = `median of ${d.pairs} paired ABBA deltas (${d.candidate} - ${d.baseline}), seeded percentile bootstrap`;
      set.put(key, d.ci.estimate, 'ms', 'Measured', `${src}, ${adapter}`, {
        low: { value: d.ci.low, unit: 'ms', label: 'Measured', source: src },
        high: { value: d.ci.high, unit: 'ms', label: 'Measured', source: src },
        confidence: { value: d.ci.confidence, unit: 'probability', label: 'Authored', source: 'manifest framePolicy.confidence' },
      });
    } else set.missing(key, 'no complete timestamp pair was measured');
  }

  for (const arm of m.build.arms) {
    for (const [node, count] of Object.entries(arm.nodeCounts)) {
      const slug = node.replace(/Node$/, '').replace(/([a-z])([A-Z])/g, '$1-$2').toLowerCase();
      set.put(`graph.${arm.name}.${slug}-nodes`, count, 'nodes', 'Measured', `${node} instances reachable from arm ${arm.name}'s output graph as built in the page`);
    }
  }

  MECHANISMS[manifest.graph.kind]({ manifest, build: m.build, targets: new Map(targets.map((t) => [t.name, t])), adapter }, set);
  return { set, targets, scans };
}
