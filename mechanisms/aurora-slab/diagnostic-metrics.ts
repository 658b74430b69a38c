import type { DecodedTarget } from '../shared/decoded-target.js';
import { type MetricInputs, type MetricSet, primaryView, seedValues } from '../shared/metric-set.js';
import {
  angleBetween,
  densityProbePoint,
  type FilamentConstants,
  filamentDensity,
  octaveBase,
  type RasterCamera,
  rasterRay,
  rayOrigin,
  slabInterval,
  twoColourFit,
  type Vec3,
  type WarpConstants,
  warpedCoordinate,
} from './derived.js';

/** Rays whose uniform step is shorter than this (grazing a box corner) are left out of per-step errors, in world units. */
const MIN_STEP = 0.5;

type Geometry = { cam: Omit<RasterCamera, 'width' | 'height'>; observer: Vec3; advance: number; lower: Vec3; upper: Vec3 };
const texel = (t: DecodedTarget, i: number, c: number) => t.data[i * t.channels + c]!;

/**
 * The march's own diagnostics against the seed: interval and uniform step length against the
 * analytic slab interval / N, the first sample's advance against jitter * 0.25 of a step, the
 * sample spacing, the jitter changing per pixel and per frame, the 0.05 multiplier, the colour
 * ramp, the material's ray against the raster camera, and the curtain density's terms.
 */
export function marchDiagnosticMetrics(inputs: MetricInputs, out: MetricSet, g: Geometry | string): void {
  const interval = primaryView(inputs, 'ray-interval');
  const samples = primaryView(inputs, 'ray-samples');
  const next = primaryView(inputs, 'ray-samples-next-frame');
  const steps = seedValues(inputs, 'screen-steps', 1);
  const jitterFraction = seedValues(inputs, 'jitter-fraction', 1);
  const keys = [
    'aurora.interval-error',
    'aurora.step-length-error',
    'aurora.sample-count-error',
    'aurora.sample-spacing-error',
    'aurora.start-advance-error',
    'aurora.start-advance-spread',
    'aurora.jitter-frame-change',
    'aurora.ray-direction-error',
  ];
  const why =
    typeof g === 'string'
      ? g
      : !interval || !samples || !next
        ? 'ray-interval or ray-samples readbacks missing'
        : [steps, jitterFraction].find((v) => typeof v === 'string');
  if (why || typeof g === 'string' || !interval || !samples || !next) {
    for (const k of keys) out.missing(k, String(why));
  } else {
    const n = (steps as number[])[0]!;
    const fraction = (jitterFraction as number[])[0]!;
    const cam: RasterCamera = { ...g.cam, width: interval.width, height: interval.height };
    const e = { interval: 0, step: 0, count: 0, spacing: 0, advance: 0 };
    const advances: number[] = [];
    let hits = 0;
    let changed = 0;
    let short = 0;
    for (let y = 0; y < interval.height; y++) {
      for (let x = 0; x < interval.width; x++) {
        const i = y * interval.width + x;
        const dir = rasterRay(cam, x, y);
        const want = slabInterval(rayOrigin(g.observer, dir, g.advance), dir, g.lower, g.upper);
        if (!want.hit || texel(interval, i, 3) < 0.5) continue;
        hits++;
        const length = want.exit - want.entry;
        const step = length / n;
        e.interval = Math.max(
          e.interval,
          Math.max(Math.abs(texel(interval, i, 0) - want.entry), Math.abs(texel(interval, i, 1) - want.exit)) / Math.max(want.exit, 1),
        );
        e.count = Math.max(e.count, Math.abs(texel(samples, i, 3) - n));
        if (texel(next, i, 2) !== texel(samples, i, 2)) changed++;
        const measuredStep = texel(interval, i, 2);
        advances.push((texel(samples, i, 0) - texel(interval, i, 0)) / measuredStep);
        if (step < MIN_STEP) {
          short++;
          continue;
        }
        e.step = Math.max(e.step, Math.abs(measuredStep - step) / step);
        e.spacing = Math.max(e.spacing, Math.abs(texel(samples, i, 1) - texel(samples, i, 0) - (n - 1) * step) / step);
        e.advance = Math.max(e.advance, Math.abs(texel(samples, i, 0) - want.entry - step * texel(samples, i, 2) * fraction) / step);
      }
    }
    const how = `${hits} pixels whose ray meets the seed's slab (built camera, observer (0, ${g.observer[1]}, 0) advanced ${g.advance}), N = ${n} (seed); float32 diagnostic readbacks of the screen march, ${inputs.adapter}`;
    const perStep = `${how}; ${short} rays with a step under ${MIN_STEP} world units left out`;
    const put = (k: string, v: number, unit: string, what: string, src = how) =>
      hits ? out.put(k, v, unit, 'Measured', `${what}; ${src}`) : out.missing(k, `no pixel meets the slab (${how})`);
    put(
      'aurora.interval-error',
      e.interval,
      'relative',
      'max(|entry - entry*|, |exit - exit*|) / max(exit*, 1), * the analytic slab interval',
    );
    put('aurora.step-length-error', e.step, 'relative', 'max |stepLength - (exit* - entry*) / N| / ((exit* - entry*) / N)', perStep);
    put('aurora.sample-count-error', e.count, 'samples', 'max |samples taken - N|');
    put(
      'aurora.sample-spacing-error',
      e.spacing,
      'steps',
      'max |last sample - first sample - (N - 1) L*| / L*, L* = (exit* - entry*) / N (a uniform schedule)',
      perStep,
    );
    put(
      'aurora.start-advance-error',
      e.advance,
      'steps',
      `max |first sample - entry* - L* jitter ${fraction}| / L*, jitter the hash value read back`,
      perStep,
    );
    const mean = advances.reduce((a, b) => a + b, 0) / Math.max(advances.length, 1);
    const sd = Math.sqrt(advances.reduce((a, b) => a + (b - mean) ** 2, 0) / Math.max(advances.length - 1, 1));
    put(
      'aurora.start-advance-spread',
      sd,
      'steps',
      '(sample) standard deviation over pixels of (first sample - entry) / stepLength, all read back',
    );
    put(
      'aurora.jitter-frame-change',
      changed / Math.max(hits, 1),
      'fraction of pixels',
      'pixels whose jitter differs one 60 Hz frame later',
    );
    rayDirectionMetric(inputs, out, cam);
  }
  multiplierMetrics(inputs, out);
  densityMetrics(inputs, out);
}

