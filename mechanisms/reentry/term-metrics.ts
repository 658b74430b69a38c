import { correlation } from '../../server/stats/statistics.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView, seedValues } from '../shared/metric-set.js';
import { facingMask, normalize, type V3 } from './derived.js';
import { type Along, logSeparation, meanAbsChange, monotoneBreaks, variationRate } from './field-rates.js';

const covered = (t: DecodedTarget, i: number) => t.data[i * t.channels + 3]! > 0.5;
const px = (t: DecodedTarget, i: number): V3 => [t.data[i * t.channels]!, t.data[i * t.channels + 1]!, t.data[i * t.channels + 2]!];
const luma = (t: DecodedTarget, i: number) => {
  const [r, g, b] = px(t, i);
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
};
/** Emission below this (linear luminance) counts as none: float16 readbacks of products of masks that are exactly zero. */
const DARK = 1e-3;

/**
 * The shell's separated terms (seed, Reentry shell shading), each read from its own emission view
 * against the inputs the seed names for it, which are computed here from the shell's world
 * position and normal readbacks and the seed's numbers: core heat only on flow-facing area (none
 * where the seed's facing mask is zero); a Fresnel envelope around the silhouette (its emission
 * correlated positively with the rim 1 - |N . V|); a shock band requiring high facing, rim
 * response and filaments (none where the facing mask or the filament fine^3.1 is zero or the shell
 * is seen head-on, and correlated positively with rim and filament).
 */
export function shellTermMetrics(inputs: MetricInputs, out: MetricSet, fall: V3): void {
  const key = 'reentry.shell-term-violations';
  const geometry = primaryView(inputs, 'shell-geometry');
  const normal = primaryView(inputs, 'shell-normal');
  const masks = primaryView(inputs, 'shell-masks');
  const [core, envelope, shock] = (['core', 'envelope', 'shock'] as const).map((t) => primaryView(inputs, `shell-${t}`));
  const edges = seedValues(inputs, 'facing-mask', 2);
  const noise = seedValues(inputs, 'shell-noise', 7);
  const f = primaryFacts(inputs);
  const eye = (['x', 'y', 'z'] as const).map((a) => f[`drawn.camera.world-${a}`]);
  if (!geometry || !normal || !masks || !core || !envelope || !shock)
    return out.missing(key, 'shell geometry, normal, mask or term readbacks missing');
  if (typeof edges === 'string' || typeof noise === 'string') return out.missing(key, [edges, noise].find((v) => typeof v === 'string')!);
  if (eye.some((v) => v === undefined)) return out.missing(key, 'the page reported no camera position');
  const exponent = noise[4]!;
  const pixels = Array.from({ length: normal.width * normal.height }, (_, i) => i).filter(
    (i) => covered(normal, i) && covered(geometry, i),
  );
  if (!pixels.length) return out.missing(key, 'the shell covered no pixel');
  const at = pixels.map((i) => {
    const n = normalize(px(normal, i));
    const p = px(geometry, i);
    const v = normalize([eye[0]! - p[0], eye[1]! - p[1], eye[2]! - p[2]]);
    return {
      mask: facingMask(n, fall, edges[0]!, edges[1]!),
      rim: 1 - Math.abs(n[0] * v[0] + n[1] * v[1] + n[2] * v[2]),
      filament: Math.max(masks.data[i * 4 + 2]!, 0) ** exponent,
      core: luma(core, i),
      envelope: luma(envelope, i),
      shock: luma(shock, i),
    };
  });
  type At = (typeof at)[number];
  /** Rises with: the term's emission correlates positively with its input (NaN, a constant term, counts as not). */
  const follows = (term: 'envelope' | 'shock', input: 'rim' | 'filament') =>
    correlation(
      at.map((a) => a[term]),
      at.map((a) => a[input]),
    ) > 0;
  const lit = (term: 'core' | 'shock', where: (a: At) => boolean) => at.filter((a) => where(a) && a[term] > DARK).length;
  const headOn = (a: At) => a.rim < 0.01;
  const broken: [string, number][] = [
    ['core lit where the facing mask is 0', lit('core', (a) => a.mask === 0)],
    ['shock lit where the facing mask is 0', lit('shock', (a) => a.mask === 0)],
    ['shock lit where the filament is 0', lit('shock', (a) => a.filament < 1e-4)],
    ['shock lit head-on (rim < 0.01)', lit('shock', headOn)],
    ['envelope not rising with the rim', follows('envelope', 'rim') ? 0 : 1],
    ['shock not rising with the rim', follows('shock', 'rim') ? 0 : 1],
    ['shock not rising with the filaments', follows('shock', 'filament') ? 0 : 1],
  ];
  const bad = broken.filter(([, n]) => n > 0);
  out.put(
    key,
    bad.reduce((s, [, n]) => s + n, 0),
    'pixels or rules',
    'Measured',
    `over ${pixels.length} shell pixels (${at.filter((a) => a.mask === 0).length} outside the facing mask smoothstep(${edges[0]}, ${edges[1]}, N . -fall), ${at.filter(headOn).length} head-on) with N, V from the shell's world normal and position readbacks and the drawn camera, filament = fine readback^${exponent}: shell-core, shell-envelope and shell-shock emission (luminance > ${DARK}) against the inputs the seed names for each${bad.length ? `: ${bad.map(([r, n]) => `${r} (${n})`).join(', ')}` : ''}; ${inputs.adapter}`,
  );
}

