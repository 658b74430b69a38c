import { channelOf, lumaOf, maskedMean } from '../../server/image/bands.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { BUILT_FACTS } from '../shared/facts.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView, seedValues } from '../shared/metric-set.js';
import { is, pipelineViolations } from '../shared/pipeline-rules.js';
import {
  ellipsoidFresnel,
  eulerXY,
  GLITCH_AUDIT_OFFSET,
  glitchGate,
  handoverSequenceTimes,
  handoverState,
  perspectiveRay,
} from './derived.js';
import { HOLOGRAM_FACTS } from './facts.js';

const covered = (t: DecodedTarget) => Array.from({ length: t.width * t.height }, (_, i) => t.data[i * t.channels + 3]! > 0.5);
const maxOf = (v: ArrayLike<number>) => {
  let m = -Infinity;
  for (let i = 0; i < v.length; i++) m = Math.max(m, Number.isNaN(v[i]!) ? Infinity : v[i]!);
  return m;
};

export function hologramMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'hologram') return;
  const facts = primaryFacts(inputs);
  handoverMetrics(inputs, out, facts, g.timeSeconds);
  bandMetrics(inputs, out);
  rimMetrics(inputs, out, facts);
  incidenceMetrics(inputs, out);
  passMetrics(inputs, out, facts);
  alphaMetrics(inputs, out);
  sequenceMetrics(inputs, out, facts, g.timeSeconds);
  phaseMetrics(inputs, out, g.timeSeconds);
  orderMetrics(inputs, out);
  glitchMetrics(inputs, out, g.glitchAuditSeconds);
}

/**
 * The band before the footprint keep against pow(fract((worldY - t * speed) * frequency), exponent)
 * with the seed's constants, from the world height of the same fragments of the spinning shape.
 * Pixels where the cycle sits within 1e-3 of a wrap (a 1-ulp step there jumps the band from 1 to
 * 0) are left out; the keep does not matter, the band is read before it.
 */
function phaseMetrics(inputs: MetricInputs, out: MetricSet, t: number): void {
  const key = 'hologram.scanline-phase-error';
  const c = seedValues(inputs, 'scanline-band', 3);
  const v = primaryView(inputs, 'spin-phase');
  if (typeof c === 'string') return out.missing(key, c);
  if (!v) return out.missing(key, 'spin-phase readback missing');
  const [speed, frequency, exponent] = c as [number, number, number];
  let err = 0;
  let n = 0;
  for (let i = 0; i < v.width * v.height; i++) {
    const o = i * v.channels;
    if (v.data[o + 3]! < 0.5) continue;
    const cycle = (v.data[o]! - t * speed) * frequency;
    const f = cycle - Math.floor(cycle);
    if (f < 1e-3 || f > 1 - 1e-3) continue;
    n++;
    err = Math.max(err, Math.abs(v.data[o + 1]! - f ** exponent));
  }
  if (!n) return out.missing(key, 'the spinning shape covered no pixel');
  out.put(
    key,
    err,
    'scanline density',
    'Measured',
    `max |band before the keep - pow(fract((world y - ${t} * ${speed}) * ${frequency}), ${exponent})| (seedValues.scanline-band) over ${n} pixels of the spinning shape (rotated ${(t * 0.5).toFixed(3)} rad about x and y), world y read back from the same fragments in float32, ${inputs.adapter}`,
  );
}

/**
 * Both shells composed additively in one order and in the other: the largest difference relative
 * to the larger of the two values (the half-float target rounds the first shell's sum before the
 * second adds, so the orders may differ by that rounding only).
 */
