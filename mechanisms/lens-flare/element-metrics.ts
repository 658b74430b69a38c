import { lumaOf } from '../../server/image/bands.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView, seedValues } from '../shared/metric-set.js';
import { smoothstep } from '../shared/shader-math.js';
import {
  acesFilmic,
  beyondFrame,
  bilinear,
  boundSource,
  detectHdrSun,
  ellipseDistanceOf,
  fieldCos,
  hotOf,
  projectSource,
  type StarPair,
  sensorOf,
  starOf,
  uvToPixel,
  type V2,
  type V3,
  visibilityOf,
} from './derived.js';

/** The camera and source the page built, as derived.ts needs them. */
export interface BuiltView {
  right: V3;
  up: V3;
  forward: V3;
  sun: V3;
  fov: number;
  aspect: number;
  /** Number of pupil centres in the seed's family (the manifest's pupil-ghost-t). */
  seedPupils: number;
}

const rgbAt = (t: DecodedTarget, i: number): V3 => [t.data[i * t.channels]!, t.data[i * t.channels + 1]!, t.data[i * t.channels + 2]!];
const luma = (c: V3) => 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
const uvOf = (x: number, y: number, t: { width: number; height: number }): V2 => [(x + 0.5) / t.width, (y + 0.5) / t.height];

/** Smallest normal half float: below it a float16 readback holds an absolute, not a relative, precision. */
const HALF_MIN_NORMAL = 2 ** -14;

/** Sum |measured - predicted| / sum predicted over one channel of a view (predicted per pixel), pixels predicted under `minimum` left out. */
function relativeL1(t: DecodedTarget, c: number, predict: (uv: V2) => number, minimum = 0): number {
  let err = 0;
  let sum = 0;
  for (let y = 0; y < t.height; y++)
    for (let x = 0; x < t.width; x++) {
      const want = predict(uvOf(x, y, t));
      if (Math.abs(want) < minimum) continue;
      err += Math.abs(t.data[(y * t.width + x) * t.channels + c]! - want);
      sum += Math.abs(want);
    }
  return sum > 0 ? err / sum : Number.NaN;
}

/**
 * Every flare element the seed gives numbers for, predicted per pixel from the seed's constants the
 * manifest states and compared with its isolated readback: the four image ghosts (from the plate
 * readback itself), the spectral ring and the source star; the source's visibility and bound; the
 * film stage; the flare's legibility without bloom; energy outside the listed elements; the
 * detected sun against the projected source; the plate grading with its edge offset.
 */
export function elementMetrics(inputs: MetricInputs, out: MetricSet, o: BuiltView): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'lens-flare') return;
  const hot = seedValues(inputs, 'hot-response', 5);
  const vis = seedValues(inputs, 'source-visibility', 5);
  if (typeof hot === 'string' || typeof vis === 'string') {
    for (const k of [
      'flare.image-ghost-error',
      'flare.ring-error',
      'flare.star-error',
      'flare.visibility-error',
      'flare.source-bound-error',
    ])
      out.missing(k, typeof hot === 'string' ? hot : (vis as string));
  } else {
    const [facingLow, facingHigh, fade, lo, hi] = vis as number[];
    const contextOf = (sun: V3): Context => {
      const raw = projectSource(sun, o.right, o.up, o.forward, o.aspect, o.fov);
      const cosine = fieldCos(sun, o.forward);
      const visibility = visibilityOf(cosine, raw, facingLow!, facingHigh!, fade!);
      const source: V2 = [Math.min(hi!, Math.max(lo!, raw[0])), Math.min(hi!, Math.max(lo!, raw[1]))];
      const energy = hotOf(g.sunLuminance, hot) * visibility * g.strength;
      return { o, source, cosine, energy, visibility, hot };
    };
    const ctx = contextOf(o.sun);
    imageGhostMetric(inputs, out, ctx);
    ringMetric(inputs, out, ctx, `ghost-${String(o.seedPupils + 4).padStart(2, '0')}`, 'flare.ring-error');
    const f = primaryFacts(inputs);
    const fadeSun = ['x', 'y', 'z'].map((a) => f[`built.sun-ring-fade-${a}`]);
    if (fadeSun.some((v) => v === undefined)) out.missing('flare.ring-fade-error', 'the page did not report built.sun-ring-fade');
    // Only the ring's tail reaches into the frame there, much of it below the half-float normal range.
    else ringMetric(inputs, out, contextOf(fadeSun as V3), 'ring-off-frame', 'flare.ring-fade-error', HALF_MIN_NORMAL);
    starMetric(inputs, out, ctx);
    sourceMetrics(inputs, out, o, vis as number[]);
  }
  filmMetrics(inputs, out, o);
  unlistedEnergyMetric(inputs, out, o);
  sunDetectorMetric(inputs, out, o);
  gradingMetric(inputs, out);
}

