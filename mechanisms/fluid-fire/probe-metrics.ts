import { devicePixelSize } from '../../schemas/manifest.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView, seedValues } from '../shared/metric-set.js';
import { smoothstep } from '../shared/shader-math.js';

import { EMISSION_PROBE as PROBE } from './grid.js';

/** An sRGB hex colour in linear RGB (IEC 61966-2-1, as three converts hex colours to its working space). */
export function hexToLinear(hex: number): [number, number, number] {
  const c = [(hex >> 16) & 255, (hex >> 8) & 255, hex & 255].map((v) => v / 255);
  return c.map((v) => (v < 0.04045 ? v * 0.0773993808 : (v * 0.9478672986 + 0.0521327014) ** 2.4)) as [number, number, number];
}

const mix3 = (a: number[], b: number[], t: number) => a.map((v, i) => v + (b[i]! - v) * t);

/**
 * The seed's emission per unit length: radiance = T^a * k + c, crisp = density^e,
 * fireAbsorption = mix(1, exp(-crisp * s), smoothstep(t0, 0, T)), the palette over T / tier-3
 * temperature, and the special colour x |emission| above a colour-mass threshold.
 */
export function seedEmission(radiance: number[], palette: number[], density: number, temperature: number, mass: number): number[] {
  const [exponent, multiplier, offset, absorption, fadeTemperature, crispExponent] = radiance as [
    number,
    number,
    number,
    number,
    number,
    number,
  ];
  const [tier3, c1, a1, b1, c2, a2, b2, c3, a3, b3, special, massThreshold] = palette as number[] as [
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
  ];
  const crisp = Math.max(density, 0) ** crispExponent;
  const t = Math.max(temperature, 0);
  const tn = t / tier3;
  const fire = 1 + (Math.exp(-crisp * absorption) - 1) * smoothstep(fadeTemperature, 0, t);
  let colour = mix3([0, 0, 0], hexToLinear(c1), smoothstep(a1, b1, tn));
  colour = mix3(colour, hexToLinear(c2), smoothstep(a2, b2, tn));
  colour = mix3(colour, hexToLinear(c3), smoothstep(a3, b3, tn));
  const ordinary = colour.map((v) => v * (t ** exponent * multiplier + offset) * crisp * fire);
  return mass > massThreshold ? hexToLinear(special).map((v) => v * Math.hypot(...ordinary)) : ordinary;
}

/** The seed's ray offset, with float32 rounding at each operation as the shader computes it. */
export function seedJitter(constants: number[], x: number, y: number, frameId: number): number {
  const [k, a, b, step] = constants.map(Math.fround) as [number, number, number, number];
  const f = Math.fround;
  const fract = (v: number) => f(v - Math.floor(v));
  const ign = fract(f(k * fract(f(f(x * a) + f(y * b)))));
  return fract(f(ign + f(frameId * step)));
}

