import { lumaOf, maxAbsDifference } from '../../server/image/bands.js';
import { type MetricInputs, type MetricSet, primaryFacts, primaryView } from '../shared/metric-set.js';
import { sparkContractMetrics } from './contract-metrics.js';
import { debrisShadingMetrics } from './debris-shading-metrics.js';
import { AUDIT_START_OFFSET, DensePool, entityRandom, finalTimeOf, runSchedule } from './effect-pool.js';

/** Metrics of the pooled sparks: capacity, allocation, the dense-swap audit, seeded reruns and the HDR hierarchy. */
export function sparkPoolMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'spark-pool') return;
  const f = primaryFacts(inputs);
  const fact = (k: string) => f[`built.pool.${k}`];
  const src = `the page's pool after ${g.bursts} bursts of ${g.burstSize}`;
  if (fact('mesh-max-count') === undefined || fact('instance-slots') === undefined) {
    for (const k of ['pool.max-drawn-instances', 'pool.dropped', 'pool.geometry-growth', 'pool.texture-growth'])
      out.missing(k, 'the page reported no pool facts');
  } else {
    out.put(
      'pool.max-drawn-instances',
      Math.max(fact('mesh-max-count')!, fact('instance-slots')!),
      'instances',
      'Measured',
      `the larger of the InstancedMesh's count over every burst's drawn frame (${fact('mesh-max-count')}) and the instance slots it allocated (${fact('instance-slots')}), read from the mesh the renderer drew, ${src}`,
    );
    out.put('pool.dropped', fact('dropped')!, 'instances', 'Measured', `spawns refused because the pool was full, ${src}`);
    out.put(
      'pool.geometry-growth',
      fact('geometries-after-last-burst')! - fact('geometries-after-first-burst')!,
      'geometries',
      'Measured',
      `renderer.info.memory.geometries after the last burst minus after the first (a frame rendered after each), ${inputs.adapter}`,
    );
    out.put(
      'pool.texture-growth',
      fact('textures-after-last-burst')! - fact('textures-after-first-burst')!,
      'textures',
      'Measured',
      `renderer.info.memory.textures after the last burst minus after the first, ${inputs.adapter}`,
    );
  }

  // The dense pool the seed describes, replayed here from the manifest seed: what every drawn slot must hold.
  const expected = runSchedule(g, new DensePool(g.capacity, 'dense'), (e) => entityRandom(inputs.manifest.seed, e));
  out.put(
    'derived.pool.expected-live',
    expected.count,
    'instances',
    'Derived',
    `live entities after replaying the burst/lifetime schedule with a dense-swap pool from seed 0x${inputs.manifest.seed.toString(16).padStart(8, '0')}`,
  );
  out.put('derived.pool.expected-dropped', expected.dropped, 'instances', 'Derived', 'spawns past capacity in the same replay');
  const audit = primaryView(inputs, 'audit');
  if (!audit) out.missing('pool.dense-swap-mismatches', 'audit readback missing');
  else {
    let mismatches = 0;
    let drawn = 0;
    for (let s = 0; s < audit.width * audit.height && s < g.capacity; s++) {
      const o = s * audit.channels;
      const isDrawn = audit.data[o + 3]! > 0.5;
      if (isDrawn) drawn++;
      const live = s < expected.count;
      if (isDrawn !== live) mismatches++;
      else if (live) {
        const entity = expected.slotEntity[s]!;
        const ok =
          audit.data[o] === entity &&
          Math.abs(audit.data[o + 1]! - expected.slices.spawnTimeSeconds[s]!) <= 1e-6 &&
          Math.abs(audit.data[o + 2]! - AUDIT_START_OFFSET - expected.slices.startPosition[s * 3]!) <= 1e-5;
        if (!ok) mismatches++;
      }
    }
    out.put(
      'pool.dense-swap-mismatches',
      mismatches,
      'slots',
      'Measured',
      `drawn slots of the float32 audit readback (entity id, spawn time, start x + 8 per slot) that disagree with the dense-swap replay, or live/drawn disagreements; ${drawn} slots drawn, ${inputs.adapter}`,
    );
    out.put(
      'pool.drawn-slots',
      drawn,
      'instances',
      'Measured',
      `slots the instanced draw covered in the audit readback, ${inputs.adapter}`,
    );
  }

  sparkContractMetrics(inputs, out, expected, finalTimeOf(g));
  debrisShadingMetrics(inputs, out);

  const hdr = primaryView(inputs, 'hdr');
  const rerun = primaryView(inputs, 'hdr-rerun');
  if (!hdr || !rerun) out.missing('pool.rerun-max-difference', 'hdr or hdr-rerun readback missing');
  else
    out.put(
      'pool.rerun-max-difference',
      maxAbsDifference(hdr, rerun),
      'linear radiance',
      'Measured',
      `max |hdr - hdr of a second pool built from scratch with the same seed and schedule| over every value, ${inputs.adapter}`,
    );

  const strip = primaryView(inputs, 'hierarchy');
  const ratios = ['pool.hierarchy-spark-over-projectile', 'pool.hierarchy-projectile-over-laser', 'pool.hierarchy-laser-over-surface'];
  if (!strip) ratios.forEach((k) => out.missing(k, 'hierarchy readback missing'));
  else {
    const l = lumaOf(strip);
    const peaks = [0, 0, 0, 0];
    for (let y = 0; y < strip.height; y++) {
      for (let x = 0; x < strip.width; x++) {
        const c = Math.min(3, Math.floor((x * 4) / strip.width));
        const v = l[y * strip.width + x]!;
        if (Number.isFinite(v)) peaks[c] = Math.max(peaks[c]!, v);
      }
    }
    const names = ['spark core', 'projectile', 'laser', 'ordinary lit surface'];
    ratios.forEach((k, i) =>
      out.put(
        k,
        peaks[i + 1]! > 0 ? peaks[i]! / peaks[i + 1]! : NaN,
        'ratio',
        'Measured',
        `peak raw HDR luminance (bloom off) of the ${names[i]} column over the ${names[i + 1]} column (${peaks[i]!.toPrecision(4)} / ${peaks[i + 1]!.toPrecision(4)}), ${inputs.adapter}`,
      ),
    );
  }
}