/** The panorama texture's sampler as built: horizontal repeat, vertical clamp. */
export function samplerMetric(inputs: MetricInputs, out: MetricSet): void {
  const f = primaryFacts(inputs);
  const s = f['built.panorama-wrap-s-repeat'];
  const t = f['built.panorama-wrap-t-clamp'];
  if (s === undefined || t === undefined)
    return out.missing('flare.panorama-sampler-violations', 'the page did not report the panorama texture wrap modes');
  out.put(
    'flare.panorama-sampler-violations',
    (s ? 0 : 1) + (t ? 0 : 1),
    'violations',
    'Measured',
    `wrap modes of the equirect panorama texture the plate samples: horizontal ${s ? 'repeat' : 'not repeat'}, vertical ${t ? 'clamp to edge' : 'not clamp'}`,
  );
}

interface Context {
  o: BuiltView;
  source: V2;
  cosine: number;
  energy: number;
  visibility: number;
  hot: number[];
}

/** Image ghost j, channel c: weight * hot(luma(plate(0.5 + (uv - 0.5) / k_c))) inside the frame, k_c = k -+ dispersion. */
function imageGhostMetric(inputs: MetricInputs, out: MetricSet, x: Context): void {
  const plate = primaryView(inputs, 'plate');
  const k = seedValues(inputs, 'image-ghost-k', 4);
  const d = seedValues(inputs, 'image-ghost-dispersion', 4);
  const w = seedValues(inputs, 'image-ghost-weights', 12);
  const why = [k, d, w].find((v) => typeof v === 'string') ?? (plate ? undefined : 'plate readback missing');
  if (why || !plate) return out.missing('flare.image-ghost-error', String(why));
  const g = inputs.manifest.graph as { strength: number };
  let worst = 0;
  const parts: string[] = [];
  for (let j = 0; j < 4; j++) {
    const view = primaryView(inputs, `ghost-${String(x.o.seedPupils + j).padStart(2, '0')}`);
    if (!view) return out.missing('flare.image-ghost-error', `isolated image ghost ${j} readback missing`);
    for (let c = 0; c < 3; c++) {
      const kc = (k as number[])[j]! + (c - 1) * (d as number[])[j]!;
      const weight = (w as number[])[3 * j + c]!;
      const e = relativeL1(view, c, (uv) => {
        const s: V2 = [0.5 + (uv[0] - 0.5) / kc, 0.5 + (uv[1] - 0.5) / kc];
        if (beyondFrame(s) > 0) return 0;
        const rgb = [0, 1, 2].map((ch) => bilinear(plate.data, plate.width, plate.height, plate.channels, ch, s)) as V3;
        return weight * hotOf(luma(rgb), x.hot) * x.visibility * g.strength;
      });
      worst = Math.max(worst, e);
      parts.push(e.toExponential(2));
    }
  }
  out.put(
    'flare.image-ghost-error',
    worst,
    'relative L1',
    'Measured',
    `max over the four image ghosts and three channels of sum |isolated ghost - weight x hot(luma(plate at 0.5 + (uv - 0.5) / (k -+ dispersion)))| / sum prediction, k, dispersion and RGB weights from seedValues, the plate its own readback filtered bilinearly (${parts.join(', ')}), ${inputs.adapter}`,
  );
}

/**
 * The spectral ring: exp(-((e_c - 1) / width_c)^2) on the field-deformed ellipse of radius r_c about
 * ghostCenter(t), faded by 1 - smoothstep(f0, f1, centre beyond the frame); read from one isolated
 * ring view whose source the context describes.
 */
