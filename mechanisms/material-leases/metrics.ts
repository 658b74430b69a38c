import type { DecodedTarget } from '../shared/decoded-target.js';
import { fact, views } from '../shared/material-common.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { causeField } from './field.js';

/**
 * A leased resource is never overwritten in place: the leased map read back before (`hdr`) and
 * after the next generation is produced must not change; the leased map and the next generation's
 * map must each equal the field the manifest states for their generation (the producer did run);
 * and the next generation's render target, read from the page's own objects, is not the leased one.
 */
export function materialLeasesMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'material-leases') return;
  const keys = ['leases.leased-change', 'leases.leased-generation-error', 'leases.next-generation-error'];
  const v = views(inputs, ['hdr', 'leased-after', 'next']);
  if (typeof v === 'string') keys.forEach((k) => out.missing(k, v));
  else {
    const [before, after, next] = v as DecodedTarget[];
    let change = 0;
    let leasedError = 0;
    let nextError = 0;
    for (let i = 0; i < before!.width * before!.height; i++) {
      const u = ((i % before!.width) + 0.5) / before!.width;
      const at = (t: DecodedTarget) => t.data[i * t.channels]!;
      change = Math.max(change, Math.abs(at(after!) - at(before!)));
      leasedError = Math.max(leasedError, Math.abs(at(before!) - causeField(g, u, 0)));
      nextError = Math.max(nextError, Math.abs(at(next!) - causeField(g, u, 1)));
    }
    const src = `over ${before!.width} x ${before!.height} texels, ${inputs.adapter}`;
    out.put(keys[0]!, change, 'field value', 'Measured', `max |leased map after the next generation - before it| ${src}`);
    out.put(keys[1]!, leasedError, 'field value', 'Measured', `max |leased map - Derived f(u, 0)| of the manifest's field ${src}`);
    out.put(keys[2]!, nextError, 'field value', 'Measured', `max |next generation's map - Derived f(u, 1)| of the manifest's field ${src}`);
  }
  const inPlace = fact(inputs, 'built.lease.next-generation-in-leased-target');
  if (inPlace === undefined) out.missing('leases.in-place-generations', 'the page did not report the generation targets');
  else
    out.put(
      'leases.in-place-generations',
      inPlace,
      'generations',
      'Measured',
      "generations rendered into the render target the material holds leased, read from the page's own objects",
    );
}