function orderMetrics(inputs: MetricInputs, out: MetricSet): void {
  const a = primaryView(inputs, 'order-a');
  const b = primaryView(inputs, 'order-b');
  if (!a || !b) return out.missing('hologram.order-difference', 'order-a or order-b readback missing');
  let d = 0;
  for (let i = 0; i < a.data.length; i++) {
    const m = Math.max(Math.abs(a.data[i]!), Math.abs(b.data[i]!));
    // Below the smallest normal half float a relative ulp means nothing.
    if (m >= 2 ** -14) d = Math.max(d, Math.abs(a.data[i]! - b.data[i]!) / m);
  }
  const alone = [0, 1].map((k) => primaryView(inputs, `shape-${k}-alone`));
  let overlap = 0;
  if (alone[0] && alone[1])
    for (let i = 0; i < a.width * a.height; i++) if (alone[0].data[i * 4 + 3]! > 0 && alone[1].data[i * 4 + 3]! > 0) overlap++;
  out.put(
    'hologram.order-difference',
    d,
    'relative',
    'Measured',
    `max |both shells additive in scene order - in reversed order| / the larger value, over every value (the shells overlap on ${overlap} pixels), ${inputs.adapter}`,
  );
}

/** The per-vertex glitch audit against the seed's gate, with the share of vertices held at exactly zero. */
function glitchMetrics(inputs: MetricInputs, out: MetricSet, t: number): void {
  const keys = [
    'hologram.glitch-gate-error',
    'hologram.glitch-zero-fraction',
    'hologram.glitch-displaced-fraction',
    'hologram.glitch-offset-violations',
  ];
  const c = seedValues(inputs, 'glitch-gate', 4);
  const v = primaryView(inputs, 'glitch-audit');
  if (typeof c === 'string') return keys.forEach((k) => out.missing(k, c));
  if (!v) return keys.forEach((k) => out.missing(k, 'glitch-audit readback missing'));
  let err = 0;
  let n = 0;
  let zero = 0;
  let bad = 0;
  for (let i = 0; i < v.width * v.height; i++) {
    const o = i * v.channels;
    if (!(v.data[o]! > 0)) continue;
    n++;
    const [y, gate, dx, dz] = [
      v.data[o]! - GLITCH_AUDIT_OFFSET,
      v.data[o + 1]!,
      v.data[o + 2]! - GLITCH_AUDIT_OFFSET,
      v.data[o + 3]! - GLITCH_AUDIT_OFFSET,
    ];
    err = Math.max(err, Math.abs(gate - glitchGate(t - y, c)));
    if (gate === 0) zero++;
    // The one offset moves X and Z alike, by at most the gate (random in [0, 1)).
    if (Math.abs(dx - dz) > 1e-5 || Math.abs(dx) > gate + 1e-5) bad++;
  }
  if (!n) return keys.forEach((k) => out.missing(k, 'the glitch audit drew no vertex'));
  const src = `over the ${n} vertices of the spinning shape at t = ${t} s (per-vertex glitch audit, float32), ${inputs.adapter}`;
  out.put(
    keys[0]!,
    err,
    'gate',
    'Measured',
    `max |gate read back - smoothstep(${c[2]}, ${c[3]}, (sin(gt) sin(${c[0]} gt) + sin(${c[1]} gt)) / 3)|, gt = t - world y (seedValues.glitch-gate) ${src}`,
  );
  out.put(keys[1]!, zero / n, 'fraction', 'Measured', `share of vertices whose gate reads back exactly 0 ${src}`);
  out.put(keys[2]!, 1 - zero / n, 'fraction', 'Measured', `share of vertices whose gate reads back above 0 (displaced) ${src}`);
  out.put(keys[3]!, bad, 'vertices', 'Measured', `vertices whose X and Z offsets differ or exceed the gate ${src}`);
}

/**
 * Over the handover frames the page's driver drew before its views (dropped frames included): what
 * the renderer allocated between the first and the last, and each drawn shape's world rotation
 * against the seed's spin at that frame's absolute time.
 */