function ringMetric(inputs: MetricInputs, out: MetricSet, x: Context, name: string, key: string, minimum = 0): void {
  const r = seedValues(inputs, 'spectral-ring', 8);
  const t = seedValues(inputs, 'ring-t', 1);
  const gain = seedValues(inputs, 'authored-layer-gains', 2);
  const view = primaryView(inputs, name);
  const why = [r, t, gain].find((v) => typeof v === 'string') ?? (view ? undefined : `isolated ring readback ${name} missing`);
  if (why || !view) return out.missing(key, String(why));
  const [radius, spread, minBlue, w0, w1, w2, f0, f1] = r as number[];
  const fieldSin = Math.sqrt(Math.max(0, 1 - x.cosine * x.cosine));
  const s = fieldSin * spread!;
  const radii = [radius! + s, radius!, Math.max(minBlue!, radius! - s)];
  const widths = [w0!, w1!, w2!];
  const centreUv: V2 = [x.source[0] + (0.5 - x.source[0]) * (t as number[])[0]!, x.source[1] + (0.5 - x.source[1]) * (t as number[])[0]!];
  const centre = sensorOf(centreUv, x.o.aspect);
  const a = sensorOf(x.source, x.o.aspect);
  const len = Math.hypot(...a);
  const axis: V2 = len > 1e-6 ? [a[0] / len, a[1] / len] : [1, 0];
  const fadeK = 1 - smoothstep(f0!, f1!, beyondFrame(centreUv));
  const radialScale = Math.max(x.cosine, 0.34);
  let worst = 0;
  const read: string[] = [];
  for (let c = 0; c < 3; c++) {
    const e = relativeL1(
      view,
      c,
      (uv) => {
        const p = sensorOf(uv, x.o.aspect);
        const el = ellipseDistanceOf([p[0] - centre[0], p[1] - centre[1]], axis, radialScale * radii[c]!, radii[c]!);
        return Math.exp(-(((el - 1) / widths[c]!) ** 2)) * fadeK * x.energy * (gain as number[])[1]!;
      },
      minimum,
    );
    if (Number.isNaN(e)) continue;
    worst = Math.max(worst, e);
    read.push('RGB'[c]!);
  }
  if (!read.length) return out.missing(key, `no pixel of ${name} is predicted at or above ${minimum}`);
  out.put(
    key,
    worst,
    'relative L1',
    'Measured',
    `max over ${read.join(', ')} of sum |isolated ring (${name}) - prediction| / sum prediction${minimum ? ` over pixels predicted at least ${minimum.toExponential(2)} (half-float normal range)` : ''}; source (${x.source.map((v) => v.toFixed(3)).join(', ')}), visibility ${x.visibility.toFixed(4)}, centre ${beyondFrame(centreUv).toFixed(4)} UV beyond the frame; radii ${radii.map((v) => v.toFixed(5)).join(', ')} (0.056 +- fieldSin x ${spread}, blue at least ${minBlue}), widths ${widths.join(', ')}, fade ${f0}-${f1} UV beyond the frame (${fadeK.toFixed(3)} here), from seedValues; the ring gain ${(gain as number[])[1]} is the page's authored energy; ${inputs.adapter}`,
  );
}

