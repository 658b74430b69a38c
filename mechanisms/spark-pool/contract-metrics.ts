import type { DecodedTarget } from '../shared/decoded-target.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView, seedValues } from '../shared/metric-set.js';
import { AUDIT_START_OFFSET, type DensePool } from './effect-pool.js';
import { sparkColourAt, sparkPositionAt, sparkScaleAt } from './spark-formulas.js';

/** The seed's instance attribute names, in its order (procedural-vfx-system, instanced spark contract and debris data). */
const SPARK_ATTRIBUTES = ['startPosition', 'startVelocity', 'acceleration', 'spawnTimeSeconds'] as const;
const DEBRIS_ATTRIBUTES = [...SPARK_ATTRIBUTES, 'isOrange', 'removalTimeSeconds'] as const;

/** Slots drawn in the audit (its alpha marks a drawn slot), at most `capacity`. */
function drawnSlots(audit: DecodedTarget, capacity: number): number[] {
  const slots: number[] = [];
  for (let s = 0; s < audit.width * audit.height && s < capacity; s++) if (audit.data[s * audit.channels + 3]! > 0.5) slots.push(s);
  return slots;
}

/**
 * The seed's spark and debris contract measured on the GPU: per-slot state read back from audit
 * views the drawn mesh's own nodes write (position, scale, colour, start velocity; debris material
 * data and dissolve threshold), the sprite footprint, the HDR multipliers of the hierarchy strip
 * and the instanced attributes of the mesh the renderer drew, each against the manifest's seedValues.
 * `expected` is the dense pool replayed from the manifest seed (which entity's attributes every slot holds).
 */
export function sparkContractMetrics(inputs: MetricInputs, out: MetricSet, expected: DensePool, finalTime: number): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'spark-pool') return;
  attributeLayout(inputs, out, g.particles === 'debris' ? DEBRIS_ATTRIBUTES : SPARK_ATTRIBUTES);
  const audit = primaryView(inputs, 'audit');
  const slots = audit ? drawnSlots(audit, g.capacity).filter((s) => s < expected.count) : [];
  if (g.particles === 'debris') return debrisMetrics(inputs, out, expected, slots, finalTime);
  sparkStateMetrics(inputs, out, expected, slots, finalTime);
  spawnVelocityMetrics(inputs, out, slots);
  spriteMetrics(inputs, out);
  multiplierMetrics(inputs, out);
}

function attributeLayout(inputs: MetricInputs, out: MetricSet, names: readonly string[]): void {
  const key = 'pool.attribute-layout-mismatches';
  const sizes = seedValues(
    inputs,
    inputs.manifest.graph.kind === 'spark-pool' && inputs.manifest.graph.particles === 'debris' ? 'debris-attributes' : 'spark-attributes',
    names.length,
  );
  if (typeof sizes === 'string') return out.missing(key, sizes);
  const f = primaryFacts(inputs);
  const slots = f['drawn.pool.instance-matrix-slots'];
  const drawnCount = f['drawn.pool.instanced-attributes'];
  if (slots === undefined || drawnCount === undefined) return out.missing(key, 'the pool mesh was not among the drawn render objects');
  let bad = Math.abs(drawnCount - names.length);
  names.forEach((n, i) => {
    if (f[`drawn.pool.attribute.${n}.item-size`] !== sizes[i] || f[`drawn.pool.attribute.${n}.slots`] !== slots) bad++;
  });
  out.put(
    key,
    bad,
    'attributes',
    'Measured',
    `instanced attributes of the drawn pool mesh (geometry of the render object, ${drawnCount} instanced, ${slots} instance-matrix slots) that are not ${names.map((n, i) => `${n} x${sizes[i]}`).join(', ')} (seedValues) with one slot per instance, plus any extra`,
  );
  out.put(
    'pool.drawn-instance-slots',
    slots,
    'instances',
    'Measured',
    "instanceMatrix slots of the drawn pool mesh, read from the renderer's render object",
  );
}

