import { correlation } from '../../server/stats/statistics.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView, seedValues } from '../shared/metric-set.js';

const TERMS = ['hdr', 'debris-albedo', 'debris-ao', 'debris-fresnel', 'debris-environment', 'debris-normal', 'debris-position'] as const;
const covered = (t: DecodedTarget, i: number) => t.data[i * t.channels + 3]! > 0.5;
const rgb = (t: DecodedTarget, i: number) => [0, 1, 2].map((c) => t.data[i * t.channels + c]!) as [number, number, number];
const luma = ([r, g, b]: number[]) => 0.2126 * r! + 0.7152 * g! + 0.0722 * b!;
/** float16 keeps 11 significant bits: the final view matches the float32 terms' sum to 2^-10 of it, plus this floor. */
const HALF_FLOOR = 1e-4;

/**
 * The debris material's terms (seed, Debris dissolve and pool ownership), each read from its own
 * view of the same pool: the environment term is the seed's 0.05 of the albedo at every pixel; the
 * drawn colour is the sum of the fake-AO tinted albedo, the Fresnel response and the environment
 * term; the Fresnel response rises with the rim 1 - |N . V| and the AO factor with the world
 * normal's up component (directional), N and V from the world normal and position views and the
 * drawn camera.
 */
export function debrisShadingMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'spark-pool' || g.particles !== 'debris') return;
  const keys = ['pool.debris-environment-error', 'pool.debris-shading-violations'];
  const v = Object.fromEntries(TERMS.map((t) => [t, primaryView(inputs, t)])) as Record<(typeof TERMS)[number], DecodedTarget | undefined>;
  const env = seedValues(inputs, 'debris-shading', 1);
  const f = primaryFacts(inputs);
  const eye = (['x', 'y', 'z'] as const).map((a) => f[`drawn.camera.world-${a}`]);
  if (TERMS.some((t) => !v[t])) return keys.forEach((k) => out.missing(k, 'a debris term readback is missing'));
  if (typeof env === 'string') return keys.forEach((k) => out.missing(k, env));
  if (eye.some((e) => e === undefined)) return keys.forEach((k) => out.missing(k, 'the page reported no camera position'));
  const albedo = v['debris-albedo']!;
  // Pixels every term view covers (two pieces meeting at one depth may leave a pixel to another piece in one view).
  const pixels = Array.from({ length: albedo.width * albedo.height }, (_, i) => i).filter((i) =>
    TERMS.every((t) => covered(v[t]!, i) && rgb(v[t]!, i).every(Number.isFinite)),
  );
  if (!pixels.length) return keys.forEach((k) => out.missing(k, 'no debris piece covered a pixel'));

  let envError = 0;
  let sumBreaks = 0;
  const rim: number[] = [];
  const fresnel: number[] = [];
  const up: number[] = [];
  const aoFactor: number[] = [];
  for (const i of pixels) {
    const a = rgb(albedo, i);
    const ao = rgb(v['debris-ao']!, i);
    const fr = rgb(v['debris-fresnel']!, i);
    const e = rgb(v['debris-environment']!, i);
    const final = rgb(v.hdr!, i);
    envError = Math.max(envError, ...e.map((x, c) => Math.abs(x - env[0]! * a[c]!)));
    if (final.some((x, c) => Math.abs(x - (ao[c]! + fr[c]! + e[c]!)) > 2 ** -10 * Math.abs(x) + HALF_FLOOR)) sumBreaks++;
    const [nx, ny, nz] = rgb(v['debris-normal']!, i);
    const p = rgb(v['debris-position']!, i);
    const d = [eye[0]! - p[0], eye[1]! - p[1], eye[2]! - p[2]];
    const nl = Math.hypot(nx, ny, nz);
    const dl = Math.hypot(d[0]!, d[1]!, d[2]!);
    if (!(nl > 0 && dl > 0)) continue;
    rim.push(1 - Math.abs((nx * d[0]! + ny * d[1]! + nz * d[2]!) / (nl * dl)));
    fresnel.push(luma(fr));
    up.push(ny / nl);
    aoFactor.push(luma(ao) / Math.max(luma(a), 1e-9));
  }
  out.put(
    keys[0]!,
    envError,
    'linear RGB',
    'Measured',
    `max |environment term - ${env[0]} x albedo| over ${pixels.length} debris pixels and 3 channels, both from their float32 term views; ${inputs.adapter}`,
  );
  const r = { fresnel: correlation(fresnel, rim), ao: correlation(aoFactor, up) };
  const broken: [string, number][] = [
    ['pixels whose drawn colour is not AO + Fresnel + environment', sumBreaks],
    ['Fresnel response not rising with the rim', r.fresnel > 0 ? 0 : 1],
    ['AO factor not rising with the normal facing up', r.ao > 0 ? 0 : 1],
  ];
  const bad = broken.filter(([, n]) => n > 0);
  out.put(
    keys[1]!,
    bad.reduce((s, [, n]) => s + n, 0),
    'pixels or rules',
    'Measured',
    `over ${pixels.length} debris pixels: the final float16 view against the sum of the float32 AO, Fresnel and environment views (2^-10 relative + ${HALF_FLOOR}); correlation of the Fresnel luminance with 1 - |N . V| ${r.fresnel.toFixed(3)}, of the AO factor (AO / albedo luminance) with N.y ${r.ao.toFixed(3)}, N and V from the world normal and position views and the drawn camera${bad.length ? `: ${bad.map(([w, n]) => `${w} (${n})`).join(', ')}` : ''}; ${inputs.adapter}`,
  );
}