/** The source star: gain * sum of the seed's ray pairs at the (bounded) source, times the emitter energy. */
function starMetric(inputs: MetricInputs, out: MetricSet, x: Context): void {
  const s = seedValues(inputs, 'star', 13);
  const gain = seedValues(inputs, 'authored-layer-gains', 2);
  const view = primaryView(inputs, `ghost-${String(x.o.seedPupils + 5).padStart(2, '0')}`);
  const why = [s, gain].find((v) => typeof v === 'string') ?? (view ? undefined : 'isolated star readback missing');
  if (why || !view) return out.missing('flare.star-error', String(why));
  const v = s as number[];
  const pairs: StarPair[] = [0, 1, 2, 3].map((i) => ({
    angleDeg: v[i]!,
    mirrored: v[i]! !== 0 && v[i]! !== 90,
    cross: v[4 + i]!,
    along: v[8 + i]!,
  }));
  const src = sensorOf(x.source, x.o.aspect);
  const tint = (gain as number[])[0]!;
  const e = relativeL1(view, 0, (uv) => {
    const p = sensorOf(uv, x.o.aspect);
    return starOf([p[0] - src[0], p[1] - src[1]], pairs, v[12]!) * x.energy * tint;
  });
  out.put(
    'flare.star-error',
    e,
    'relative L1',
    'Measured',
    `sum |isolated star (red) - prediction| / sum prediction over the whole frame (a star anywhere else, a ghost centre included, counts): rays at ${pairs.map((p) => (p.mirrored ? `+-${p.angleDeg}` : p.angleDeg)).join(', ')} deg, cross-axis ${pairs.map((p) => p.cross).join(', ')}, longitudinal ${pairs.map((p) => p.along).join(', ')}, gain ${v[12]} (seedValues.star), red tint ${tint} authored; ${inputs.adapter}`,
  );
}

/** The source views: visibility (facing x off-frame fade) and the bounded source against the seed, source in, off and far off frame. */
function sourceMetrics(inputs: MetricInputs, out: MetricSet, o: BuiltView, vis: number[]): void {
  const [facingLow, facingHigh, fade, lo, hi] = vis;
  const f = primaryFacts(inputs);
  let visErr = 0;
  let boundErr = 0;
  const seen: string[] = [];
  for (const [name, key] of [
    ['source', 'sun'],
    ['source-off-frame', 'sun-off-frame'],
    ['source-far', 'sun-far'],
  ] as const) {
    const view = primaryView(inputs, name);
    const sun = ['x', 'y', 'z'].map((a) => f[`built.${key}-${a}`]);
    if (!view || sun.some((v) => v === undefined)) {
      for (const k of ['flare.visibility-error', 'flare.source-bound-error']) out.missing(k, `${name} readback or built.${key} missing`);
      return;
    }
    const raw = projectSource(sun as V3, o.right, o.up, o.forward, o.aspect, o.fov);
    const want = visibilityOf(fieldCos(sun as V3, o.forward), raw, facingLow!, facingHigh!, fade!);
    const bounded: V2 = [Math.min(hi!, Math.max(lo!, raw[0])), Math.min(hi!, Math.max(lo!, raw[1]))];
    for (let i = 0; i < view.width * view.height; i++) {
      visErr = Math.max(visErr, Math.abs(view.data[i * view.channels + 3]! - want));
      boundErr = Math.max(
        boundErr,
        Math.abs(view.data[i * view.channels]! - bounded[0]) / Math.max(1, Math.abs(bounded[0])),
        Math.abs(view.data[i * view.channels + 1]! - bounded[1]) / Math.max(1, Math.abs(bounded[1])),
      );
    }
    seen.push(`${name}: source (${raw.map((v) => v.toFixed(3)).join(', ')}), visibility ${want.toFixed(4)}`);
  }
  const how = `${seen.join('; ')}; the sun directions the page built projected with its camera, ${inputs.adapter}`;
  fieldBasisMetric(inputs, out, o, vis);
  out.put(
    'flare.visibility-error',
    visErr,
    'visibility',
    'Measured',
    `max |visibility read back - smoothstep(${facingLow}, ${facingHigh}, fieldCos) x clamp(1 - beyond / ${fade}, 0, 1)| over every pixel of three source views; ${how}`,
  );
  out.put(
    'flare.source-bound-error',
    boundErr,
    'relative',
    'Measured',
    `max |source UV read back - clamp(projected, ${lo}, ${hi})| / max(1, |that|) per axis over three source views (the far one beyond the bound); ${how}`,
  );
}