/** (t, channel) of every covered pixel of a wake diagnostic view. */
const along = (view: DecodedTarget, channel: number): Along => {
  const t: number[] = [];
  const v: number[] = [];
  for (let i = 0; i < view.width * view.height; i++) {
    if (!covered(view, i)) continue;
    t.push(view.data[i * 4]!);
    v.push(view.data[i * 4 + channel]!);
  }
  return { t, v };
};
const span = (s: Along) => [Math.min(...s.t), Math.max(...s.t)] as const;

/**
 * The wake's noise and fades from its diagnostic views (seed, Wake construction): the core and
 * the haze use different scales (the coarse band's variation per unit length) and speeds (its mean
 * change over the same interval at the same pixels), the fine band varies faster along the wake
 * than the coarse one, and the core's front gate rises from the front while its tail fade falls
 * towards the tail.
 */
export function wakeTermMetrics(inputs: MetricInputs, out: MetricSet): void {
  const views = Object.fromEntries(
    ['core-noise', 'core-noise-later', 'haze-noise', 'haze-noise-later', 'core-fades'].map((v) => [v, primaryView(inputs, v)]),
  );
  const scaleKey = 'reentry.haze-core-noise-scale-separation';
  const speedKey = 'reentry.haze-core-noise-speed-separation';
  const fineKey = 'reentry.wake-fine-over-coarse-rate';
  if (Object.values(views).some((v) => !v)) {
    for (const k of [scaleKey, speedKey, fineKey]) out.missing(k, 'core or haze noise readbacks missing');
  } else {
    const core = along(views['core-noise']!, 1);
    const haze = along(views['haze-noise']!, 1);
    const [c0, c1] = span(core);
    const [h0, h1] = span(haze);
    const from = Math.max(c0, h0);
    const to = Math.min(c1, h1);
    const rate = { core: variationRate(core, from, to), haze: variationRate(haze, from, to) };
    out.put(
      scaleKey,
      logSeparation(rate.haze, rate.core),
      'ln ratio',
      'Measured',
      `|ln(haze / core)| of the coarse band's total variation per unit wake length over their common t range [${from.toFixed(3)}, ${to.toFixed(3)}] (haze ${rate.haze.toPrecision(4)}, core ${rate.core.toPrecision(4)}), from the two layers' noise readbacks; ${inputs.adapter}`,
    );
    const change = (l: 'core' | 'haze') => meanAbsChange(along(views[`${l}-noise`]!, 1).v, along(views[`${l}-noise-later`]!, 1).v);
    const speed = { core: change('core'), haze: change('haze') };
    out.put(
      speedKey,
      logSeparation(speed.haze, speed.core),
      'ln ratio',
      'Measured',
      `|ln(haze / core)| of the coarse band's mean |change| per pixel between two readbacks a fixed interval apart (haze ${speed.haze.toPrecision(4)}, core ${speed.core.toPrecision(4)}); ${inputs.adapter}`,
    );
    const fine = variationRate(along(views['core-noise']!, 2), c0, c1);
    const coarse = variationRate(core, c0, c1);
    out.put(
      fineKey,
      fine / coarse,
      'ratio',
      'Measured',
      `the core's fine band's total variation per unit wake length / its coarse band's (${fine.toPrecision(4)} / ${coarse.toPrecision(4)}) over t in [${c0.toFixed(3)}, ${c1.toFixed(3)}]; ${inputs.adapter}`,
    );
  }
  fadeMetrics(inputs, out, views['core-fades']);
  profileMetrics(inputs, out);
  colourMetrics(inputs, out);
}

