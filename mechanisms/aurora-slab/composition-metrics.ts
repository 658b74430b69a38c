import type { DecodedTarget } from '../shared/decoded-target.js';
import { type MetricInputs, type MetricSet, primaryView, seedValues } from '../shared/metric-set.js';
import { type RasterCamera, rasterRay, rayOrigin, slabInterval, type Vec3 } from './derived.js';

type Geometry = { cam: Omit<RasterCamera, 'width' | 'height'>; observer: Vec3; advance: number; lower: Vec3; upper: Vec3 };
const texel = (t: DecodedTarget, i: number, c: number) => t.data[i * t.channels + c]!;

/**
 * The emission is separable from the scene and its accumulation has no suppressor: the aurora
 * added over a non-black backdrop equals backdrop + aurora on black, and the march of a unit
 * density equals the seed's plain sum of colour x stepLength over its samples.
 */
export function compositionMetrics(inputs: MetricInputs, out: MetricSet, g: Geometry | string): void {
  separableMetric(inputs, out);
  unitDensityMetric(inputs, out, g);
}

/** composite - backdrop - aurora on black, per pixel and channel, relative to the three magnitudes. */
function separableMetric(inputs: MetricInputs, out: MetricSet): void {
  const composite = primaryView(inputs, 'composite');
  const backdrop = primaryView(inputs, 'backdrop');
  const hdr = primaryView(inputs, 'hdr');
  if (!composite || !backdrop || !hdr) return out.missing('aurora.separable-residual', 'composite, backdrop or hdr readback missing');
  let worst = 0;
  for (let i = 0; i < hdr.width * hdr.height; i++)
    for (let c = 0; c < 3; c++) {
      const [a, b, e] = [texel(composite, i, c), texel(backdrop, i, c), texel(hdr, i, c)];
      worst = Math.max(worst, Math.abs(a - b - e) / (Math.abs(a) + Math.abs(b) + Math.abs(e)));
    }
  out.put(
    'aurora.separable-residual',
    worst,
    'relative',
    'Measured',
    `max |aurora over the backdrop - backdrop alone - aurora on black| / (sum of their magnitudes) per pixel and channel, three half-float readbacks of one frame clock (the scene with aurora disabled is a dusk gradient, not black), ${inputs.adapter}`,
  );
}

/**
 * The unit-density march against sum_i mix(lower, upper, (y_i - floor) / depth) x L / N over the
 * seed's N samples t_i = entry + L/N (jitter x fraction + i): the slab interval, N, the jitter
 * fraction and colours are the seed's, the jitter the hash value read back. A distance extinction
 * lowers long rays, an elevation gate low ones; neither exists in this sum.
 */
function unitDensityMetric(inputs: MetricInputs, out: MetricSet, g: Geometry | string): void {
  const unit = primaryView(inputs, 'unit-density-radiance');
  const samples = primaryView(inputs, 'ray-samples');
  const steps = seedValues(inputs, 'screen-steps', 1);
  const fraction = seedValues(inputs, 'jitter-fraction', 1);
  const colours = seedValues(inputs, 'colour-ramp', 6);
  const why =
    typeof g === 'string'
      ? g
      : !unit || !samples
        ? 'unit-density-radiance or ray-samples readback missing'
        : [steps, fraction, colours].find((v) => typeof v === 'string');
  if (why || typeof g === 'string' || !unit || !samples) return out.missing('aurora.unit-density-radiance-error', String(why));
  const n = (steps as number[])[0]!;
  const k = (fraction as number[])[0]!;
  const [low, high] = [(colours as number[]).slice(0, 3), (colours as number[]).slice(3)];
  const floor = g.lower[1];
  const depth = g.upper[1] - g.lower[1];
  const cam: RasterCamera = { ...g.cam, width: unit.width, height: unit.height };
  let worst = 0;
  let hits = 0;
  let longest = 0;
  for (let y = 0; y < unit.height; y++)
    for (let x = 0; x < unit.width; x++) {
      const i = y * unit.width + x;
      const dir = rasterRay(cam, x, y);
      const origin = rayOrigin(g.observer, dir, g.advance);
      const s = slabInterval(origin, dir, g.lower, g.upper);
      if (!s.hit) continue;
      hits++;
      const step = (s.exit - s.entry) / n;
      longest = Math.max(longest, s.exit - s.entry);
      // sum_i (low + (high - low) h_i) L/N = L/N (N low + (high - low) sum_i h_i): one sum of heights per pixel.
      const jitter = texel(samples, i, 2) * k;
      let heights = 0;
      for (let j = 0; j < n; j++) {
        const t = s.entry + step * (jitter + j);
        heights += Math.min(1, Math.max(0, (origin[1] + dir[1] * t - floor) / depth));
      }
      for (let c = 0; c < 3; c++) {
        const want = step * (n * low[c]! + (high[c]! - low[c]!) * heights);
        worst = Math.max(worst, Math.abs(texel(unit, i, c) - want) / Math.max(want, 1e-3));
      }
    }
  if (!hits) return out.missing('aurora.unit-density-radiance-error', 'no pixel meets the slab');
  out.put(
    'aurora.unit-density-radiance-error',
    worst,
    'relative',
    'Measured',
    `max |march of density 1 - sum of mix(${low.map((v) => v.toFixed(4)).join(', ')} .. ${high.map((v) => v.toFixed(4)).join(', ')}, (y - ${floor}) / ${depth}) x L/${n}| / max(that, 1e-3) per channel over ${hits} pixels whose ray meets the seed's slab (intervals up to ${longest.toFixed(0)} world units, samples entry + L/${n} (${k} jitter + i)); float32 readback of the screen material's march, ${inputs.adapter}`,
  );
}