function sparkStateMetrics(inputs: MetricInputs, out: MetricSet, expected: DensePool, slots: number[], t: number): void {
  const keys = ['pool.trajectory-error', 'pool.scale-error', 'pool.colour-error', 'pool.age-error'];
  const contract = seedValues(inputs, 'spark-contract', 3);
  const colour = seedValues(inputs, 'spark-colour', 4);
  const state = primaryView(inputs, 'audit-state');
  const scale = primaryView(inputs, 'audit-scale');
  const material = primaryView(inputs, 'audit-material');
  if (typeof contract === 'string' || typeof colour === 'string')
    return keys.forEach((k) => out.missing(k, String(typeof contract === 'string' ? contract : colour)));
  if (!state || !scale || !material)
    return keys.forEach((k) => out.missing(k, 'audit-state, audit-scale or audit-material readback missing'));
  if (!slots.length) return keys.forEach((k) => out.missing(k, 'no live slot was drawn in the audit'));
  const g = inputs.manifest.graph;
  const end = g.kind === 'spark-pool' ? g.sparkEndColour : [0, 0, 0];
  const [life, decay, maxScale] = contract as [number, number, number];
  let dp = 0;
  let ds = 0;
  let dc = 0;
  let da = 0;
  for (const s of slots) {
    const a = {
      start: [0, 1, 2].map((c) => expected.slices.startPosition[s * 3 + c]!),
      velocity: [0, 1, 2].map((c) => expected.slices.startVelocity[s * 3 + c]!),
      acceleration: [0, 1, 2].map((c) => expected.slices.acceleration[s * 3 + c]!),
      age: t - expected.slices.spawnTimeSeconds[s]!,
    };
    const o = s * state.channels;
    const p = sparkPositionAt(a, decay);
    for (let c = 0; c < 3; c++) dp = Math.max(dp, Math.abs(state.data[o + c]! - AUDIT_START_OFFSET - p[c]!));
    ds = Math.max(ds, Math.abs(scale.data[s * scale.channels]! - sparkScaleAt(a.age, life, maxScale)));
    da = Math.max(da, Math.abs(scale.data[s * scale.channels + 1]! - a.age));
    const rgb = sparkColourAt(a.age, life, colour.slice(0, 3), colour[3]!, end);
    for (let c = 0; c < 3; c++) dc = Math.max(dc, Math.abs(material.data[s * material.channels + c]! - rgb[c]!));
  }
  const src = `over the ${slots.length} drawn live slots at t = ${t} s, each slot's attributes from the dense pool replayed from the manifest seed, ${inputs.adapter}`;
  out.put(
    keys[0]!,
    dp,
    'm',
    'Measured',
    `max |position read back from the audit the mesh's position nodes write - start + v0 (1 - e^(-${decay} age)) / ${decay} * age + a age^2| (seedValues.spark-contract decay; the integrated decayed velocity times age again and a t^2, as the seed states) ${src}`,
  );
  out.put(
    keys[1]!,
    ds,
    'scale',
    'Measured',
    `max |scale read back - max((${life} - age) * ${maxScale} / ${life}, 0)| (seedValues.spark-contract) ${src}`,
  );
  out.put(keys[3]!, da, 's', 'Measured', `max |age read back (the spark age view) - (t - spawnTimeSeconds)| ${src}`);
  out.put(
    keys[2]!,
    dc,
    'linear radiance',
    'Measured',
    `max per channel |HDR colour read back - mix((${colour.slice(0, 3).join(', ')}) * ${colour[3]}, this graph's dark red (${end.join(', ')}), clamp(age / ${life}, 0, 1))| (seedValues.spark-colour) ${src}`,
  );
}

function spawnVelocityMetrics(inputs: MetricInputs, out: MetricSet, slots: number[]): void {
  const keys = ['pool.spawn-speed-xz-max', 'pool.spawn-speed-xz-span'];
  const v = primaryView(inputs, 'audit-velocity');
  if (!v || !slots.length) return keys.forEach((k) => out.missing(k, 'audit-velocity readback missing or no live slot drawn'));
  let max = 0;
  const lo = [Infinity, Infinity];
  const hi = [-Infinity, -Infinity];
  for (const s of slots) {
    [0, 2].forEach((c, i) => {
      const x = v.data[s * v.channels + c]! - AUDIT_START_OFFSET;
      max = Math.max(max, Math.abs(x));
      lo[i] = Math.min(lo[i]!, x);
      hi[i] = Math.max(hi[i]!, x);
    });
  }
  const src = `start velocities read back from the drawn instances' startVelocity attribute over ${slots.length} live slots, ${inputs.adapter}`;
  out.put(keys[0]!, max, 'm/s', 'Measured', `max |v.x|, |v.z| of the ${src}`);
  out.put(
    keys[1]!,
    Math.min(hi[0]! - lo[0]!, hi[1]! - lo[1]!) / 2,
    'm/s',
    'Measured',
    `half the smaller of the x and z ranges (max - min) of the ${src}`,
  );
}