/** The front gate rises along t and closes the front; the tail fade falls along t and closes the tail. */
function fadeMetrics(inputs: MetricInputs, out: MetricSet, fades: DecodedTarget | undefined): void {
  const key = 'reentry.wake-fade-violations';
  if (!fades) return out.missing(key, 'core fade readback missing');
  const front = along(fades, 1);
  const tail = along(fades, 2);
  if (front.t.length < 2) return out.missing(key, 'the core wake covered fewer than two pixels');
  const [t0, t1] = span(front);
  const valueAt = (s: Along, t: number) => s.v[s.t.indexOf(t)]!;
  const middle = (s: Along) => {
    const inside = s.v.filter((_, i) => s.t[i]! >= 0.3 && s.t[i]! <= 0.4);
    return inside.length ? inside.reduce((a, b) => a + b, 0) / inside.length : NaN;
  };
  const rules: [string, boolean][] = [
    ['front gate falls somewhere along t', monotoneBreaks(front, true) > 1e-3],
    ['tail fade rises somewhere along t', monotoneBreaks(tail, false) > 1e-3],
    ['front gate at the frontmost pixel not below half its mid-wake value', !(valueAt(front, t0) < 0.5 * middle(front))],
    ['tail fade at the last pixel not below half its mid-wake value', !(valueAt(tail, t1) < 0.5 * middle(tail))],
  ];
  const bad = rules.filter(([, b]) => b).map(([r]) => r);
  out.put(
    key,
    bad.length,
    'rules',
    'Measured',
    `rules broken by the core's front gate and tail fade readbacks over ${front.t.length} pixels, t in [${t0.toFixed(3)}, ${t1.toFixed(3)}] (front gate ${valueAt(front, t0).toFixed(3)} at the front, ${middle(front).toFixed(3)} mid-wake t in [0.3, 0.4]; tail fade ${middle(tail).toFixed(3)} mid-wake, ${valueAt(tail, t1).toFixed(3)} at the tail)${bad.length ? `: ${bad.join(', ')}` : ''}; ${inputs.adapter}`,
  );
}

/**
 * The core's profile term and Fresnel against its profile distance, computed here from the wake's
 * world position and normal readbacks and the drawn camera: d = sqrt(1 - (N . V)^2), the distance
 * across the tube's elliptical cross-section as seen (0 on the axis seen face-on, 1 at the
 * silhouette). The profile term must fall with it and the Fresnel rise with it.
 */
function profileMetrics(inputs: MetricInputs, out: MetricSet): void {
  const key = 'reentry.wake-profile-violations';
  const profile = primaryView(inputs, 'core-profile');
  const geometry = primaryView(inputs, 'core-geometry');
  const normal = primaryView(inputs, 'core-normal');
  const f = primaryFacts(inputs);
  const eye = (['x', 'y', 'z'] as const).map((a) => f[`drawn.camera.world-${a}`]);
  if (!profile || !geometry || !normal) return out.missing(key, 'core profile, position or normal readback missing');
  if (eye.some((v) => v === undefined)) return out.missing(key, 'the page reported no camera position');
  const d: number[] = [];
  const term: number[] = [];
  const fresnel: number[] = [];
  for (let i = 0; i < profile.width * profile.height; i++) {
    if (!covered(profile, i) || !covered(geometry, i) || !covered(normal, i)) continue;
    const n = normalize(px(normal, i));
    const p = px(geometry, i);
    const v = normalize([eye[0]! - p[0], eye[1]! - p[1], eye[2]! - p[2]]);
    const c = n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
    d.push(Math.sqrt(Math.max(0, 1 - c * c)));
    term.push(profile.data[i * 4 + 1]!);
    fresnel.push(profile.data[i * 4 + 2]!);
  }
  if (d.length < 2) return out.missing(key, 'the core wake covered fewer than two pixels');
  const r = { profile: correlation(term, d), fresnel: correlation(fresnel, d) };
  const bad = [
    ...(r.profile < 0 ? [] : ['the profile term does not fall with the profile distance']),
    ...(r.fresnel > 0 ? [] : ['the Fresnel does not rise with the profile distance']),
  ];
  out.put(
    key,
    bad.length,
    'rules',
    'Measured',
    `over ${d.length} core wake pixels, profile distance sqrt(1 - (N . V)^2) from the wake's world normal and position readbacks and the drawn camera: correlation with the profile term ${r.profile.toFixed(3)}, with the Fresnel ${r.fresnel.toFixed(3)}${bad.length ? `: ${bad.join(', ')}` : ''}; ${inputs.adapter}`,
  );
}