function sequenceMetrics(inputs: MetricInputs, out: MetricSet, facts: Record<string, number>, elapsed: number): void {
  const at = (edge: string, k: string) => facts[`drawn.hologram-sequence.${edge}.${k}`];
  const count = facts[HOLOGRAM_FACTS.hologramShapes];
  if (at('first', 'draws') === undefined || at('last', 'draws') === undefined || count === undefined) {
    for (const k of ['hologram.handover-allocations', 'hologram.spin-error']) out.missing(k, 'the page drew no handover frame sequence');
    return;
  }
  const grown = (k: string) => at('last', k)! - at('first', k)!;
  const newMaterials = facts['drawn.hologram-sequence.new-materials'] ?? 0;
  const newGeometries = facts['drawn.hologram-sequence.new-geometries'] ?? 0;
  out.put(
    'hologram.handover-allocations',
    Math.abs(grown('geometries')) + Math.abs(grown('textures')) + newMaterials + newGeometries,
    'objects',
    'Measured',
    `|renderer.info.memory geometries (${grown('geometries')}) and textures (${grown('textures')}) change| from the first to the last of ${facts['drawn.hologram-sequence.frames']} handover frames across a handover, plus materials (${newMaterials}) and geometries (${newGeometries}) of the last frame's render objects not drawn in the first, ${inputs.adapter}`,
  );
  const spin = seedValues(inputs, 'hologram-spin', 1);
  if (typeof spin === 'string') return out.missing('hologram.spin-error', spin);
  const times = handoverSequenceTimes(elapsed);
  let err = 0;
  let read = 0;
  for (const [edge, t] of [
    ['first', times[0]!],
    ['last', times.at(-1)!],
  ] as const) {
    for (let i = 0; i < count; i++) {
      if (at(edge, `shape-${i}.matrix-0`) === undefined) continue;
      read++;
      const angle = facts[`built.shape-${i}-spins`] ? spin[0]! * t : 0;
      const r = eulerXY(angle, angle);
      for (let row = 0; row < 3; row++)
        for (let col = 0; col < 3; col++) err = Math.max(err, Math.abs(at(edge, `shape-${i}.matrix-${col * 4 + row}`)! - r[row]![col]!));
    }
  }
  if (!read) return out.missing('hologram.spin-error', 'no drawn shape matrix was read');
  out.put(
    'hologram.spin-error',
    err,
    'matrix element',
    'Measured',
    `max |world rotation of each drawn shape - Euler(${spin[0]} t, ${spin[0]} t, 0) for the opted-in shapes, identity for the others| at the first and last frame of the handover sequence (t = ${times[0]} and ${times.at(-1)} s, their absolute times), ${read} drawn matrices read from the render objects`,
  );
}

/**
 * alpha = (density * F + F * gain) * smoothstep(edge0, edge1, F) on every pixel of the squashed
 * instance and of the near shell (coverage from their Fresnel and density views), from the density,
 * F and falloff read back with it; and the rim that survives where the scanline band is dark.
 */
function alphaMetrics(inputs: MetricInputs, out: MetricSet): void {
  const pairs = [
    ['rim-terms', 'rim-fresnel'],
    ['near-terms', 'near-density'],
  ] as const;
  const views = pairs.map(([t, c]) => [primaryView(inputs, t), primaryView(inputs, c)] as const);
  const seed = seedValues(inputs, 'hologram-alpha', 3);
  const keys = ['hologram.alpha-formula-error', 'hologram.dark-band-rim-min'];
  if (views.some(([t, c]) => !t || !c))
    return keys.forEach((k) => out.missing(k, 'rim-terms, near-terms or their coverage readbacks missing'));
  if (typeof seed === 'string') return keys.forEach((k) => out.missing(k, seed));
  const [gain, e0, e1] = seed as [number, number, number];
  let worst = 0;
  let n = 0;
  let darkMin = Infinity;
  let dark = 0;
  for (const [terms, cover] of views as [DecodedTarget, DecodedTarget][]) {
    const mask = covered(cover);
    for (let i = 0; i < mask.length; i++) {
      if (!mask[i]) continue;
      const [d, f, falloff, alpha] = [0, 1, 2, 3].map((c) => terms.data[i * terms.channels + c]!) as [number, number, number, number];
      const t = Math.min(Math.max((f - e0) / (e1 - e0), 0), 1);
      worst = Math.max(worst, Math.abs(alpha - (d * f + f * gain) * t * t * (3 - 2 * t)));
      n++;
      // A dark band on the visible rim: the density term gone, only the gain term left.
      if (d < 0.02 && f > 0.05 && falloff > 0.05) {
        dark++;
        darkMin = Math.min(darkMin, alpha / (f * falloff));
      }
    }
  }
  if (!n) out.missing('hologram.alpha-formula-error', 'neither shell covers a pixel');
  else
    out.put(
      'hologram.alpha-formula-error',
      worst,
      'alpha',
      'Measured',
      `max |alpha - (density F + ${gain} F) smoothstep(${e0}, ${e1}, F)| over ${n} pixels of the squashed instance and the near shell, density, F and alpha read back together, ${inputs.adapter}`,
    );
  if (!dark) out.missing('hologram.dark-band-rim-min', 'no rim pixel lies in a dark scanline band');
  else
    out.put(
      'hologram.dark-band-rim-min',
      darkMin,
      'alpha / (F falloff)',
      'Measured',
      `min alpha / (F falloff) over ${dark} rim pixels (F > 0.05) in dark bands (density < 0.02): the rim gain term that keeps the silhouette between bands, ${inputs.adapter}`,
    );
}

