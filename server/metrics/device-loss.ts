import type { MetricSet } from '../../mechanisms/shared/metric-set.js';
import type { DeviceLossRun, FrameExecutionRecord, ProbeReadback } from '../../schemas/device-loss.js';
import type { TexelType } from '../../schemas/page-protocol.js';
import { bytesPerChannel, toFloat32, unpadRows } from '../image/readback.js';

/** One rounding step of a texel type at a value: float16 has 10 mantissa bits (IEEE 754-2008 binary16), subnormal step 2^-24. */
export function quantum(type: TexelType, x: number): number {
  if (type === 'uint8') return 1 / 255;
  const bits = type === 'float16' ? 10 : 23;
  const minExp = type === 'float16' ? -14 : -126;
  const a = Math.abs(x);
  return 2 ** (Math.max(minExp, a > 0 ? Math.floor(Math.log2(a)) : minExp) - bits);
}

/** A probe view's texels as linear floats, rows unpadded. */
const decoded = (r: ProbeReadback) =>
  toFloat32(
    unpadRows(new Uint8Array(Buffer.from(r.base64, 'base64')), r.width, r.height, 4 * bytesPerChannel(r.texelType), r.bytesPerRow),
    r.texelType,
  );

/** Largest difference of two reads of one view, in rounding steps of its texel type at the earlier value (Infinity on a size change or a non-finite texel). */
export function maxQuantumDifference(before: ProbeReadback, after: ProbeReadback): number {
  if (before.width !== after.width || before.height !== after.height || before.texelType !== after.texelType) return Infinity;
  const [a, b] = [decoded(before), decoded(after)];
  let worst = 0;
  for (let i = 0; i < a.length; i++) {
    const d = Math.abs(a[i]! - b[i]!) / quantum(before.texelType, a[i]!);
    worst = Math.max(worst, Number.isNaN(d) ? Infinity : d);
  }
  return worst;
}

/** The seed's FrameExecutionRecord fields a device loss must carry that this record lacks (every one when there is none). */
export function recordMismatches(record: FrameExecutionRecord | null, views: string[]): string[] {
  if (!record) return ['no record'];
  const out: string[] = [];
  const targets = Object.entries(record.targetStatusById);
  const leases = Object.values(record.leaseDispositionById);
  if (record.overallStatus !== 'device-lost') out.push(`overallStatus ${record.overallStatus}`);
  if (!views.every((v) => record.targetStatusById[v] === 'device-lost') || targets.some(([, s]) => s !== 'device-lost'))
    out.push('a target not device-lost');
  if (record.cancelledActions.length === 0) out.push('no cancelled dependent action');
  if (leases.length === 0 || leases.some((d) => d !== 'lost-generation')) out.push('a lease not lost-generation');
  if (!record.lostReason) out.push('no lost reason from GPUDeviceLostInfo');
  return out;
}

/** Device-loss metrics from the page's probe: the record as measured, frames under a new generation, and their agreement with the frame before. */
export function deviceLossMetrics(run: DeviceLossRun | undefined, adapter: string, set: MetricSet): void {
  if (!run) return;
  const views = run.before.map((b) => b.view);
  const mismatches = recordMismatches(run.record, views);
  set.put(
    'device-loss.record-mismatches',
    mismatches.length,
    'fields',
    'Measured',
    `FrameExecutionRecord after device.destroy() (lost reason ${run.record?.lostReason ?? 'none'})${mismatches.length ? `: ${mismatches.join('; ')}` : ''}, ${adapter}`,
  );
  const lostGeneration = run.record?.generation ?? 1;
  const rebuilt = run.after.filter((a) => a.generation > lostGeneration);
  set.put(
    'device-loss.rebuilt-generation-views',
    rebuilt.length,
    'views',
    'Measured',
    `views drawn and read back under a generation after the lost one${run.afterError ? ` (${run.afterError})` : ''}, ${adapter}`,
  );
  const pairs = run.before.map((b) => [b, rebuilt.find((a) => a.view === b.view)] as const);
  const diffs = pairs.map(([b, a]) => ({ view: b.view, d: a ? maxQuantumDifference(b, a) : Infinity }));
  if (rebuilt.length === 0) set.missing('device-loss.rebuilt-max-quantum-difference', 'no view was read back under a new generation');
  else
    set.put(
      'device-loss.rebuilt-max-quantum-difference',
      Math.max(...diffs.map((x) => x.d)),
      'quanta',
      'Measured',
      `largest difference of the rebuilt frame's views from the frame before the loss, in rounding steps of each view's texel type (${diffs.map((x) => `${x.view}: ${x.d}`).join(', ')}), ${adapter}`,
    );
}