/** The material's ray against the raster camera's (the camera object's basis and FOV, the drawing-buffer size). */
function rayDirectionMetric(inputs: MetricInputs, out: MetricSet, cam: RasterCamera): void {
  const rays = primaryView(inputs, 'ray-direction');
  if (!rays) return out.missing('aurora.ray-direction-error', 'ray-direction readback missing');
  let worst = 0;
  for (let y = 0; y < rays.height; y++)
    for (let x = 0; x < rays.width; x++) {
      const i = y * rays.width + x;
      worst = Math.max(worst, angleBetween([texel(rays, i, 0), texel(rays, i, 1), texel(rays, i, 2)], rasterRay(cam, x, y)));
    }
  out.put(
    'aurora.ray-direction-error',
    worst,
    'rad',
    'Measured',
    `max angle between the screen material's ray (float32 readback) and the ray through the same pixel centre of the raster camera (the PerspectiveCamera's world basis and FOV, ${rays.width}x${rays.height} drawing buffer), ${inputs.adapter}`,
  );
}

/** emission = radiance * 0.05 * intensity, and radiance on the plane of the seed's two colours. */
function multiplierMetrics(inputs: MetricInputs, out: MetricSet): void {
  const raw = primaryView(inputs, 'radiance-raw');
  const hdr = primaryView(inputs, 'hdr');
  const multiplier = seedValues(inputs, 'radiance-multiplier', 1);
  const colours = seedValues(inputs, 'colour-ramp', 6);
  const g = inputs.manifest.graph;
  if (!raw || !hdr || g.kind !== 'aurora-slab') {
    for (const k of ['aurora.radiance-multiplier-error', 'aurora.colour-plane-residual'])
      out.missing(k, 'radiance-raw or hdr readback missing');
    return;
  }
  if (typeof multiplier === 'string') out.missing('aurora.radiance-multiplier-error', multiplier);
  else {
    const k = multiplier[0]! * g.intensity;
    let worst = 0;
    for (let i = 0; i < raw.width * raw.height; i++)
      for (let c = 0; c < 3; c++) {
        const want = texel(raw, i, c) * k;
        worst = Math.max(worst, Math.abs(texel(hdr, i, c) - want) / Math.max(Math.abs(want), 1e-3));
      }
    out.put(
      'aurora.radiance-multiplier-error',
      worst,
      'relative',
      'Measured',
      `max |emission - radiance x ${multiplier[0]} x intensity ${g.intensity}| / max(|that|, 1e-3) per channel, emission the half-float HDR readback, radiance the float32 accumulation before the multiplier, ${inputs.adapter}`,
    );
  }
  if (typeof colours === 'string') return out.missing('aurora.colour-plane-residual', colours);
  const lowC = colours.slice(0, 3) as Vec3;
  const highC = colours.slice(3) as Vec3;
  let peak = 0;
  for (let i = 0; i < raw.width * raw.height; i++) peak = Math.max(peak, Math.hypot(texel(raw, i, 0), texel(raw, i, 1), texel(raw, i, 2)));
  let worst = 0;
  let lit = 0;
  for (let i = 0; i < raw.width * raw.height; i++) {
    const rgb: Vec3 = [texel(raw, i, 0), texel(raw, i, 1), texel(raw, i, 2)];
    if (Math.hypot(...rgb) < 1e-3 * peak) continue;
    lit++;
    const fit = twoColourFit(rgb, lowC, highC);
    const scale = Math.hypot(...rgb) / Math.hypot(...lowC);
    worst = Math.max(worst, fit.residual, -fit.a / scale, -fit.b / scale);
  }
  if (!lit) return out.missing('aurora.colour-plane-residual', 'no radiance read back');
  out.put(
    'aurora.colour-plane-residual',
    worst,
    'relative',
    'Measured',
    `max over ${lit} lit pixels of the residual of radiance = a x ${lowC.map((v) => v.toFixed(4)).join(',')} + b x ${highC.map((v) => v.toFixed(4)).join(',')} (least squares, over |radiance|) and of -a, -b (a sum of the two seed colours has a, b >= 0), float32 radiance before the multiplier, ${inputs.adapter}`,
  );
}