/**
 * F = (1 - |N.V|)^2 lies in [0, 1]; on silhouette pixels whose interpolated normal faces away
 * from the eye a signed dot gives (1 + |N.V|)^2 > 1. The largest pre-falloff F over every covered
 * pixel (silhouettes included) of the coarse shell, the squashed instance and the near shell.
 */
function incidenceMetrics(inputs: MetricInputs, out: MetricSet): void {
  const key = 'hologram.rim-fresnel-max';
  const views = (
    [
      ['coarse-fresnel', 'coarse-fresnel', 0],
      ['rim-fresnel', 'rim-fresnel', 0],
      ['near-terms', 'near-density', 1],
    ] as const
  ).map(([v, c, ch]) => [primaryView(inputs, v), primaryView(inputs, c), ch] as const);
  if (views.some(([t, c]) => !t || !c))
    return out.missing(key, 'coarse-fresnel, rim-fresnel, near-terms or their coverage readbacks missing');
  let max = -Infinity;
  let n = 0;
  let above = 0;
  for (const [t, c, ch] of views as [DecodedTarget, DecodedTarget, number][]) {
    const mask = covered(c);
    for (let i = 0; i < mask.length; i++) {
      if (!mask[i]) continue;
      const f = t.data[i * t.channels + ch]!;
      max = Math.max(max, Number.isNaN(f) ? Infinity : f);
      n++;
      if (f > 1) above++;
    }
  }
  if (!n) return out.missing(key, 'neither shell covers a pixel');
  out.put(
    key,
    max,
    'Fresnel',
    'Measured',
    `max pre-falloff F over all ${n} covered pixels (silhouettes included) of the coarse shell (8 x 4 segments), the squashed instance and the near shell; ${above} above 1, ${inputs.adapter}`,
  );
}

/** One shell pass per shape: front faces only, additive, no depth write, from the drawn render objects' pipelines. */
function passMetrics(inputs: MetricInputs, out: MetricSet, facts: Record<string, number>): void {
  const n = facts['drawn.hologram-shell.passes'] ?? 0;
  const bad = pipelineViolations(facts, 'drawn.hologram-shell', n, [
    ['blend-additive', is(1)],
    ['depth-write', is(0)],
    ['draws-front-faces', is(1)],
    ['draws-back-faces', is(0)],
  ]);
  if (!bad) out.missing('hologram.shell-pass-violations', 'no pipeline descriptor was recorded for the handover frame');
  else
    out.put(
      'hologram.shell-pass-violations',
      bad.length,
      'violations',
      'Measured',
      `GPU pipeline descriptors of the ${n} render objects of the handover frame against front faces only, additive blend, no depth write${bad.length ? `: ${bad.join(', ')}` : ''}, ${inputs.adapter}`,
    );
}