function spriteMetrics(inputs: MetricInputs, out: MetricSet): void {
  const key = 'pool.sprite-radius';
  const t = primaryView(inputs, 'sprite-footprint');
  if (!t) return out.missing(key, 'sprite-footprint readback missing');
  let n = 0;
  for (let i = 0; i < t.width * t.height; i++) if (t.data[i * t.channels + 3]! > 0.5) n++;
  out.put(
    key,
    Math.sqrt(n / (Math.PI * t.width * t.height)),
    'quad widths',
    'Measured',
    `area-equivalent radius sqrt(covered / pi) of one spark sprite quad filling a ${t.width} x ${t.height} view (${n} pixels covered), in quad widths, ${inputs.adapter}`,
  );
}

/** Peak red of each emitter column of the hierarchy strip (base colour red 1) over the seed's multiplier. */
function multiplierMetrics(inputs: MetricInputs, out: MetricSet): void {
  const key = 'pool.hdr-multiplier-error';
  const k = seedValues(inputs, 'hdr-multipliers', 3);
  const strip = primaryView(inputs, 'hierarchy');
  if (typeof k === 'string') return out.missing(key, k);
  if (!strip) return out.missing(key, 'hierarchy readback missing');
  const peaks = [0, 0, 0];
  for (let y = 0; y < strip.height; y++) {
    for (let x = 0; x < strip.width; x++) {
      const c = Math.floor((x * 4) / strip.width);
      if (c < 3) peaks[c] = Math.max(peaks[c]!, strip.data[(y * strip.width + x) * strip.channels]!);
    }
  }
  out.put(
    key,
    Math.max(...peaks.map((p, i) => Math.abs(p / k[i]! - 1))),
    'relative',
    'Measured',
    `max over spark core, projectile and laser columns of |peak raw HDR red (base colour red 1, bloom off; ${peaks.map((p) => p.toPrecision(5)).join(', ')}) / seed multiplier (${k.join(', ')}) - 1|, ${inputs.adapter}`,
  );
}

function debrisMetrics(inputs: MetricInputs, out: MetricSet, expected: DensePool, slots: number[], t: number): void {
  const keys = ['pool.debris-material-mismatches', 'pool.debris-lifetime-min', 'pool.debris-lifetime-max', 'pool.dissolve-threshold-error'];
  const radius = primaryFacts(inputs)['drawn.pool.geometry-radius'];
  if (radius === undefined) out.missing('pool.debris-radius', 'the pool mesh was not among the drawn render objects');
  else
    out.put(
      'pool.debris-radius',
      radius,
      'm',
      'Measured',
      'largest vertex distance from the origin of the drawn pool mesh geometry (the debris sphere)',
    );
  const m = primaryView(inputs, 'audit-material');
  const audit = primaryView(inputs, 'audit');
  if (!m || !audit || !slots.length)
    return keys.forEach((k) => out.missing(k, 'audit or audit-material readback missing, or no live slot drawn'));
  let bad = 0;
  let lo = Infinity;
  let hi = -Infinity;
  let dt = 0;
  for (const s of slots) {
    const o = s * m.channels;
    const [orange, removal, threshold] = [m.data[o]!, m.data[o + 1]!, m.data[o + 2]!];
    if ((orange !== 0 && orange !== 1) || orange !== expected.slices.isOrange[s] || removal !== expected.slices.removalTimeSeconds[s])
      bad++;
    const spawn = audit.data[s * audit.channels + 1]!;
    lo = Math.min(lo, removal - spawn);
    hi = Math.max(hi, removal - spawn);
    // The fraction of its life a piece has used: 1 - remaining / life.
    dt = Math.max(dt, Math.abs(threshold - (1 - (removal - t) / (removal - spawn))));
  }
  const src = `over ${slots.length} drawn live slots, ${inputs.adapter}`;
  out.put(
    keys[0]!,
    bad,
    'slots',
    'Measured',
    `slots whose read-back isOrange is not 0/1 or not its entity's, or whose removalTimeSeconds is not its entity's (dense pool replayed from the manifest seed), ${src}`,
  );
  out.put(keys[1]!, lo, 's', 'Measured', `min of read-back removalTimeSeconds - spawnTimeSeconds ${src}`);
  out.put(keys[2]!, hi, 's', 'Measured', `max of read-back removalTimeSeconds - spawnTimeSeconds ${src}`);
  out.put(
    keys[3]!,
    dt,
    'life fraction',
    'Measured',
    `max |dissolve threshold read back - (1 - remaining / life)| at t = ${t} s, remaining = removal - t, from the read-back removal and spawn times, ${src}`,
  );
}
