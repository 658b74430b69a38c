import type { MetricValue } from '../../schemas/bundle-files.js';
import type { PageBuildResult } from '../../schemas/page-protocol.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import type { NumberLabel } from '../../schemas/labelled.js';
import type { DecodedTarget } from './decoded-target.js';

/** Everything a mechanism may compute its metrics from. */
export interface MetricInputs {
  manifest: WorkloadManifest;
  build: PageBuildResult;
  targets: Map<string, DecodedTarget>;
  adapter: string;
}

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

export function target(inputs: MetricInputs, name: string): DecodedTarget | undefined {
  return inputs.targets.get(name);
}
