import { lumaOf } from '../../server/image/bands.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView, seedValues } from '../shared/metric-set.js';
import { is, type PipelineRule, pipelineViolations } from '../shared/pipeline-rules.js';
import { ellipsoidSupport, facingMask, hierarchyViolations, normalize, shellNoise, type V3, wakeFrame, wakeVertex } from './derived.js';
import { sampledVertices, WAKE_LAYERS, type WakeLayer } from './samples.js';
import { overdrawMetrics, shellTermMetrics, wakeTermMetrics } from './term-metrics.js';

type Facts = Record<string, number>;
const covered = (t: DecodedTarget, i: number) => t.data[i * t.channels + 3]! > 0.5;
const px = (t: DecodedTarget, i: number): V3 => [t.data[i * t.channels]!, t.data[i * t.channels + 1]!, t.data[i * t.channels + 2]!];
const column = (f: Facts, layer: string, c: number): V3 | undefined => {
  const v = [0, 1, 2].map((r) => f[`drawn.${layer}.matrix-${c * 4 + r}`]);
  return v.every((x) => x !== undefined) ? (v as V3) : undefined;
};

export function reentryMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'reentry') return;
  const f = primaryFacts(inputs);
  const fall = normalize(g.fallDirection);
  compositionMetrics(inputs, out, f);
  frameMetrics(out, f, fall);
  passMetrics(out, f);
  wakeGeometryMetrics(inputs, out, f);
  shellMetrics(inputs, out, fall, g.timeSeconds, g.externalFlow);
  shellTermMetrics(inputs, out, fall);
  wakeTermMetrics(inputs, out);
  overdrawMetrics(inputs, out);
  opacityMetrics(inputs, out);
  occluderMetrics(inputs, out);
}

/** Shell + core + haze + two lobes drawn in the composite; the shell the ship's own vertices, scaled. */
function compositionMetrics(inputs: MetricInputs, out: MetricSet, f: Facts): void {
  const n = (l: string) => f[`drawn.layers.${l}`] ?? 0;
  const layers =
    Math.min(n('shell'), 1) + Math.min(n('core'), 1) + Math.min(n('haze'), 1) + Math.min(n('lobe-left'), 1) + Math.min(n('lobe-right'), 1);
  out.put(
    'reentry.layers-composed',
    layers,
    'layers',
    'Measured',
    `distinct seed layers among the render objects the composite drew (shell ${n('shell')}, core ${n('core')}, haze ${n('haze')}, lobes ${n('lobe-left')} + ${n('lobe-right')}), ${inputs.adapter}`,
  );

  const scale = seedValues(inputs, 'shell-scale', 1);
  const shipCols = [0, 1, 2].map((c) => column(f, 'ship', c));
  const shellCols = [0, 1, 2].map((c) => column(f, 'shell', c));
  if (typeof scale === 'string') out.missing('reentry.shell-scale-error', scale);
  else if (shipCols.some((c) => !c) || shellCols.some((c) => !c))
    out.missing('reentry.shell-scale-error', 'the composite drew no ship or no shell');
  else {
    const ratios = [0, 1, 2].map((c) => Math.hypot(...shellCols[c]!) / Math.hypot(...shipCols[c]!));
    out.put(
      'reentry.shell-scale-error',
      Math.max(...ratios.map((r) => Math.abs(r - scale[0]!))),
      'scale',
      'Measured',
      `max |shell axis length / ship axis length - ${scale[0]}| over the drawn meshes' world matrices (ratios ${ratios.map((r) => r.toFixed(6)).join(', ')})`,
    );
  }
  const shares = f['drawn.shell.shares-ship-vertices'];
  if (shares === undefined) out.missing('reentry.shell-shares-ship-vertices', 'the composite drew no ship or no shell');
  else
    out.put(
      'reentry.shell-shares-ship-vertices',
      shares,
      'flag',
      'Measured',
      "the drawn shell's position buffer equals the drawn ship's element by element (1) or not (0)",
    );
}