/** The field diagnostics: radial direction and field cosine (field-basis view), field sine (source view), against the built sun and camera. */
function fieldBasisMetric(inputs: MetricInputs, out: MetricSet, o: BuiltView, vis: number[]): void {
  const basis = primaryView(inputs, 'field-basis');
  const source = primaryView(inputs, 'source');
  if (!basis || !source) return out.missing('flare.field-basis-error', 'field-basis or source readback missing');
  const raw = projectSource(o.sun, o.right, o.up, o.forward, o.aspect, o.fov);
  const bounded: V2 = [Math.min(vis[4]!, Math.max(vis[3]!, raw[0])), Math.min(vis[4]!, Math.max(vis[3]!, raw[1]))];
  const a = sensorOf(bounded, o.aspect);
  const len = Math.hypot(...a);
  const cosine = fieldCos(o.sun, o.forward);
  const want = [a[0] / len, a[1] / len, cosine];
  const sine = Math.sqrt(Math.max(0, 1 - cosine * cosine));
  let worst = 0;
  for (let i = 0; i < basis.width * basis.height; i++) {
    for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(basis.data[i * basis.channels + c]! - want[c]!));
    worst = Math.max(worst, Math.abs(source.data[i * source.channels + 2]! - sine));
  }
  out.put(
    'flare.field-basis-error',
    worst,
    'absolute',
    'Measured',
    `max |read back - Derived| of the radial direction (${want[0]!.toFixed(4)}, ${want[1]!.toFixed(4)}) = normalize of the aspect-correct source offset, fieldCos = ${cosine.toFixed(5)} = clamp(dot(sun, forward), 0, 1) and fieldSin = sqrt(1 - fieldCos^2), from the built sun and camera, ${inputs.adapter}`,
  );
}

/**
 * The film stage on the graded plate (effect mix 0, no bloom): the seed's transitions, the page's
 * authored step depths; grain is a hash of a 1919 x 1087 cell grid that cannot be recomputed, so
 * each pixel may differ by up to half the seed's grain amplitude under its luminance fade.
 */
function filmMetrics(inputs: MetricInputs, out: MetricSet, o: BuiltView): void {
  const graded = primaryView(inputs, 'graded-plate');
  const mixZero = primaryView(inputs, 'mix-zero');
  const hdr = primaryView(inputs, 'hdr');
  const film = seedValues(inputs, 'film-stage', 22);
  const depths = seedValues(inputs, 'film-depths', 5);
  const why =
    [film, depths].find((v) => typeof v === 'string') ??
    (graded && mixZero && hdr ? undefined : 'graded-plate, mix-zero or hdr readback missing');
  if (why || !graded || !mixZero || !hdr) {
    for (const k of ['flare.film-error', 'flare.no-bloom-flare-peak']) out.missing(k, String(why));
    return;
  }
  const F = film as number[];
  const [shadowDepth, tr, tg, tb, shoulder] = depths as number[];
  let worst = 0;
  for (let y = 0; y < graded.height; y++)
    for (let x = 0; x < graded.width; x++) {
      const i = y * graded.width + x;
      const c = rgbAt(graded, i);
      const l = luma(c);
      const uv = uvOf(x, y, graded);
      const p = sensorOf(uv, o.aspect);
      const sh = shadowDepth! + (1 - shadowDepth!) * smoothstep(F[0]!, F[1]!, l);
      const wt = smoothstep(F[2]!, F[3]!, l);
      const so = smoothstep(F[4]!, F[5]!, l);
      const pr = 1 + (F[8]! - 1) * smoothstep(F[6]!, F[7]!, l);
      const warm = c.map((v, ch) => v * sh * (1 + ([tr, tg, tb][ch]! - 1) * wt));
      const print = warm.map((v) => (v + (v / (v * shoulder! + 1) - v) * so) * pr) as V3;
      const lp = luma(print);
      const ds = smoothstep(F[9]!, F[10]!, l) * F[11]!;
      const vignette = 1 - smoothstep(F[12]!, F[13]!, p[0] * p[0] + p[1] * p[1]) * F[14]!;
      const grain = 0.5 * F[19]! * (1 - smoothstep(F[20]!, F[21]!, l));
      for (let ch = 0; ch < 3; ch++) {
        const want = (print[ch]! + (lp - print[ch]!) * ds) * vignette;
        const got = mixZero.data[i * mixZero.channels + ch]!;
        worst = Math.max(worst, Math.max(Math.abs(got - want) - grain, 0) / Math.max(Math.abs(want), 1e-2));
      }
    }
  out.put(
    'flare.film-error',
    worst,
    'relative',
    'Measured',
    `max over pixels and channels of (|final at effect mix 0 - film(graded plate)| - grain bound) / max(|film|, 0.01): shadow ${F[0]}-${F[1]}, warm ${F[2]}-${F[3]}, shoulder ${F[4]}-${F[5]}, print density ${F[6]}-${F[7]} to ${F[8]}, desaturation ${F[9]}-${F[10]} max ${F[11]}, vignette ${F[12]}-${F[13]} max ${F[14]} (seedValues.film-stage), step depths ${(depths as number[]).join(', ')} authored (seedValues.film-depths), grain bound ${F[19]} / 2 under the ${F[20]}-${F[21]} fade (its ${F[15]} x ${F[16]} grid and drift not recomputed); ${inputs.adapter}`,
  );
  const a = lumaOf(hdr);
  const b = lumaOf(mixZero);
  let peak = 0;
  for (let i = 0; i < a.length; i++) peak = Math.max(peak, a[i]! - b[i]!);
  out.put(
    'flare.no-bloom-flare-peak',
    peak,
    'linear luminance',
    'Measured',
    `max luminance(final, effect mix 1) - luminance(final, effect mix 0), both without bloom and after the film stage: what the additive layers add by themselves, ${inputs.adapter}`,
  );
}

