import { lumaOf } from '../../server/image/bands.js';
import { blobOf } from '../../server/image/centroid.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView, seedValues } from '../shared/metric-set.js';
import { smoothstep } from '../shared/shader-math.js';
import {
  boundSource,
  distanceToLine,
  fieldCos,
  ghostCentre,
  imageGhostT,
  projectSource,
  pupilAxisRatio,
  uvToPixel,
  type V2,
  type V3,
} from './derived.js';
import { elementMetrics, outputTransformMetric, samplerMetric } from './element-metrics.js';

/** Only pixels above this fraction of a view's peak enter its centroid (the seed's sun-detector rule, 22%). */
const CENTROID_THRESHOLD = 0.22;
/** The seed's emitter gate: luminance below 4 must extract nothing. */
const GATE_LOW = 4;

/**
 * The camera and source the page built (the renderer's own camera basis and sun direction), and
 * every ghost element's t from the seed's numbers the manifest states (pupil families, image-ghost
 * warp scales as t = 1 - k, the ring), in the page's element order. A page whose own constants
 * drifted from the seed then puts its ghosts where the seed says they are not.
 */
function builtOptics(inputs: MetricInputs): Optics | string {
  const facts = primaryFacts(inputs);
  const f = (k: string) => facts[`built.${k}`];
  const vec = (p: string): V3 | undefined =>
    ['x', 'y', 'z'].every((a) => f(`${p}-${a}`) !== undefined) ? [f(`${p}-x`)!, f(`${p}-y`)!, f(`${p}-z`)!] : undefined;
  const right = vec('camera-right');
  const up = vec('camera-up');
  const forward = vec('camera-forward');
  const sun = vec('sun');
  const fov = f('camera-fov-rad');
  const aspect = f('aspect');
  const pupils = f('pupil-centres');
  const shape = f('shape-pupil');
  if (!right || !up || !forward || !sun || fov === undefined || aspect === undefined || pupils === undefined || shape === undefined)
    return 'the page did not report the built camera, source and ghost list';
  const pupilT = seedValues(inputs, 'pupil-ghost-t');
  const imageK = seedValues(inputs, 'image-ghost-k');
  const ringT = seedValues(inputs, 'ring-t', 1);
  for (const v of [pupilT, imageK, ringT]) if (typeof v === 'string') return v;
  const ts = [...(pupilT as number[]), ...(imageK as number[]).map(imageGhostT), ...(ringT as number[])];
  return { right, up, forward, sun, fov, aspect, pupils, seedPupils: (pupilT as number[]).length, ts, shape };
}

export function lensFlareMetrics(inputs: MetricInputs, out: MetricSet): void {
  if (inputs.manifest.graph.kind !== 'lens-flare') return;
  const o = builtOptics(inputs);
  if (typeof o === 'string') {
    for (const k of [
      'derived.flare-pupil-centres',
      'flare.ghost-max-axis-distance-px',
      'flare.ghost-max-position-error-px',
      'flare.shape-axis-ratio-change',
      'flare.shape-size-change',
      'flare.shape-axis-ratio-error',
    ])
      out.missing(k, o);
  } else {
    out.put(
      'derived.flare-pupil-centres',
      o.pupils,
      'ghost centres',
      'Derived',
      'length of the pupil-family list the compositor was built with (one centre per entry)',
    );
    ghostMetrics(inputs, out, o);
    shapeMetrics(inputs, out, o);
    elementMetrics(inputs, out, o);
  }
  emitterMetrics(inputs, out);
  samplerMetric(inputs, out);
  outputTransformMetric(inputs, out);
  bloomMetrics(inputs, out);
}

interface Optics {
  right: V3;
  up: V3;
  forward: V3;
  sun: V3;
  fov: number;
  aspect: number;
  pupils: number;
  seedPupils: number;
  ts: number[];
  shape: number;
}