/** Wake origin at the hull's support point; the wake frame orthonormal from fall and projected up. */
function frameMetrics(out: MetricSet, f: Facts, fall: V3): void {
  const radii = (['x', 'y', 'z'] as const).map((a) => ((f[`drawn.ship.max-${a}`] ?? NaN) - (f[`drawn.ship.min-${a}`] ?? NaN)) / 2) as V3;
  const originAt = [12, 13, 14].map((k) => f[`drawn.core.matrix-${k}`]);
  if (radii.some((r) => !(r > 0)) || originAt.some((v) => v === undefined)) {
    for (const k of ['reentry.support-shortfall', 'reentry.support-off-hull']) out.missing(k, 'the composite drew no ship or no core wake');
  } else {
    const o = originAt as V3;
    const h = ellipsoidSupport(radii, fall);
    const along = o[0] * fall[0] + o[1] * fall[1] + o[2] * fall[2];
    out.put(
      'reentry.support-shortfall',
      1 - along / h,
      'relative',
      'Measured',
      `1 - (drawn core origin . fall) / h(fall), h = |diag(radii) fall| = ${h.toFixed(5)} of the drawn hull (half extents ${radii.map((r) => r.toFixed(4)).join(', ')}; the hull is an ellipsoid); origin (${o.map((v) => v.toFixed(4)).join(', ')})`,
    );
    out.put(
      'reentry.support-off-hull',
      Math.abs(o.reduce((s, v, i) => s + (v / radii[i]!) ** 2, 0) - 1),
      'level',
      'Measured',
      '|sum((origin_i / radius_i)^2) - 1|: zero when the wake origin is a point of the drawn hull',
    );
  }
  const cols = [0, 1, 2].map((c) => column(f, 'core', c));
  if (cols.some((c) => !c)) {
    out.missing('reentry.wake-frame-error', 'the composite drew no core wake');
    return;
  }
  const want = wakeFrame(fall);
  const axes = [want.right, want.up, want.forward];
  const err = Math.max(...cols.flatMap((c, k) => c!.map((v, r) => Math.abs(v - axes[k]![r]!))));
  out.put(
    'reentry.wake-frame-error',
    err,
    'unit vector',
    'Measured',
    `max |drawn core basis - (right, up, forward)| with forward = fall (${fall.map((v) => v.toFixed(3)).join(', ')}), up = local up projected off it (local right when nearly parallel), right = up x forward`,
  );
}

/** The GPU pipeline state of every render object the shell and the wakes were drawn with. */
function passMetrics(out: MetricSet, f: Facts): void {
  const additive: PipelineRule[] = [
    ['blend-additive', is(1)],
    ['depth-write', is(0)],
  ];
  const violations = (layer: string, rules: PipelineRule[]) =>
    pipelineViolations(f, `drawn.${layer}`, f[`drawn.layers.${layer}`] ?? 0, rules)?.map((v) => `${layer} ${v}`);
  const shell = violations('shell', [...additive, ['depth-test', is(1)], ['depth-bias', (v) => v < 0]]);
  if (!shell) out.missing('reentry.shell-pass-violations', 'no pipeline descriptor was recorded for the drawn shell');
  else {
    // Double sided: front and back faces drawn, in one pass or in three's two.
    const faces = (side: string) =>
      Array.from({ length: f['drawn.layers.shell'] ?? 0 }, (_, k) => f[`drawn.shell.pass-${k}.draws-${side}-faces`]).includes(1);
    if (!(faces('front') && faces('back'))) shell.push('shell not double sided');
    out.put(
      'reentry.shell-pass-violations',
      shell.length,
      'violations',
      'Measured',
      `pipeline descriptors of the ${f['drawn.layers.shell']} render objects of the shell against additive blend, no depth write, depth test on, negative depth bias, and front and back faces drawn${shell.length ? `: ${shell.join(', ')}` : ''}`,
    );
  }
  const wakes = WAKE_LAYERS.map((l) => violations(l, [...additive, ['depth-test', is(0)]]));
  if (wakes.some((w) => !w)) out.missing('reentry.wake-pass-violations', 'no pipeline descriptor was recorded for a drawn wake layer');
  else {
    const all = wakes.flat() as string[];
    out.put(
      'reentry.wake-pass-violations',
      all.length,
      'violations',
      'Measured',
      `pipeline descriptors of every render object of ${WAKE_LAYERS.join(', ')} against additive blend, no depth write, depth test off${all.length ? `: ${all.join(', ')}` : ''}`,
    );
  }
}