/** Flare energy outside the seed's finite list of elements: the whole flare against the sum of its listed isolated elements. */
function unlistedEnergyMetric(inputs: MetricInputs, out: MetricSet, o: BuiltView): void {
  const whole = primaryView(inputs, 'flare-only');
  const listed = o.seedPupils + 4 + 3;
  const parts = Array.from({ length: listed }, (_, i) => primaryView(inputs, `ghost-${String(i).padStart(2, '0')}`));
  if (!whole || parts.some((p) => !p))
    return out.missing('flare.unlisted-energy-fraction', 'flare-only or isolated element readbacks missing');
  let residual = 0;
  let total = 0;
  for (let i = 0; i < whole.width * whole.height; i++)
    for (let c = 0; c < 3; c++) {
      const sum = parts.reduce((s, p) => s + p!.data[i * p!.channels + c]!, 0);
      const v = whole.data[i * whole.channels + c]!;
      residual += Math.abs(v - sum);
      total += Math.abs(v);
    }
  out.put(
    'flare.unlisted-energy-fraction',
    total > 0 ? residual / total : Number.NaN,
    'fraction',
    'Measured',
    `sum |flare on black - sum of its ${listed} listed elements rendered alone (${o.seedPupils} seed pupil centres, 4 image ghosts, ring, star, veil)| / sum flare, ${inputs.adapter}`,
  );
}

/**
 * detectHdrSun on the raw plate readback against the source the built sun direction projects to (the
 * plate's panorama ray), and against the seed's initial source UV where the manifest states it: the
 * workload's field direction is the one that projects there at the seed's initial FOV, so a camera
 * of another FOV moves the detected sun off it.
 */
function sunDetectorMetric(inputs: MetricInputs, out: MetricSet, o: BuiltView): void {
  const plate = primaryView(inputs, 'plate');
  const d = seedValues(inputs, 'sun-detector', 3);
  const keys = ['flare.plate-sun-offset-px', 'flare.initial-source-offset-px'];
  if (typeof d === 'string' || !plate) return keys.forEach((k) => out.missing(k, typeof d === 'string' ? d : 'plate readback missing'));
  const found = detectHdrSun(lumaOf(plate), plate.width, plate.height, d[0]!, d[1]!, d[2]!);
  if (!found) return keys.forEach((k) => out.missing(k, 'no positive luminance in the plate'));
  const detector = `detectHdrSun(plate): luminance-weighted centroid of pixels above ${d[2]} of the peak within max(${d[0]} px, floor(${d[1]} min(w, h))) = ${found.radius} px of it, at (${found.x.toFixed(3)}, ${found.y.toFixed(3)})`;
  const initial = seedValues(inputs, 'initial-source-uv', 2);
  if (typeof initial === 'string') out.missing(keys[1]!, initial);
  else {
    const at = uvToPixel([initial[0]!, initial[1]!], plate.width, plate.height);
    out.put(
      keys[1]!,
      Math.hypot(found.x - at[0], found.y - at[1]),
      'px',
      'Measured',
      `|${detector} - the seed's initial source UV (${initial.join(', ')}) top-origin at (${at.map((v) => v.toFixed(3)).join(', ')})|, ${plate.width}x${plate.height} plate, ${inputs.adapter}`,
    );
  }
  const want = uvToPixel(boundSource(projectSource(o.sun, o.right, o.up, o.forward, o.aspect, o.fov)), plate.width, plate.height);
  out.put(
    'flare.plate-sun-offset-px',
    Math.hypot(found.x - want[0], found.y - want[1]),
    'px',
    'Measured',
    `|${detector} - projected source (${want.map((v) => v.toFixed(3)).join(', ')})|; the plate is sampled through the panorama ray, ${inputs.adapter}`,
  );
}