/** Every isolated ghost's measured centroid against the optical-axis line and its Derived centre. */
function ghostMetrics(inputs: MetricInputs, out: MetricSet, o: Optics): void {
  const src = boundSource(projectSource(o.sun, o.right, o.up, o.forward, o.aspect, o.fov));
  let worstAxis = 0;
  let worstPosition = 0;
  let measured = 0;
  const absent: string[] = [];
  let size: { w: number; h: number } | null = null;
  o.ts.forEach((t, i) => {
    const name = `ghost-${String(i).padStart(2, '0')}`;
    const view = primaryView(inputs, name);
    if (!view) return absent.push(`${name} (no readback)`);
    size = { w: view.width, h: view.height };
    const blob = blobOf(lumaOf(view), view.width, view.height, CENTROID_THRESHOLD);
    if (!blob) return absent.push(`${name} (no energy in frame)`);
    const c: V2 = [blob.x, blob.y];
    const a = uvToPixel(src, view.width, view.height);
    const b = uvToPixel([0.5, 0.5], view.width, view.height);
    const expected = uvToPixel(ghostCentre(src, t), view.width, view.height);
    worstAxis = Math.max(worstAxis, distanceToLine(c, a, b));
    worstPosition = Math.max(worstPosition, Math.hypot(c[0] - expected[0], c[1] - expected[1]));
    measured++;
  });
  const list = `${o.seedPupils} pupil centres, ${o.ts.length - o.seedPupils - 1} image ghosts (t = 1 - k) and the spectral ring, t from the manifest's seedValues`;
  if (absent.length || !size) {
    const why = `ghost elements not measurable: ${absent.join(', ')}`;
    out.missing('flare.ghost-max-axis-distance-px', why);
    out.missing('flare.ghost-max-position-error-px', why);
    return;
  }
  const { w, h } = size as { w: number; h: number };
  const how = `luminance-weighted centroid of pixels above ${CENTROID_THRESHOLD * 100}% of each isolated element's peak, ${measured} elements (${list}), ${w}x${h}; source UV (${src.map((x) => x.toFixed(4)).join(', ')}) Derived by projecting the built sun direction with the built camera basis, ${inputs.adapter}`;
  out.put(
    'flare.ghost-max-axis-distance-px',
    worstAxis,
    'px',
    'Measured',
    `max perpendicular distance of a measured ghost centroid from the line through the source and the image centre; ${how}`,
  );
  out.put(
    'flare.ghost-max-position-error-px',
    worstPosition,
    'px',
    'Measured',
    `max |measured centroid - Derived mix(sourceUV, (0.5, 0.5), t)|, t the seed's; ${how}`,
  );
}

/** The isolated pupil at two FOVs, same field angle: axis ratio and size must not change. */
function shapeMetrics(inputs: MetricInputs, out: MetricSet, o: Optics): void {
  const a = primaryView(inputs, 'shape-fov-a');
  const b = primaryView(inputs, 'shape-fov-b');
  const keys = ['flare.shape-axis-ratio-change', 'flare.shape-size-change', 'flare.shape-axis-ratio-error'];
  const blobA = a && blobOf(lumaOf(a), a.width, a.height, CENTROID_THRESHOLD);
  const blobB = b && blobOf(lumaOf(b), b.width, b.height, CENTROID_THRESHOLD);
  if (!a || !b || !blobA || !blobB) {
    for (const k of keys) out.missing(k, 'shape-fov readbacks missing or empty');
    return;
  }
  const g = inputs.manifest.graph;
  const fovs = g.kind === 'lens-flare' ? `${g.fovDeg} and ${g.compareFovDeg} deg` : 'two FOVs';
  const how = `second moments of pixels above ${CENTROID_THRESHOLD * 100}% of the peak of isolated pupil ${o.shape} rendered at vertical FOV ${fovs}, the source at the same field angle, ${inputs.adapter}`;
  out.put(
    'flare.shape-axis-ratio-change',
    Math.abs(blobA.axisRatio - blobB.axisRatio) / blobA.axisRatio,
    'relative change',
    'Measured',
    `|r(A) - r(B)| / r(A), r = sqrt(minor/major) = ${blobA.axisRatio.toFixed(4)} vs ${blobB.axisRatio.toFixed(4)}; ${how}`,
  );
  const sizeA = Math.sqrt(blobA.major) / a.height;
  const sizeB = Math.sqrt(blobB.major) / b.height;
  out.put(
    'flare.shape-size-change',
    Math.abs(sizeA - sizeB) / sizeA,
    'relative change',
    'Measured',
    `|s(A) - s(B)| / s(A), s = sqrt(major moment) in screen heights = ${sizeA.toFixed(5)} vs ${sizeB.toFixed(5)}; ${how}`,
  );
  const cosine = fieldCos(o.sun, o.forward);
  const expected = pupilAxisRatio(cosine);
  out.put(
    'derived.flare-pupil-axis-ratio',
    expected,
    'ratio',
    'Derived',
    `radialRadius / tangentRadius = max(fieldCos, 0.34), fieldCos = clamp(dot(built sun, built forward), 0, 1) = ${cosine.toFixed(5)}`,
  );
  out.put(
    'flare.shape-axis-ratio-error',
    Math.abs(blobA.axisRatio - expected),
    'ratio',
    'Measured',
    `|measured axis ratio at FOV A (${blobA.axisRatio.toFixed(4)}) - Derived max(fieldCos, 0.34) (${expected.toFixed(4)})|; ${how}`,
  );
}