/** Complementary discards: no doubled brightness, and one sweep line shared by both shapes. */
function handoverMetrics(inputs: MetricInputs, out: MetricSet, facts: Record<string, number>, elapsed: number): void {
  const count = facts[HOLOGRAM_FACTS.hologramShapes];
  const minY = facts[HOLOGRAM_FACTS.sweepMinY];
  const maxY = facts[HOLOGRAM_FACTS.sweepMaxY];
  if (count === undefined || minY === undefined || maxY === undefined) {
    for (const k of ['derived.hologram-progress', 'hologram.handover-brightness-ratio', 'hologram.sweep-line-step'])
      out.missing(k, 'the page did not report its shape set and shared sweep range');
    return;
  }
  const state = handoverState(elapsed, count);
  out.put(
    'derived.hologram-progress',
    state.progress,
    'normalised height',
    'Derived',
    `min((elapsed - floor(elapsed * 0.25) / 0.25) / 1.5, 1) at elapsed ${elapsed} s: cycle ${state.cycle}, current ${state.current}, next ${state.next} of ${count} shapes`,
  );

  const hdr = primaryView(inputs, 'hdr');
  const alone = Array.from({ length: count }, (_, i) => primaryView(inputs, `shape-${i}-alone`));
  if (!hdr || alone.some((t) => !t)) out.missing('hologram.handover-brightness-ratio', 'handover or single-shape readbacks missing');
  else {
    const single = Math.max(...alone.map((t) => maxOf(lumaOf(t!))));
    const mid = maxOf(lumaOf(hdr));
    if (!(single > 0)) out.missing('hologram.handover-brightness-ratio', 'no single shape rendered any brightness');
    else
      out.put(
        'hologram.handover-brightness-ratio',
        mid / single,
        'ratio',
        'Measured',
        `max additive HDR luminance mid-handover (${mid.toPrecision(4)}, progress ${state.progress.toFixed(3)}) / max luminance of any shape rendered alone without discards (${single.toPrecision(4)}), ${inputs.adapter}`,
      );
  }

  const cur = primaryView(inputs, 'height-current');
  const nxt = primaryView(inputs, 'height-next');
  if (!cur || !nxt) {
    out.missing('hologram.sweep-line-step', 'surviving-height readbacks missing');
    return;
  }
  const surviving = (t: DecodedTarget) => {
    const mask = covered(t);
    return Array.from(channelOf(t, 0)).filter((_, i) => mask[i]);
  };
  const lowestCurrent = Math.min(...surviving(cur));
  const highestNext = Math.max(...surviving(nxt));
  if (!Number.isFinite(lowestCurrent) || !Number.isFinite(highestNext)) {
    out.missing('hologram.sweep-line-step', 'current or next shape left no surviving fragment');
    return;
  }
  const range = maxY - minY;
  out.put(
    'hologram.sweep-line-step',
    Math.abs(lowestCurrent - highestNext) / range,
    'normalised height',
    'Measured',
    `|lowest surviving world height of the current shape (${lowestCurrent.toFixed(4)}) - highest of the next (${highestNext.toFixed(4)})| / shared range ${range.toFixed(3)} (union of bounding boxes +- 0.1), from the surviving-height readbacks, ${inputs.adapter}`,
  );
  // Where the line is against where the seed's timing puts it at this absolute time.
  const timing = seedValues(inputs, 'handover-timing', 2);
  if (typeof timing === 'string') return out.missing('hologram.sweep-progress-error', timing);
  const seedState = handoverState(elapsed, count, timing[0]!, timing[1]!);
  const line = ((lowestCurrent + highestNext) / 2 - minY) / range;
  out.put(
    'hologram.sweep-progress-error',
    Math.abs(line - seedState.progress),
    'normalised height',
    'Measured',
    `|normalised height of the measured sweep line (${line.toFixed(4)}, midway between the current shape's lowest and the next shape's highest surviving height) - seed progress ${seedState.progress.toFixed(4)} (cycle floor(${elapsed} * ${timing[0]}) % ${count}, ${timing[1]} s linear ramp)|, ${inputs.adapter}`,
  );
}