/** The curtain density's terms at the diagnostic's world points against the seed's equations. */
function densityMetrics(inputs: MetricInputs, out: MetricSet): void {
  const qView = primaryView(inputs, 'density-q');
  const octView = primaryView(inputs, 'density-octaves');
  const rawView = primaryView(inputs, 'density-raw');
  const keys = ['aurora.field-warp-error', 'aurora.field-octave-error', 'aurora.field-density-error'];
  const g = inputs.manifest.graph;
  const values = ['slab-lower', 'slab-upper', 'time-flow', 'curtain-warp', 'octave-weights', 'curtain-filament'].map((k, i) =>
    seedValues(inputs, k, [3, 3, 1, 11, 3, 6][i]),
  );
  const bad = values.find((v) => typeof v === 'string');
  if (!qView || !octView || !rawView || g.kind !== 'aurora-slab' || bad) {
    for (const k of keys) out.missing(k, (bad as string) ?? 'density readbacks missing');
    return;
  }
  const [lower, upper, speeds, w, weights, f] = values as number[][];
  const speed = speeds![0]!;
  const warp: WarpConstants = {
    scale: w![0]!,
    timeY: w![1]!,
    zScale: w![2]!,
    timeZ: w![3]!,
    seed: w![4]!,
    seedX: w![5]!,
    seedZ: w![6]!,
    heightX: w![7]!,
    cosAmplitude: w![8]!,
    cosFrequency: w![9]!,
    noiseX: w![10]!,
  };
  const fil: FilamentConstants = {
    heightScale: f![0]!,
    offset: f![1]!,
    noiseY: f![2]!,
    numerator: f![3]!,
    power: f![4]!,
    cosFrequency: f![5]!,
  };
  const timeFlow = g.timeSeconds * speed;
  const floor = lower![1]!;
  const depth = upper![1]! - floor;
  const e = { warp: 0, octave: 0, density: 0 };
  let enveloped = 0;
  for (let y = 0; y < qView.height; y++)
    for (let x = 0; x < qView.width; x++) {
      const i = y * qView.width + x;
      const p = densityProbePoint(x, y, qView.width, qView.height, lower as Vec3, upper as Vec3);
      const q = warpedCoordinate(p, timeFlow, texel(qView, i, 3), floor, depth, warp);
      for (let c = 0; c < 3; c++) e.warp = Math.max(e.warp, Math.abs(texel(qView, i, c) - q[c]!));
      const base = octaveBase(
        [0, 1, 2].map((c) => texel(octView, i, c)),
        weights!,
      );
      e.octave = Math.max(e.octave, Math.abs(texel(octView, i, 3) - base));
      const d = filamentDensity(texel(octView, i, 3), p[1] - floor, texel(rawView, i, 0), texel(qView, i, 0), fil);
      if (d.envelope > 1e-6) enveloped++;
      e.density = Math.max(e.density, Math.abs(texel(rawView, i, 1) - d.density) / Math.max(d.envelope, 1e-6));
    }
  const how = `${qView.width * qView.height} world points spanning the seed's slab (x over X, y over Z, 8 heights), elapsed ${g.timeSeconds} s, timeFlow = ${speed} x elapsed; float32 readbacks of the curtain field's own terms, ${inputs.adapter}`;
  out.put(
    'aurora.field-warp-error',
    e.warp,
    'q units',
    'Measured',
    `max |q - seed warp(p, timeFlow, its warp noise)| per component (${w!.join(', ')}); ${how}`,
  );
  out.put(
    'aurora.field-octave-error',
    e.octave,
    'base',
    'Measured',
    `max |base - sum w (1 - n_f) / sum w| over the three read-back octaves, weights ${weights!.join(', ')}; ${how}`,
  );
  out.put(
    'aurora.field-density-error',
    e.density,
    'of the envelope',
    'Measured',
    `max |density - max(0, (${fil.numerator} / |shape|)^${fil.power} cos(${fil.cosFrequency} q.x))| / max(envelope, 1e-6), shape = (base, ${fil.heightScale} (p.y - ${floor}) + ${fil.offset} + ${fil.noiseY} shapeNoise, base) from the read-back base, noise and q.x (${enveloped} points with envelope > 1e-6); ${how}`,
  );
}