/** The drawn tubes' tessellation and sampled vertices against the seed's profile formulas and dimensions. */
function wakeGeometryMetrics(inputs: MetricInputs, out: MetricSet, f: Facts): void {
  const profile = seedValues(inputs, 'wake-profile', 3);
  const core = seedValues(inputs, 'wake-core', 3);
  const haze = seedValues(inputs, 'wake-haze', 4);
  const lobes = seedValues(inputs, 'wake-lobes', 4);
  const problem = [profile, core, haze, lobes].find((v) => typeof v === 'string');
  if (problem !== undefined) {
    for (const k of ['reentry.tessellation-mismatches', 'reentry.wake-profile-error']) out.missing(k, problem as string);
    return;
  }
  const [pl, pr, tl] = profile as number[];
  const [cR, cL, expansion] = core as number[];
  const [hR, hL, hRadius, hTrail] = haze as number[];
  const [lR, lL, lProfile, lTrail] = lobes as number[];
  const shipLength = (f['drawn.ship.max-x'] ?? NaN) - (f['drawn.ship.min-x'] ?? NaN);
  const spec: Record<WakeLayer, { R: number; L: number; length: number; radius: number; trail: number }> = {
    core: { R: cR!, L: cL!, length: pl!, radius: pr!, trail: tl! },
    haze: { R: hR!, L: hL!, length: pl!, radius: pr! * hRadius!, trail: tl! * hTrail! },
    'lobe-left': { R: lR!, L: lL!, length: pl! * lProfile!, radius: pr! * lProfile!, trail: tl! * lTrail! },
    'lobe-right': { R: lR!, L: lL!, length: pl! * lProfile!, radius: pr! * lProfile!, trail: tl! * lTrail! },
  };
  const drawnLayers = WAKE_LAYERS.filter((l) => f[`drawn.${l}.index-count`] !== undefined);
  if (drawnLayers.length < WAKE_LAYERS.length || !(shipLength > 0)) {
    for (const k of ['reentry.tessellation-mismatches', 'reentry.wake-profile-error'])
      out.missing(k, `the composite drew ${drawnLayers.length} of the ${WAKE_LAYERS.length} wake layers (or no ship)`);
    return;
  }
  const mismatches = drawnLayers.filter(
    (l) => f[`drawn.${l}.index-count`] !== 6 * spec[l].R * spec[l].L || f[`drawn.${l}.vertex-count`] !== (spec[l].R + 1) * (spec[l].L + 1),
  );
  out.put(
    'reentry.tessellation-mismatches',
    mismatches.length,
    'layers',
    'Measured',
    `wake layers whose drawn index count differs from 6 R L or vertex count from (R + 1)(L + 1), seed R x L: core ${cR} x ${cL}, haze ${hR} x ${hL}, lobes ${lR} x ${lL}${mismatches.length ? `: ${mismatches.join(', ')}` : ''}`,
  );

  let worst = 0;
  let n = 0;
  for (const l of drawnLayers) {
    const s = spec[l];
    const w = {
      profileLength: s.length * shipLength,
      profileRadius: s.radius * shipLength,
      trailLength: s.trail * shipLength,
      expansion: expansion!,
    };
    for (const [i, j] of sampledVertices(s.R, s.L)) {
      const drawn = (['x', 'y', 'z'] as const).map((a) => f[`drawn.${l}.vertex-${i}-${j}-${a}`]);
      if (drawn.some((v) => v === undefined)) {
        out.missing('reentry.wake-profile-error', `the drawn ${l} has no vertex (${i}, ${j}) of the seed's ${s.R} x ${s.L} tessellation`);
        return;
      }
      const want = wakeVertex(w, i, j, s.R, s.L);
      worst = Math.max(worst, Math.hypot(drawn[0]! - want[0], drawn[1]! - want[1], drawn[2]! - want[2]) / w.profileRadius);
      n++;
    }
  }
  out.put(
    'reentry.wake-profile-error',
    worst,
    'profile radii',
    'Measured',
    `max |drawn vertex - seed capsule profile| / profile radius over ${n} sampled vertices of ${drawnLayers.length} wake buffers (ship length ${shipLength.toFixed(4)} from the drawn hull)`,
  );
}