/**
 * Overdraw and depth-test modes (seed, Diagnostics; Reentry shell shading: the shell depth tests;
 * Observed limits: the wake disables depth test): behind the opaque probe quad (B) of the overdraw
 * view, the shell (R) must add no fragment and the wakes (G) must still add theirs wherever a wake
 * covers (the wake depth view).
 */
export function overdrawMetrics(inputs: MetricInputs, out: MetricSet): void {
  const key = 'reentry.depth-mode-violations';
  const overdraw = primaryView(inputs, 'overdraw');
  const wake = primaryView(inputs, 'wake-depth');
  const shell = primaryView(inputs, 'shell-geometry');
  if (!overdraw || !wake || !shell) return out.missing(key, 'overdraw, wake depth or shell readback missing');
  const probed = (i: number) => overdraw.data[i * 4 + 2]! >= 0.5;
  const n = overdraw.width * overdraw.height;
  let wakes = 0;
  let shells = 0;
  let bad = { wake: 0, shell: 0 };
  let most = { shell: 0, wakes: 0 };
  for (let i = 0; i < n; i++) {
    most = { shell: Math.max(most.shell, overdraw.data[i * 4]!), wakes: Math.max(most.wakes, overdraw.data[i * 4 + 1]!) };
    if (!probed(i)) continue;
    if (covered(wake, i)) {
      wakes++;
      if (overdraw.data[i * 4 + 1]! < 0.5) bad = { ...bad, wake: bad.wake + 1 };
    }
    if (covered(shell, i)) shells++;
    if (overdraw.data[i * 4]! >= 0.5) bad = { ...bad, shell: bad.shell + 1 };
  }
  if (!wakes) return out.missing(key, 'no wake pixel lies behind the depth probe');
  out.put(
    key,
    bad.wake + bad.shell,
    'pixels',
    'Measured',
    `behind the overdraw view's opaque probe quad: ${bad.wake} of ${wakes} wake-covered pixels without a counted wake fragment (depth test on), ${bad.shell} pixels with a counted shell fragment (depth test off; ${shells} shell pixels lie behind it); at most ${most.wakes} wake and ${most.shell} shell fragments in a pixel of the view; ${inputs.adapter}`,
  );
}

/**
 * The wake's separate core, envelope and filament colours: each term's summed emission from its
 * own view as an (r, g) chromaticity (r / (r + g + b), g / (r + g + b)); the smallest distance
 * between two terms' chromaticities (0 when two terms are one colour).
 */
function colourMetrics(inputs: MetricInputs, out: MetricSet): void {
  const key = 'reentry.wake-colour-separation';
  const names = ['core-colour', 'envelope-colour', 'filament-colour'] as const;
  const views = names.map((n) => primaryView(inputs, `core-${n}`));
  if (views.some((v) => !v)) return out.missing(key, 'a core wake colour-term readback is missing');
  const chroma = views.map((v) => {
    const sum = [0, 0, 0];
    for (let i = 0; i < v!.width * v!.height; i++) if (covered(v!, i)) for (let c = 0; c < 3; c++) sum[c] = sum[c]! + v!.data[i * 4 + c]!;
    const total = sum[0]! + sum[1]! + sum[2]!;
    return total > 0 ? [sum[0]! / total, sum[1]! / total] : [NaN, NaN];
  });
  const pairs = (
    [
      [0, 1],
      [0, 2],
      [1, 2],
    ] as const
  ).map(([a, b]) => Math.hypot(chroma[a]![0]! - chroma[b]![0]!, chroma[a]![1]! - chroma[b]![1]!));
  out.put(
    key,
    Math.min(...pairs),
    'chromaticity',
    'Measured',
    `smallest (r, g) chromaticity distance between the core wake's summed ${names.join(', ')} emissions, each from its own view (chromaticities ${chroma.map((c) => `(${c.map((x) => x.toFixed(3)).join(', ')})`).join(', ')}); ${inputs.adapter}`,
  );
}