/** The emission probe and the jitter probe read back against the seed's formulas from seedValues. */
export function probeMetrics(inputs: MetricInputs, out: MetricSet): void {
  if (inputs.manifest.graph.kind !== 'fluid-fire') return;
  const radiance = seedValues(inputs, 'radiance', 6);
  const palette = seedValues(inputs, 'palette', 12);
  const emission = primaryView(inputs, 'emission-probe');
  if (typeof radiance === 'string' || typeof palette === 'string')
    out.missing('fluid.emission-probe-error', [radiance, palette].find((v) => typeof v === 'string') as string);
  else if (!emission) out.missing('fluid.emission-probe-error', 'emission probe readback missing');
  else {
    let worst = 0;
    for (let j = 0; j < PROBE.rows * 2; j++)
      for (let i = 0; i < PROBE.width; i++) {
        const expected = seedEmission(
          radiance,
          palette,
          ((j % PROBE.rows) + 0.5) / PROBE.rows,
          ((i + 0.5) / PROBE.width) * PROBE.maxTemperature,
          j < PROBE.rows ? 0 : PROBE.specialMass,
        );
        const o = (j * emission.width + i) * emission.channels;
        const scale = Math.max(...expected, 1e-3);
        for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(emission.data[o + c]! - expected[c]!) / scale);
      }
    out.put(
      'fluid.emission-probe-error',
      worst,
      'relative',
      'Measured',
      `max over the ${PROBE.width} x ${PROBE.rows * 2} probe (temperature 0-${PROBE.maxTemperature}, density 0-1, colour mass 0 and ${PROBE.specialMass}) of |graph emission - seed formula| / the pixel's largest expected channel (floor 1e-3), the graph's own emission node rendered to float32, ${inputs.adapter}`,
    );
  }
  const jitter = seedValues(inputs, 'jitter', 4);
  const probe = primaryView(inputs, 'jitter-probe');
  if (typeof jitter === 'string') out.missing('fluid.jitter-error', jitter);
  else if (!probe) out.missing('fluid.jitter-error', 'jitter probe readback missing');
  else {
    let worst = 0;
    for (let y = 0; y < probe.height; y++)
      for (let x = 0; x < probe.width; x++)
        for (let frame = 0; frame < 4; frame++) {
          const d = Math.abs(probe.data[(y * probe.width + x) * probe.channels + frame]! - seedJitter(jitter, x + 0.5, y + 0.5, frame));
          worst = Math.max(worst, Math.min(d, 1 - d));
        }
    out.put(
      'fluid.jitter-error',
      worst,
      'offset',
      'Measured',
      `max over ${probe.width} x ${probe.height} pixels and frame ids 0-3 of the wrap-around distance between the graph's ray offset and fract(IGN(pixel centre) + frameId x ${jitter[3]}) (float32), ${inputs.adapter}`,
    );
  }
}

/**
 * The volume pass at the seed's resolution scale (the raw HDR readback's own size against the
 * manifest's device pixels) and the bloom node's own strength, radius and threshold uniforms and
 * bright-pass size (floor(output size x its resolution scale), as BloomNode sizes it) against the seed.
 */
export function compositionMetrics(inputs: MetricInputs, out: MetricSet): void {
  const m = inputs.manifest;
  if (m.graph.kind !== 'fluid-fire') return;
  const scale = seedValues(inputs, 'volume-scale', 1);
  const hdr = primaryView(inputs, 'hdr');
  if (typeof scale === 'string') out.missing('fluid.volume-size-error', scale);
  else if (!hdr) out.missing('fluid.volume-size-error', 'raw HDR readback missing');
  else {
    const { width, height } = devicePixelSize(m);
    const expected = [Math.max(1, Math.round(width * scale[0]!)), Math.max(1, Math.round(height * scale[0]!))];
    out.put(
      'fluid.volume-size-error',
      Math.max(Math.abs(hdr.width - expected[0]!), Math.abs(hdr.height - expected[1]!)),
      'px',
      'Measured',
      `max axis difference between the volume pass's readback (${hdr.width} x ${hdr.height}) and ${width} x ${height} x ${scale[0]} (${expected.join(' x ')}), ${inputs.adapter}`,
    );
  }
  if (!m.features.includes('bloom')) return;
  const bloom = seedValues(inputs, 'bloom', 4);
  const f = primaryFacts(inputs);
  const built = ['strength', 'radius', 'threshold', 'bright-width', 'bright-height'].map((k) => f[`built.fluid.bloom.${k}`]);
  if (typeof bloom === 'string') return out.missing('fluid.bloom-mismatches', bloom);
  if (!hdr || built.some((b) => b === undefined))
    return out.missing('fluid.bloom-mismatches', 'bloom node facts or the raw HDR readback missing');
  const [resolution, strength, radius, threshold] = bloom as [number, number, number, number];
  // The bloom runs in the output pipeline, so its resolution scale applies to the output size.
  const { width, height } = devicePixelSize(m);
  const expected = [strength, radius, threshold, Math.floor(width * resolution), Math.floor(height * resolution)];
  out.put(
    'fluid.bloom-mismatches',
    expected.filter((e, i) => Math.abs(built[i]! - e) > 1e-6 * Math.abs(e)).length,
    'parameters',
    'Measured',
    `of the BloomNode's strength, radius, threshold uniforms (${built.slice(0, 3).join(', ')}) and its bright target (${built[3]} x ${built[4]}) after drawing, those differing from ${strength}, ${radius}, ${threshold} and floor(${width} x ${height} x ${resolution}) of the output, ${inputs.adapter}`,
  );
}