/** HDR emitter extraction and visibility, from the raw HDR plate and the flare-on-black views. */
function emitterMetrics(inputs: MetricInputs, out: MetricSet): void {
  const plate = primaryView(inputs, 'plate');
  const mask = primaryView(inputs, 'hot-mask');
  const behind = primaryView(inputs, 'flare-behind');
  if (!plate || !mask) {
    for (const k of ['flare.plate-peak-luma', 'flare.hot-mask-below-gate-max']) out.missing(k, 'plate or hot-mask readback missing');
  } else {
    const l = lumaOf(plate);
    const m = lumaOf(mask);
    let peak = 0;
    let leak = 0;
    let below = 0;
    for (let i = 0; i < l.length; i++) {
      peak = Math.max(peak, l[i]!);
      if (l[i]! < GATE_LOW) {
        below++;
        leak = Math.max(leak, m[i]!);
      }
    }
    out.put(
      'flare.plate-peak-luma',
      peak,
      'linear luminance',
      'Measured',
      `max Rec. 709 luminance of the raw HDR plate readback (bloom off), ${inputs.adapter}`,
    );
    out.put(
      'flare.hot-mask-below-gate-max',
      leak,
      'hot',
      'Measured',
      `max of the highlight-extraction mask over the ${below} plate pixels with luminance < ${GATE_LOW} (sky, ground, snow), ${inputs.adapter}`,
    );
    hotCurveMetrics(inputs, out, l, m);
  }
  if (!behind) out.missing('flare.behind-camera-max-luma', 'flare-behind readback missing');
  else {
    const l = lumaOf(behind);
    let max = 0;
    for (const v of l) max = Math.max(max, Number.isFinite(v) ? v : Infinity);
    out.put(
      'flare.behind-camera-max-luma',
      max,
      'linear luminance',
      'Measured',
      `max luminance of the flare contribution on black with the source direction negated (behind the camera, mirrored into the frame by projection), ${inputs.adapter}`,
    );
  }
}

/**
 * The extraction as a response curve: every plate pixel's mask against the seed's
 * hot = smoothstep(low, high, L) * (clamp(L / scale, 0, cap) + offset) of its own luminance.
 */
function hotCurveMetrics(inputs: MetricInputs, out: MetricSet, plateLuma: Float64Array, maskLuma: Float64Array): void {
  const c = seedValues(inputs, 'hot-response', 5);
  if (typeof c === 'string') return out.missing('flare.hot-curve-error', c);
  const [low, high, scale, cap, offset] = c as [number, number, number, number, number];
  let worst = 0;
  let ramp = 0;
  let above = 0;
  for (let i = 0; i < plateLuma.length; i++) {
    const L = plateLuma[i]!;
    const t = Math.min(Math.max((L - low) / (high - low), 0), 1);
    const want = t * t * (3 - 2 * t) * (Math.min(Math.max(L / scale, 0), cap) + offset);
    if (L > low && L < high) ramp++;
    if (L >= high) above++;
    worst = Math.max(worst, Math.abs(maskLuma[i]! - want) / Math.max(1, want));
  }
  // Without an extracted pixel the curve would be checked at zero only.
  if (!above) return out.missing('flare.hot-curve-error', `no plate pixel reaches the top of the ${low}-${high} gate`);
  out.put(
    'flare.hot-curve-error',
    worst,
    'relative',
    'Measured',
    `max |hot mask - smoothstep(${low}, ${high}, L) (clamp(L / ${scale}, 0, ${cap}) + ${offset})| / max(1, hot) over every plate pixel (${ramp} inside the ramp, ${above} above it), L the Rec. 709 luminance of the raw plate readback, ${inputs.adapter}`,
  );
}

/** The three bloom nodes' parameters as the built BloomNodes and composite gains hold them, against the seed's. */
function bloomParameterMetric(inputs: MetricInputs, out: MetricSet): void {
  const seed = inputs.manifest.seedValues?.['bloom-nodes'] ? seedValues(inputs, 'bloom-nodes', 12) : null;
  if (seed === null) return;
  if (typeof seed === 'string') return out.missing('flare.bloom-parameter-error', seed);
  const facts = primaryFacts(inputs);
  let worst = 0;
  const read: string[] = [];
  for (const [n, name] of ['source', 'halo', 'flare'].entries())
    for (const [p, param] of ['threshold', 'strength', 'radius', 'gain'].entries()) {
      const v = facts[`built.bloom-${name}-${param}`];
      if (v === undefined) return out.missing('flare.bloom-parameter-error', `the page did not report built.bloom-${name}-${param}`);
      worst = Math.max(worst, Math.abs(v - seed[4 * n + p]!) / seed[4 * n + p]!);
      read.push(`${name} ${param} ${v}`);
    }
  out.put(
    'flare.bloom-parameter-error',
    worst,
    'relative',
    'Measured',
    `max |built - seed| / seed over the threshold, strength and radius uniforms of the three BloomNodes the bloom pipeline renders and their composite gain uniforms (${read.join(', ')}), against seedValues.bloom-nodes`,
  );
}