/**
 * The plate grading before composition over every pixel: channel gain * mix(luma(c), c, saturation),
 * c = gain * (R at uv + s, G at uv, B at uv - s), s = (uv - 0.5) * offset / 0.5, the plate readback
 * filtered bilinearly at the offset samples.
 */
function gradingMetric(inputs: MetricInputs, out: MetricSet): void {
  const plate = primaryView(inputs, 'plate');
  const graded = primaryView(inputs, 'graded-plate');
  const c = seedValues(inputs, 'plate-grading', 6);
  if (!plate || !graded) return out.missing('flare.plate-grading-error', 'plate or graded-plate readback missing');
  if (typeof c === 'string') return out.missing('flare.plate-grading-error', c);
  const [offset, gain, saturation, ...channel] = c as number[];
  let worst = 0;
  for (let y = 0; y < plate.height; y++)
    for (let x = 0; x < plate.width; x++) {
      const uv = uvOf(x, y, plate);
      const s: V2 = [((uv[0] - 0.5) * offset!) / 0.5, ((uv[1] - 0.5) * offset!) / 0.5];
      const at = (ch: number, k: number) =>
        bilinear(plate.data, plate.width, plate.height, plate.channels, ch, [uv[0] + k * s[0], uv[1] + k * s[1]]);
      const rgb: V3 = [at(0, 1) * gain!, at(1, 0) * gain!, at(2, -1) * gain!];
      const l = luma(rgb);
      for (let ch = 0; ch < 3; ch++) {
        const want = (l + (rgb[ch]! - l) * saturation!) * channel[ch]!;
        worst = Math.max(
          worst,
          Math.abs(graded.data[(y * plate.width + x) * graded.channels + ch]! - want) / Math.max(Math.abs(want), 1e-3),
        );
      }
    }
  out.put(
    'flare.plate-grading-error',
    worst,
    'relative',
    'Measured',
    `max relative |graded plate - (${channel.join(', ')}) * mix(luma(c), c, ${saturation}), c = ${gain} * (R, G, B of the plate at uv + s, uv, uv - s), s = (uv - 0.5) x ${offset} / 0.5| over every pixel, the plate readback filtered bilinearly, ${inputs.adapter}`,
  );
}

/** The output transform on the final HDR readback: ACES filmic at the seed's exposure, every pixel and channel. */
export function outputTransformMetric(inputs: MetricInputs, out: MetricSet): void {
  const hdr = primaryView(inputs, 'hdr');
  const display = primaryView(inputs, 'display');
  const exposure = seedValues(inputs, 'output-transform', 1);
  if (typeof exposure === 'string') return out.missing('flare.aces-output-error', exposure);
  if (!hdr || !display) return out.missing('flare.aces-output-error', 'hdr or display readback missing');
  let worst = 0;
  for (let i = 0; i < hdr.width * hdr.height; i++) {
    const want = acesFilmic(rgbAt(hdr, i), exposure[0]!);
    for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(display.data[i * display.channels + c]! - want[c]!));
  }
  out.put(
    'flare.aces-output-error',
    worst,
    'display value',
    'Measured',
    `max |display readback - ACES filmic(final HDR readback x ${exposure[0]} / 0.6)| per pixel and channel (Hill's RRT + ODT fit with its sRGB / RRT_SAT matrices, clamped to [0, 1]), ${inputs.adapter}`,
  );
}
