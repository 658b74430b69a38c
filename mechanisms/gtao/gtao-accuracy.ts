import { extremeArmName, variantName } from '../../schemas/arm-plan.js';
import { sweepGrid } from '../../schemas/manifest.js';
import { maskedStats } from '../../server/image/ao-measures.js';
import { boxDownsample } from '../../server/image/downsample.js';
import { squaredErrorMap, tileBootstrap } from '../../server/image/error-metrics.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { probesOf, receiverBand } from './gtao-probes.js';
import { AO_VIEW } from './probe-views.js';

/**
 * Accuracy beyond the sweep's own error view: every sweep variant's visibility and final image
 * against the supersampled reference (whichever the sweep does not already score), and each
 * extreme's visibility behaviour.
 */
export function gtaoAccuracyMetrics(inputs: MetricInputs, out: MetricSet): void {
  const { manifest } = inputs;
  const sweep = manifest.sweep;
  if (sweep) {
    for (const view of [AO_VIEW.visibility, AO_VIEW.hdr].filter((v) => v !== sweep.error.view)) {
      const ref = inputs.targets.get(`reference.${view}`);
      sweepGrid(sweep.parameters).forEach((_, i) => {
        const name = variantName(i);
        const key = `sweep.${name}.${view}-rmse`;
        const test = inputs.targets.get(`${name}.${view}`);
        if (!ref || !test) return out.missing(key, `readback ${ref ? `${name}.${view}` : `reference.${view}`} missing`);
        const reference = boxDownsample(ref, sweep.reference.supersample);
        if (reference.width !== test.width || reference.height !== test.height)
          return out.missing(key, `variant ${name} and the reference differ in size`);
        const ci = tileBootstrap(test, reference, squaredErrorMap, { tile: sweep.error.tilePixels, seed: manifest.seed, confidence: 0.95 });
        const src = `RMSE of ${name}.${view} against the ${sweep.reference.supersample}x supersampled reference's ${view} (box-filtered), bootstrap over ${ci.tiles} tiles of ${sweep.error.tilePixels}px, ${inputs.adapter}`;
        const bound = (v: number) => ({ value: Math.sqrt(v), unit: 'linear', label: 'Measured' as const, source: src });
        out.put(key, Math.sqrt(ci.estimate), 'linear', 'Measured', src, {
          low: bound(ci.low),
          high: bound(ci.high),
          confidence: { value: ci.confidence, unit: 'probability', label: 'Authored', source: 'error CI confidence' },
        });
      });
    }
  }

  // Extremes: stated behaviour, beside the automatic NaN/overflow gates.
  for (const e of manifest.extremes ?? []) {
    const p = probesOf(inputs, extremeArmName(e.id));
    if (typeof p === 'string') continue;
    const s = maskedStats(p.visibility, p.surface);
    if (s.n === 0) continue;
    out.put(
      `extremes.${e.id}.visibility-mean`,
      s.mean,
      'visibility',
      'Measured',
      `mean AO visibility over ${s.n} non-sky pixels of extreme ${e.id}, ${inputs.adapter}`,
    );
    out.put(
      `extremes.${e.id}.visibility-min`,
      s.min,
      'visibility',
      'Measured',
      `minimum AO visibility over ${s.n} non-sky pixels of extreme ${e.id}, ${inputs.adapter}`,
    );
    const contact = maskedStats(p.visibility, receiverBand(p, 0, 0.15, 1));
    if (contact.n > 0)
      out.put(
        `extremes.${e.id}.contact-visibility`,
        contact.mean,
        'visibility',
        'Measured',
        `mean AO visibility over ${contact.n} receiver pixels within 0.15 of an occluder, extreme ${e.id}, ${inputs.adapter}`,
      );
  }
}
