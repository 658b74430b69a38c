import { lumaOf, maxAbsDifference, rowMeans, wrapSeam } from '../../server/image/bands.js';
import { angleBetween, probeDirection, type Vec3 } from '../aurora-slab/derived.js';
import { auroraPassMetrics, HORIZON_BAND_DEG } from '../aurora-slab/metrics.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView, seedValues } from '../shared/metric-set.js';
import { AURORA_PROBE_FACTS } from './facts.js';

/** Probe contract: static in time, wraps horizontally, no horizon band; its size and supersampling as built. */
export function auroraProbeMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'aurora-probe') return;
  auroraPassMetrics(inputs, out);
  sampleMetrics(inputs, out);
  screenMatchMetric(inputs, out);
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

const texel = (t: DecodedTarget, i: number, c: number) => t.data[i * t.channels + c]!;

/**
 * Each supersample's direction against the seed's mapping (its offset, elevation span 1.5407 rad),
 * the probe against the average of its four samples, every sample's step count against the seed's
 * 40, and the probe's brightness against more steps.
 */
function sampleMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'aurora-probe') return;
  const probe = primaryView(inputs, 'probe');
  const span = seedValues(inputs, 'probe-elevation-span', 1);
  const offsets = seedValues(inputs, 'probe-offsets', 8);
  const steps = seedValues(inputs, 'probe-steps', 1);
  const k = typeof offsets === 'string' ? 0 : offsets.length / 2;
  const geometry = Array.from({ length: k }, (_, s) => primaryView(inputs, `sample-${s}-geometry`));
  const radiance = Array.from({ length: k }, (_, s) => primaryView(inputs, `sample-${s}-radiance`));
  const keys = ['aurora.probe-direction-error', 'aurora.probe-average-error', 'aurora.probe-sample-count-error'];
  const why =
    [span, offsets, steps].find((v) => typeof v === 'string') ??
    (!probe || geometry.some((v) => !v) || radiance.some((v) => !v) ? 'probe sample readbacks missing' : undefined);
  if (why || !probe || typeof span === 'string' || typeof offsets === 'string' || typeof steps === 'string') {
    for (const key of keys) out.missing(key, String(why));
  } else {
    const { width: w, height: h } = probe;
    let direction = 0;
    let average = 0;
    let count = 0;
    let marched = 0;
    for (let y = 0; y < h; y++)
      for (let x = 0; x < w; x++) {
        const i = y * w + x;
        const mean = [0, 0, 0];
        for (let s = 0; s < k; s++) {
          const want = probeDirection(x, y, w, h, span[0]!, [offsets[2 * s]!, offsets[2 * s + 1]!]);
          const got: Vec3 = [texel(geometry[s]!, i, 0), texel(geometry[s]!, i, 1), texel(geometry[s]!, i, 2)];
          direction = Math.max(direction, angleBetween(got, want));
          for (let c = 0; c < 3; c++) mean[c]! += texel(radiance[s]!, i, c) / k;
          const n = texel(radiance[s]!, i, 3);
          if (n > 0) {
            marched++;
            count = Math.max(count, Math.abs(n - steps[0]!));
          }
        }
        for (let c = 0; c < 3; c++) average = Math.max(average, Math.abs(texel(probe, i, c) - mean[c]!) / Math.max(mean[c]!, 1e-3));
      }
    const how = `${w}x${h} probe, ${k} supersamples per texel (float32 readbacks of each sample alone), ${inputs.adapter}`;
    out.put(
      'aurora.probe-direction-error',
      direction,
      'rad',
      'Measured',
      `max angle between each sample's direction and the seed's (az = 2 pi u, el = max(v, 0) x ${span[0]} rad, offsets ${offsets.join(', ')} texels); ${how}`,
    );
    out.put(
      'aurora.probe-average-error',
      average,
      'relative',
      'Measured',
      `max |probe - mean of its ${k} samples' radiance| / max(mean, 1e-3) per channel, the probe a half-float readback; ${how}`,
    );
    if (!marched) out.missing('aurora.probe-sample-count-error', 'no probe sample meets the slab');
    else
      out.put(
        'aurora.probe-sample-count-error',
        count,
        'samples',
        'Measured',
        `max |ray samples taken - ${steps[0]}| over the ${marched} supersample rays that meet the slab; ${how}`,
      );
  }
  if (!probe) return;
  const refs = g.referenceSteps.map((n) => ({ n, t: primaryView(inputs, `probe-steps-${n}`) }));
  if (!refs.length) return;
  if (refs.some((r) => !r.t)) return out.missing('aurora.probe-step-mean-relative-change', 'probe step-count readbacks missing');
  const meanOf = (t: DecodedTarget) => lumaOf(t).reduce((a, b) => a + b, 0) / (t.width * t.height);
  const base = meanOf(probe);
  out.put(
    'aurora.probe-step-mean-relative-change',
    Math.max(...refs.map((r) => Math.abs(base - meanOf(r.t!)) / Math.max(meanOf(r.t!), 1e-12))),
    'relative change',
    'Measured',
    `max |mean L(probe, ${g.steps} steps) - mean L(probe, N steps)| / mean L(N) over N in {${refs.map((r) => r.n).join(', ')}}, half-float probe readbacks, ${inputs.adapter}`,
  );
}

/**
 * The screen material's radiance along the matched probe sample's direction, with the same jitter,
 * steps and field time, against the probe material's: both march the one emitting field, so they
 * agree to float32 evaluation of two rays one rounding apart.
 */
function screenMatchMetric(inputs: MetricInputs, out: MetricSet): void {
  const screen = primaryView(inputs, 'screen-match');
  const probe = primaryView(inputs, 'sample-0-match');
  const f = primaryFacts(inputs);
  const [x, y] = [f['built.screen-match-texel-x'], f['built.screen-match-texel-y']];
  if (!screen || !probe || x === undefined || y === undefined)
    return out.missing('aurora.screen-probe-radiance-error', 'screen-match or sample-0-match readback, or the matched texel, missing');
  const i = y * probe.width + x;
  const a = [0, 1, 2, 3].map((c) => texel(screen, 0, c));
  const b = [0, 1, 2, 3].map((c) => texel(probe, i, c));
  if (!(b[3]! > 0))
    return out.missing('aurora.screen-probe-radiance-error', `the probe sample at texel (${x}, ${y}) does not meet the slab`);
  const error = Math.max(...[0, 1, 2].map((c) => Math.abs(a[c]! - b[c]!) / Math.max(Math.abs(b[c]!), 1e-6)), Math.abs(a[3]! - b[3]!));
  out.put(
    'aurora.screen-probe-radiance-error',
    error,
    'relative',
    'Measured',
    `max per channel |screen material - probe material| / max(|probe|, 1e-6), and |difference of their sample counts|: the screen's one-pixel ray (${a.map((v) => v.toPrecision(5)).join(', ')}) along texel (${x}, ${y})'s first probe sample (${b.map((v) => v.toPrecision(5)).join(', ')}; emission RGB, samples), same jitter key, steps and field time; float32 readbacks, ${inputs.adapter}`,
  );
}
