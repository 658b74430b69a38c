import { coverage, erode, type Rgba } from '../../server/image/material-measures.js';
import type { DecodedTarget } from './decoded-target.js';
import { BUILT_FACTS } from './facts.js';
import { colorAttachmentBytesPerSample } from './material-formulas.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView } from './metric-set.js';

/** Helpers every material mechanism shares: views, coverage, facts and the attachment ledger. */

export function views(inputs: MetricInputs, names: string[]): DecodedTarget[] | string {
  const found = names.map((n) => primaryView(inputs, n));
  const missing = names.filter((_, i) => !found[i]);
  if (missing.length) return `readback of ${missing.map((n) => `${inputs.primary}.${n}`).join(', ')} missing`;
  const [first] = found as DecodedTarget[];
  const odd = (found as DecodedTarget[]).find((t) => t.width !== first!.width || t.height !== first!.height);
  if (odd) return `views differ in size (${odd.name} is ${odd.width}x${odd.height}, ${first!.name} ${first!.width}x${first!.height})`;
  return found as DecodedTarget[];
}

/** Covered pixels of a view, shrunk by `margin` so silhouette and edge pixels are left out. */
export function interior(t: Rgba, margin = 0): Uint8Array {
  const c = coverage(t);
  return margin > 0 ? erode(c, t.width, t.height, margin) : c;
}

export function fact(inputs: MetricInputs, key: string): number | undefined {
  return primaryFacts(inputs)[key];
}

/**
 * From the primary arm's passes as built: colour attachments whose type is not HalfFloatType
 * (HDR buffers stay half float until tone mapping), and each pass's colour-attachment bytes per
 * sample against the device's maxColorAttachmentBytesPerSample.
 */
export function attachmentMetrics(inputs: MetricInputs, out: MetricSet): void {
  const arm = inputs.build.arms.find((a) => a.name === inputs.primary);
  if (!arm) {
    for (const k of [
      'materials.hdr-attachments-not-half-float',
      'derived.color-attachment-bytes-per-sample',
      'materials.color-attachment-bytes-over-limit',
    ])
      out.missing(k, `arm ${inputs.primary} was not built`);
    return;
  }
  const colour = arm.passes.flatMap((p) =>
    p.attachments.filter((a) => a.format !== 'DepthFormat' && a.format !== 'DepthStencilFormat').map((a) => ({ pass: p.name, ...a })),
  );
  const notHalf = colour.filter((a) => a.type !== 'HalfFloatType');
  out.put(
    'materials.hdr-attachments-not-half-float',
    notHalf.length,
    'attachments',
    'Measured',
    `colour attachments of arm ${inputs.primary}'s passes as built whose type is not HalfFloatType (${colour.length} checked)${notHalf.length ? `: ${notHalf.map((a) => `${a.pass}/${a.name} ${a.type}`).join(', ')}` : ''}`,
  );

  let worst = 0;
  let worstPass = '';
  try {
    for (const p of arm.passes) {
      const list = p.attachments.filter((a) => a.format !== 'DepthFormat' && a.format !== 'DepthStencilFormat');
      // A post pass lists its internal targets, each rendered alone: they are not one MRT.
      const bytes =
        p.kind === 'post' ? Math.max(0, ...list.map((a) => colorAttachmentBytesPerSample([a]))) : colorAttachmentBytesPerSample(list);
      if (bytes > worst) {
        worst = bytes;
        worstPass = p.name;
      }
    }
  } catch (err) {
    out.missing('derived.color-attachment-bytes-per-sample', (err as Error).message);
    out.missing('materials.color-attachment-bytes-over-limit', (err as Error).message);
    return;
  }
  out.put(
    'derived.color-attachment-bytes-per-sample',
    worst,
    'bytes',
    'Derived',
    `WebGPU colour-attachment bytes per sample (byte cost at component alignment, summed over the MRT) of the widest pass, ${worstPass}, from its attachments' formats as built`,
  );
  const limit = fact(inputs, BUILT_FACTS.limitMaxColorAttachmentBytesPerSample);
  if (limit === undefined)
    out.missing('materials.color-attachment-bytes-over-limit', 'the page did not report maxColorAttachmentBytesPerSample');
  else
    out.put(
      'materials.color-attachment-bytes-over-limit',
      worst - limit,
      'bytes',
      'Derived',
      `bytes per sample ${worst} minus this device's maxColorAttachmentBytesPerSample ${limit}, ${inputs.adapter}`,
    );
}