/** Footprint-filtered scanlines fade to the band's own mean (0.25 for pow(fract(x), 3)). */
function bandMetrics(inputs: MetricInputs, out: MetricSet): void {
  for (const [key, view, where] of [
    ['hologram.far-band-mean', 'far-density', 'far'],
    ['hologram.near-band-mean', 'near-density', 'near'],
  ] as const) {
    const t = primaryView(inputs, view);
    if (!t) {
      out.missing(key, `${view} readback missing`);
      continue;
    }
    const mask = covered(t);
    const n = mask.filter(Boolean).length;
    const m = maskedMean(channelOf(t, 0), mask);
    const keep = maskedMean(channelOf(t, 1), mask);
    if (!n) out.missing(key, `the ${where} shell covered no pixel`);
    else if (where === 'far') {
      const d = channelOf(t, 0);
      let ss = 0;
      for (let i = 0; i < d.length; i++) if (mask[i]) ss += (d[i]! - m) ** 2;
      out.put(
        'hologram.far-band-std',
        Math.sqrt(ss / n),
        'density',
        'Measured',
        `standard deviation of the scanline density after the footprint keep over the ${n} pixels of the far shell (mean keep ${keep.toFixed(3)}): the moire an unfiltered band leaves, ${inputs.adapter}`,
      );
    }
    if (n)
      out.put(
        key,
        m,
        'density',
        'Measured',
        `mean scanline density after the footprint keep over the ${n} pixels the ${where} shell covers (mean keep ${keep.toFixed(3)}), ${inputs.adapter}`,
      );
  }
}

/** The squashed instance's pre-falloff Fresnel against the analytic ellipsoid traced from the built camera. */
function rimMetrics(inputs: MetricInputs, out: MetricSet, facts: Record<string, number>): void {
  const t = primaryView(inputs, 'rim-fresnel');
  const cam = Array.from({ length: 16 }, (_, i) => facts[`built.camera-matrix-${i}`]);
  const rim = Array.from({ length: 16 }, (_, i) => facts[`built.rim-matrix-${i}`]);
  const fov = facts[BUILT_FACTS.cameraFovRad];
  const aspect = facts[BUILT_FACTS.aspect];
  if (!t || cam.some((v) => v === undefined) || rim.some((v) => v === undefined) || fov === undefined || aspect === undefined) {
    out.missing('hologram.rim-fresnel-error', 'rim-fresnel readback or the built camera / instance matrices missing');
    return;
  }
  const w = t.width;
  const h = t.height;
  const cover = covered(t);
  const analytic = new Float64Array(w * h);
  const hit = new Array<boolean>(w * h);
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      const r = perspectiveRay(cam as number[], fov, aspect, w, h, x, y);
      const f = ellipsoidFresnel(rim as number[], r.origin, r.dir);
      hit[y * w + x] = f.hit;
      analytic[y * w + x] = f.fresnel;
    }
  }
  // Interior pixels: covered in both and with all 8 neighbours covered in both (silhouette tessellation excluded).
  let sum = 0;
  let n = 0;
  for (let y = 1; y < h - 1; y++) {
    for (let x = 1; x < w - 1; x++) {
      let inside = true;
      for (let dy = -1; dy <= 1 && inside; dy++)
        for (let dx = -1; dx <= 1; dx++) if (!cover[(y + dy) * w + x + dx] || !hit[(y + dy) * w + x + dx]) inside = false;
      if (!inside) continue;
      sum += Math.abs(t.data[(y * w + x) * t.channels]! - analytic[y * w + x]!);
      n++;
    }
  }
  if (!n) out.missing('hologram.rim-fresnel-error', 'the squashed instance covers no interior pixel');
  else
    out.put(
      'hologram.rim-fresnel-error',
      sum / n,
      'Fresnel',
      'Measured',
      `mean |F(readback) - F(analytic)| over ${n} interior pixels of the non-uniformly scaled instance, F = (1 - |N.V|)^2 with N from the inverse-transpose of the built instance matrix on the exact ellipsoid, rays from the built camera, ${inputs.adapter}`,
    );
}
