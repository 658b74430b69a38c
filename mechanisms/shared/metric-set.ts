import type { MetricValue } from '../../schemas/bundle-files.js';
import type { NumberLabel } from '../../schemas/labelled.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import type { PageBuildResult } from '../../schemas/page-protocol.js';
import type { DecodedTarget } from './decoded-target.js';

/** Everything a mechanism may compute its metrics from. */
export interface MetricInputs {
  manifest: WorkloadManifest;
  build: PageBuildResult;
  /** Readbacks keyed `<arm>.<view>`. */
  targets: Map<string, DecodedTarget>;
  adapter: string;
  /** The arm whose graph the mechanism's claims are about. */
  primary: string;
}

/** What each mechanism's metrics module exports: its metrics, computed from the inputs into the set. */
export type MechanismMetrics = (inputs: MetricInputs, out: MetricSet) => void;

/** Collects metrics, and says why a metric could not be produced instead of inventing it. */
export class MetricSet {
  readonly metrics: Record<string, MetricValue> = {};
  readonly unavailable: { metric: string; reason: string }[] = [];

  put(key: string, value: number, unit: string, label: NumberLabel, source: string, ci?: MetricValue['ci']): void {
    if (!Number.isFinite(value)) {
      this.missing(key, `computed value is not finite (${value}) from ${source}`);
      return;
    }
    this.metrics[key] = ci ? { value, unit, label, source, ci } : { value, unit, label, source };
  }

  missing(key: string, reason: string): void {
    this.unavailable.push({ metric: key, reason });
  }
}

/** A view of the primary arm. */
export function primaryView(inputs: MetricInputs, view: string): DecodedTarget | undefined {
  return inputs.targets.get(`${inputs.primary}.${view}`);
}

/** What the page read from the primary arm's built objects. */
export function primaryFacts(inputs: MetricInputs): Record<string, number> {
  return inputs.build.arms.find((a) => a.name === inputs.primary)?.facts ?? {};
}

/** The seed's numbers the manifest wrote under `seedValues.<key>` (Authored), or why they cannot be used. */
export function seedValues(inputs: MetricInputs, key: string, count?: number): number[] | string {
  const v = inputs.manifest.seedValues?.[key];
  if (!v) return `the manifest states no seedValues.${key}`;
  if (count !== undefined && v.values.length !== count) return `seedValues.${key} has ${v.values.length} values, ${count} expected`;
  return v.values;
}
