import { lumaOf, maxAbsDifference, rowMeans, wrapSeam } from '../../server/image/bands.js';
import { auroraPassMetrics, HORIZON_BAND_DEG } from '../aurora-slab/metrics.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView, seedValues } from '../shared/metric-set.js';
import { AURORA_PROBE_FACTS } from './facts.js';

/** Probe contract: static in time, wraps horizontally, no horizon band; its size and supersampling as built. */
export function auroraProbeMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'aurora-probe') return;
  auroraPassMetrics(inputs, out);
  const facts = primaryFacts(inputs);
  const probe = primaryView(inputs, 'probe');
  const later = primaryView(inputs, 'probe-later');
  const samples = facts[AURORA_PROBE_FACTS.probeSupersamples];
  if (samples === undefined) out.missing('derived.aurora-probe-samples-per-texel', 'the page did not report built.probe-supersamples');
  else
    out.put(
      'derived.aurora-probe-samples-per-texel',
      samples,
      'rays / texel',
      'Derived',
      'length of the supersample offset list the probe material was built with',
    );
  if (!probe || !later) {
    for (const k of [
      'aurora.probe-size-error',
      'aurora.probe-time-max-difference',
      'aurora.probe-seam-ratio',
      'aurora.probe-horizon-band-ratio',
    ])
      out.missing(k, 'probe readbacks missing');
    return;
  }
  const size = seedValues(inputs, 'probe-size', 2);
  if (typeof size === 'string') out.missing('aurora.probe-size-error', size);
  else
    out.put(
      'aurora.probe-size-error',
      Math.abs(probe.width - size[0]!) + Math.abs(probe.height - size[1]!),
      'texels',
      'Measured',
      `|width - ${size[0]}| + |height - ${size[1]}| of the probe readback (${probe.width}x${probe.height}) against the seed's probe size, ${inputs.adapter}`,
    );
  out.put(
    'aurora.probe-time-max-difference',
    maxAbsDifference(probe, later),
    'linear RGBA',
    'Measured',
    `max |probe(frame clock ${g.timeSeconds} s) - probe(frame clock ${g.timeSeconds + g.laterSeconds} s)| over every texel and channel, field time held at ${g.timeSeconds} s, ${inputs.adapter}`,
  );

  const luma = lumaOf(probe);
  const seam = wrapSeam(luma, probe.width, probe.height);
  out.put(
    'aurora.probe-seam-ratio',
    seam.ratio,
    'ratio',
    'Measured',
    `mean |L(col 0) - L(col ${probe.width - 1})| = ${seam.seam.toPrecision(4)} / mean |L(col x) - L(col x+1)| over interior neighbours = ${seam.interior.toPrecision(4)}, ${inputs.adapter}`,
  );

  const span = facts[AURORA_PROBE_FACTS.probeElevationSpanRad];
  if (span === undefined) {
    out.missing('aurora.probe-horizon-band-ratio', 'the page did not report built.probe-elevation-span-rad');
    return;
  }
  const rows = rowMeans(luma, probe.width, probe.height);
  const elevationOf = (y: number) => (Math.max(0, 1 - (y + 0.5) / probe.height) * span * 180) / Math.PI;
  const near = rows.filter((_, y) => elevationOf(y) < HORIZON_BAND_DEG);
  const above = rows.filter((_, y) => elevationOf(y) >= HORIZON_BAND_DEG);
  const aboveMax = Math.max(...above);
  const src = `max row-mean luminance over ${near.length} rows with centre elevation < ${HORIZON_BAND_DEG} deg / max row mean over the ${above.length} rows above (row elevation Derived: (1 - (y+0.5)/H) * ${span} rad), ${inputs.adapter}`;
  if (!near.length || !(aboveMax > 0))
    out.missing('aurora.probe-horizon-band-ratio', `no near-horizontal rows or no radiance above them (${src})`);
  else out.put('aurora.probe-horizon-band-ratio', Math.max(...near) / aboveMax, 'ratio', 'Measured', src);
}