/** The shell's facing mask and noise bands from its own world position and normal readbacks. */
function shellMetrics(inputs: MetricInputs, out: MetricSet, fall: V3, time: number, externalFlow: number): void {
  const geometry = primaryView(inputs, 'shell-geometry');
  const normal = primaryView(inputs, 'shell-normal');
  const masks = primaryView(inputs, 'shell-masks');
  const edges = seedValues(inputs, 'facing-mask', 2);
  const noise = seedValues(inputs, 'shell-noise', 7);
  if (!geometry || !normal || !masks) {
    for (const k of ['reentry.facing-mask-error', 'reentry.noise-error']) out.missing(k, 'shell geometry, normal or mask readback missing');
  } else {
    const pixels = Array.from({ length: masks.width * masks.height }, (_, i) => i).filter(
      (i) => covered(masks, i) && covered(geometry, i) && covered(normal, i),
    );
    if (typeof edges === 'string') out.missing('reentry.facing-mask-error', edges);
    else if (!pixels.length) out.missing('reentry.facing-mask-error', 'the shell covered no pixel');
    else {
      const err =
        pixels.reduce((s, i) => s + Math.abs(masks.data[i * 4]! - facingMask(px(normal, i), fall, edges[0]!, edges[1]!)), 0) /
        pixels.length;
      out.put(
        'reentry.facing-mask-error',
        err,
        'mask',
        'Measured',
        `mean |facing mask - smoothstep(${edges[0]}, ${edges[1]}, saturate(N . -fall))| over ${pixels.length} shell pixels, N from the shell's world-normal readback, ${inputs.adapter}`,
      );
    }
    if (typeof noise === 'string') out.missing('reentry.noise-error', noise);
    else if (!pixels.length) out.missing('reentry.noise-error', 'the shell covered no pixel');
    else {
      const [coarseFrequency, fineFrequency, coarseMix, fineMix, filamentExponent, timeSpeed, flowSpeed] = noise as [
        number,
        number,
        number,
        number,
        number,
        number,
        number,
      ];
      const c = { coarseFrequency, fineFrequency, coarseMix, fineMix, filamentExponent, timeSpeed, flowSpeed };
      let worst = 0;
      for (const i of pixels) {
        const want = shellNoise(px(geometry, i), fall, time, externalFlow, c);
        worst = Math.max(
          worst,
          Math.abs(masks.data[i * 4 + 1]! - want.coarse),
          Math.abs(masks.data[i * 4 + 2]! - want.fine),
          Math.abs(masks.data[i * 4 + 3]! - want.noise),
        );
      }
      out.put(
        'reentry.noise-error',
        worst,
        'band',
        'Measured',
        `max |coarse, fine, mixed noise readback - seed bands (frequencies ${coarseFrequency} / ${fineFrequency}, mix ${coarseMix} / ${fineMix}, filament exponent ${filamentExponent}, flow time * ${timeSpeed} + external * ${flowSpeed})| over ${pixels.length} shell pixels at their read-back world positions, ${inputs.adapter}`,
      );
    }
  }

  const terms = (['core', 'envelope', 'sheath', 'shock'] as const).map((t) => [t, primaryView(inputs, `shell-${t}`)] as const);
  if (terms.some(([, v]) => !v)) {
    out.missing('reentry.colour-hierarchy-violations', 'a shell colour-term readback is missing');
    return;
  }
  const mean = Object.fromEntries(
    terms.map(([t, v]) => {
      const sum: V3 = [0, 0, 0];
      for (let i = 0; i < v!.width * v!.height; i++) if (covered(v!, i)) for (let c = 0; c < 3; c++) sum[c] = sum[c]! + v!.data[i * 4 + c]!;
      return [t, sum];
    }),
  ) as Record<'core' | 'envelope' | 'sheath' | 'shock', V3>;
  const bad = hierarchyViolations(mean);
  out.put(
    'reentry.colour-hierarchy-violations',
    bad.length,
    'terms',
    'Measured',
    `shell terms whose summed emission breaks the seed's hierarchy (core orange -> near white R >= G >= B; envelope magenta -> violet G weakest; sheath violet -> cyan B strongest; shock white -> blue B >= G >= R)${bad.length ? `: ${bad.join(', ')}` : ''}, ${inputs.adapter}`,
  );
}

/** Haze and lobe opacity: the emission each adds with its opacity over the same shading without it. */
function opacityMetrics(inputs: MetricInputs, out: MetricSet): void {
  for (const [key, view] of [
    ['reentry.haze-opacity', 'haze'],
    ['reentry.lobe-opacity', 'lobes'],
  ] as const) {
    const built = primaryView(inputs, view);
    const unit = primaryView(inputs, `${view}-unit`);
    if (!built || !unit) {
      out.missing(key, `${view} readbacks missing`);
      continue;
    }
    const sum = (t: DecodedTarget) => lumaOf(t).reduce((s, v) => s + v, 0);
    const whole = sum(unit);
    if (!(whole > 0)) out.missing(key, `the ${view} drew no emission`);
    else
      out.put(
        key,
        sum(built) / whole,
        'ratio',
        'Measured',
        `summed luminance of the ${view} as built / the same layer at opacity 1 (${whole.toPrecision(4)}), additive over black, ${inputs.adapter}`,
      );
  }
}

/** Depth test off: pixels where an unrelated occluder is nearer than the wake and the wake still adds light. */
function occluderMetrics(inputs: MetricInputs, out: MetricSet): void {
  const hdr = primaryView(inputs, 'hdr');
  const bare = primaryView(inputs, 'no-wake');
  const occ = primaryView(inputs, 'occluder-depth');
  const wake = primaryView(inputs, 'wake-depth');
  if (!hdr || !bare || !occ || !wake) {
    out.missing('reentry.wake-through-occluder-pixels', 'composite, no-wake or depth readbacks missing');
    return;
  }
  const a = lumaOf(hdr);
  const b = lumaOf(bare);
  let through = 0;
  let overlap = 0;
  for (let i = 0; i < occ.width * occ.height; i++) {
    if (!covered(occ, i) || !covered(wake, i) || occ.data[i * 4]! >= wake.data[i * 4]!) continue;
    overlap++;
    if (a[i]! - b[i]! > 1e-3) through++;
  }
  out.put(
    'reentry.wake-through-occluder-pixels',
    through,
    'pixels',
    'Measured',
    `pixels where the unrelated occluder's view depth is nearer than the wake's (${overlap}) and the composite still gains luminance > 1e-3 over the composite without wakes, ${inputs.adapter}`,
  );
}
