import type { DecodedTarget } from '../shared/decoded-target.js';
import { interior, views } from '../shared/material-common.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';

/** A stock diagnostic marks a pixel where it differs from the stock render by more than this (linear radiance). */
const ACTS = 0.01;

/**
 * Node slots against the stock materials on the same scene: the largest relative difference of the
 * node-slot render from the stock one over every covered pixel, over the pixels the shadow darkens
 * (stock with and without the light's shadow differ) and over the pixels the clearcoat, sheen and
 * anisotropy lobes change (stock with and without them differ). Relative to max(1, |stock|), so HDR highlights
 * are held to the half float's relative precision.
 */
export function materialSlotsMetrics(inputs: MetricInputs, out: MetricSet): void {
  const regions = ['all', 'shadow', 'lobes'] as const;
  const v = views(inputs, ['hdr', 'stock', 'stock-unshadowed', 'stock-no-lobes']);
  if (typeof v === 'string') return regions.forEach((r) => out.missing(`slots.${r}.max-relative-difference`, v));
  const [slots, stock, unshadowed, noLobes] = v as DecodedTarget[];
  const covered = interior(stock!);
  const differs = (other: DecodedTarget, i: number) =>
    [0, 1, 2].some((c) => Math.abs(stock!.data[i * stock!.channels + c]! - other.data[i * other.channels + c]!) > ACTS);
  const inRegion = {
    all: () => true,
    shadow: (i: number) => differs(unshadowed!, i),
    lobes: (i: number) => differs(noLobes!, i),
  };
  const what = {
    all: 'every covered pixel',
    shadow: `the pixels the shadow changes (stock with and without the light's shadow differ by > ${ACTS})`,
    lobes: `the pixels the clearcoat, sheen and anisotropy lobes change (stock with and without them differ by > ${ACTS})`,
  };
  for (const region of regions) {
    let max = 0;
    let pixels = 0;
    for (let i = 0; i < covered.length; i++) {
      if (!covered[i] || !inRegion[region](i)) continue;
      pixels++;
      for (let c = 0; c < 3; c++) {
        const s = stock!.data[i * stock!.channels + c]!;
        max = Math.max(max, Math.abs(slots!.data[i * slots!.channels + c]! - s) / Math.max(1, Math.abs(s)));
      }
    }
    out.put(`slots.${region}.pixels`, pixels, 'pixels', 'Measured', `${what[region]}, ${inputs.adapter}`);
    const key = `slots.${region}.max-relative-difference`;
    if (pixels === 0) out.missing(key, `no pixel in ${what[region]}: nothing to compare`);
    else
      out.put(
        key,
        max,
        'relative radiance',
        'Measured',
        `max channel |node slots - stock material| / max(1, |stock|) over ${pixels} pixels: ${what[region]}, ${inputs.adapter}`,
      );
  }
}