/** The source and halo bloom seeds read back against the seed's gates, clamps and tint applied to the plate readback. */
function bloomSeedMetric(inputs: MetricInputs, out: MetricSet): void {
  const plate = primaryView(inputs, 'plate');
  const source = primaryView(inputs, 'bloom-seed-source');
  const halo = primaryView(inputs, 'bloom-seed-halo');
  const c = seedValues(inputs, 'bloom-seeds', 9);
  if (typeof c === 'string') return out.missing('flare.bloom-seed-error', c);
  if (!plate || !source || !halo) return out.missing('flare.bloom-seed-error', 'plate or bloom-seed readbacks missing');
  const [s0, s1, sMax, h0, h1, hMax, ...tint] = c;
  // Sum |read back - prediction| / sum prediction per seed and channel (a relative L1, as for the flare elements).
  const err = new Float64Array(6);
  const sum = new Float64Array(6);
  for (let i = 0; i < plate.width * plate.height; i++) {
    const rgb = [0, 1, 2].map((ch) => plate.data[i * plate.channels + ch]!);
    const l = 0.2126 * rgb[0]! + 0.7152 * rgb[1]! + 0.0722 * rgb[2]!;
    for (let ch = 0; ch < 3; ch++) {
      const wantS = Math.min(rgb[ch]! * smoothstep(s0!, s1!, l), sMax!);
      const wantH = Math.min(rgb[ch]! * smoothstep(h0!, h1!, l), hMax!) * tint[ch]!;
      err[ch]! += Math.abs(source.data[i * source.channels + ch]! - wantS);
      sum[ch]! += wantS;
      err[3 + ch]! += Math.abs(halo.data[i * halo.channels + ch]! - wantH);
      sum[3 + ch]! += wantH;
    }
  }
  const worst = Math.max(...Array.from(err, (e, k) => (sum[k]! > 0 ? e / sum[k]! : 0)));
  out.put(
    'flare.bloom-seed-error',
    worst,
    'relative',
    'Measured',
    `max over the two seeds and three channels of sum |seed read back - prediction| / sum prediction: source min(plate smoothstep(${s0}, ${s1}, L), ${sMax}), halo min(plate smoothstep(${h0}, ${h1}, L), ${hMax}) x (${tint.join(', ')}) (seedValues.bloom-seeds), L the Rec. 709 luminance of the plate readback, ${inputs.adapter}`,
  );
}

/** With the `bloom` feature: bloom is a response to the HDR signals, not the effect's only shape. */
function bloomMetrics(inputs: MetricInputs, out: MetricSet): void {
  bloomParameterMetric(inputs, out);
  const arm = inputs.build.arms.find((a) => a.name === inputs.primary);
  if (!arm?.features.includes('bloom')) return;
  bloomSeedMetric(inputs, out);
  const keys = ['flare.bloom-energy-fraction', 'flare.bloom-final-change'];
  const bloomed = primaryView(inputs, 'bloom');
  const flare = primaryView(inputs, 'flare-only');
  const final = primaryView(inputs, 'hdr');
  const baseline = primaryView(inputs, 'no-bloom');
  if (!bloomed || !flare || !final || !baseline)
    return keys.forEach((k) => out.missing(k, 'bloom, flare-only, hdr or no-bloom readback missing'));
  const sum = (xs: Float64Array) => xs.reduce((a, b) => a + (Number.isFinite(b) ? b : 0), 0);
  const b = sum(lumaOf(bloomed));
  const f = sum(lumaOf(flare));
  out.put(
    keys[0]!,
    b + f > 0 ? b / (b + f) : NaN,
    'fraction',
    'Measured',
    `summed luminance of the gained localized-bloom target / (bloom + the flare signal on black), ${inputs.adapter}`,
  );
  const a = lumaOf(final);
  const n = lumaOf(baseline);
  let change = 0;
  for (let i = 0; i < a.length; i++) change = Math.max(change, Math.abs(a[i]! - n[i]!));
  out.put(
    keys[1]!,
    change,
    'luminance',
    'Measured',
    `max |luminance(final) - luminance(non-bloom baseline)| over the frame, after the film stage, ${inputs.adapter}`,
  );
}
