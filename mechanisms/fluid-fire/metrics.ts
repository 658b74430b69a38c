import { type MetricInputs, type MetricSet, primaryFacts, primaryView } from '../shared/metric-set.js';
import { dispatchMetrics } from './dispatch-metrics.js';
import { FLUID_FIRE_FACTS } from './facts.js';
import {
  boxSdf,
  divergenceResidual,
  ellipsoidSdf,
  fluidTextures,
  gridDims,
  newestPressure,
  textureBytes3d,
  type Vec3,
  voxelCentre,
} from './grid.js';
import { compositionMetrics, probeMetrics } from './probe-metrics.js';
import { presetOf, relativeError, stepReferenceMetrics, unatlas, zeroAgeMetrics } from './reference-metrics.js';
import { reportMetrics } from './report-metrics.js';
import { project } from './step-reference.js';

/** The fluid contract: texture ledger, projection, stale pressure, solids, collider crossing, containment, advection. */
export function fluidFireMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'fluid-fire') return;
  const f = primaryFacts(inputs);
  const physics = gridDims(g.worldSize, g.physicsVoxels);
  const render = gridDims(g.worldSize, g.renderVoxels);
  const ledger = fluidTextures(physics, render, g.curlSize);
  out.put(
    'derived.fluid.physics-voxels',
    physics[0] * physics[1] * physics[2],
    'voxels',
    'Derived',
    `physics grid ${physics.join(' x ')} from world ${g.worldSize.join(' x ')} m, longest axis ${g.physicsVoxels}`,
  );
  out.put(
    'derived.fluid.render-voxels',
    render[0] * render[1] * render[2],
    'voxels',
    'Derived',
    `render grid ${render.join(' x ')}, longest axis ${g.renderVoxels}`,
  );
  out.put(
    'derived.fluid.texture-bytes',
    ledger.reduce((n, t) => n + textureBytes3d(t), 0),
    'bytes',
    'Derived',
    `the seed's 11 3D textures, bytes per texel (rgba16float 8, r32float 4) x their grid`,
  );
  const built = ledger.map((t) => f[`built.fluid.texture.${t.name}.bytes`]);
  if (built.some((b) => b === undefined) || f[FLUID_FIRE_FACTS.fluidTextures] === undefined)
    out.missing('fluid.texture-ledger-mismatches', 'the page did not report its textures');
  else {
    const wrong =
      ledger.filter((t, i) => built[i] !== textureBytes3d(t)).length + Math.abs(f[FLUID_FIRE_FACTS.fluidTextures]! - ledger.length);
    out.put(
      'fluid.texture-ledger-mismatches',
      wrong,
      'textures',
      'Measured',
      `allocated 3D textures (${f[FLUID_FIRE_FACTS.fluidTextures]}) whose bytes from their own size, format and type differ from the Derived ledger, or missing/extra ones`,
    );
  }

  const view = (n: string, dims: Vec3) => {
    const t = primaryView(inputs, n);
    return t ? { data: unatlas(t, dims), channels: t.channels } : null;
  };
  const sdf = view('sdf', physics);
  const vb = view('velocity-b', physics);
  const va = view('velocity-a', physics);
  const keys = ['fluid.divergence-before-rms', 'fluid.divergence-after-rms', 'fluid.projection-residual-ratio', 'fluid.solid-velocity-max'];
  if (!sdf || !vb || !va) keys.forEach((k) => out.missing(k, 'sdf or velocity atlas readback missing'));
  else {
    const before = divergenceResidual(vb.data, sdf.data, physics);
    const after = divergenceResidual(va.data, sdf.data, physics);
    const src = `over ${after.voxels} open physics voxels after ${g.steps} steps, recomputed here from the read-back field (seed discretisation), ${inputs.adapter}`;
    out.put(keys[0]!, before.rms, 'velocity / voxel', 'Measured', `RMS divergence of velocity B (before projection) ${src}`);
    out.put(
      keys[1]!,
      after.rms,
      'velocity / voxel',
      'Measured',
      `RMS divergence of velocity A (after ${g.jacobiIterations} Jacobi iterations and projection) ${src}`,
    );
    out.put(keys[2]!, before.rms > 0 ? after.rms / before.rms : NaN, 'ratio', 'Measured', `after / before RMS divergence ${src}`);
    let worst = 0;
    let inside = 0;
    for (let v = 0; v < physics[0] * physics[1] * physics[2]; v++) {
      if (sdf.data[v * 4 + 3]! >= 0) continue;
      inside++;
      worst = Math.max(worst, Math.hypot(va.data[v * 4]!, va.data[v * 4 + 1]!, va.data[v * 4 + 2]!));
    }
    if (inside === 0 && g.collider !== 'none') out.missing(keys[3]!, 'the collider covers no physics voxel centre');
    else if (inside > 0)
      out.put(
        keys[3]!,
        worst,
        'm/s',
        'Measured',
        `max |velocity A| over the ${inside} voxels whose baked SDF is negative, ${inputs.adapter}`,
      );
  }

  const pa = view('pressure-a', physics);
  const pb = view('pressure-b', physics);
  const divergence = view('divergence', physics);
  if (!pa || !pb || !divergence || !sdf) out.missing('fluid.stale-pressure', 'pressure, divergence or sdf atlases missing');
  else {
    // Which pressure is newest is read from the fields (one Jacobi iteration of the older gives the
    // newer), not from the iteration count; the projection reads pressure A, as the seed's does.
    const scalar = (f: { data: Float32Array }) => Float64Array.from({ length: f.data.length / 4 }, (_, v) => f.data[v * 4]!);
    const [a, b] = [scalar(pa), scalar(pb)];
    const n = newestPressure(a, b, scalar(divergence), sdf.data, physics);
    const latest = n.newest === 'pressure-a' ? a : b;
    let stale = 0;
    for (let v = 0; v < a.length; v++) stale = Math.max(stale, Math.abs(a[v]! - latest[v]!));
    out.put(
      'fluid.stale-pressure',
      stale,
      'pressure',
      'Measured',
      `max |pressure A (what the projection reads) - the newest pressure| over the read-back fields; newest ${n.newest}, found from the fields: max |J(B) - A| = ${n.residualA.toPrecision(3)}, max |J(A) - B| = ${n.residualB.toPrecision(3)} (J one Jacobi iteration with the read-back divergence and SDF, float64); ${g.jacobiIterations} iterations asked for, ${inputs.adapter}`,
    );
  }
  occluderMetrics(inputs, out);
  cpuReferenceMetrics(inputs, out, physics, { sdf, vb, va, pa, divergence });
  dyeMetrics(inputs, out, render);
  stepReferenceMetrics(inputs, out);
  zeroAgeMetrics(inputs, out);
  probeMetrics(inputs, out);
  compositionMetrics(inputs, out);
  dispatchMetrics(inputs, out);
  reportMetrics(inputs, out);
}

type Field = { data: Float32Array; channels: number } | null;

/** After one step from a reset, the GPU's divergence, pressure A and velocity A against the CPU projection of its velocity B. */
function cpuReferenceMetrics(
  inputs: MetricInputs,
  out: MetricSet,
  physics: Vec3,
  f: { sdf: Field; vb: Field; va: Field; pa: Field; divergence: Field },
): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'fluid-fire' || g.steps !== 1) return;
  const keys = ['fluid.cpu-divergence-error', 'fluid.cpu-pressure-error', 'fluid.cpu-velocity-error'];
  if (!f.sdf || !f.vb || !f.va || !f.pa || !f.divergence) return keys.forEach((k) => out.missing(k, 'field atlases missing'));
  const preset = presetOf(inputs);
  if (typeof preset === 'string') return keys.forEach((k) => out.missing(k, preset));
  const n = physics[0] * physics[1] * physics[2];
  const ref = project(
    {
      physics,
      render: physics,
      worldSize: g.worldSize,
      preset,
      curl: { data: [], dims: [1, 1, 1] },
      sdf: f.sdf.data,
      sdfVelocity: new Float64Array(n * 4),
      emitterVertices: new Float32Array(),
      tintFactor: 0,
    },
    Float64Array.from(f.vb.data),
    new Float64Array(n),
  );
  const rel = (gpu: Float32Array, cpu: Float64Array, stride: number, channels: number) =>
    relativeError(
      gpu,
      cpu,
      stride,
      Array.from({ length: channels }, (_, c) => c),
    );
  const src = `max |GPU - CPU| / max |CPU| over the ${physics.join(' x ')} physics grid after one step, the CPU running the seed's projection (seedValues: Jacobi count, boundary width, friction) in float64 on the GPU's read-back velocity B and SDF, ${inputs.adapter}`;
  out.put(keys[0]!, rel(f.divergence.data, ref.divergence, 1, 1), 'relative', 'Measured', `divergence: ${src}`);
  out.put(
    keys[1]!,
    rel(f.pa.data, ref.pressureA, 1, 1),
    'relative',
    'Measured',
    `pressure A after ${g.jacobiIterations} Jacobi iterations: ${src}`,
  );
  out.put(keys[2]!, rel(f.va.data, ref.velocityA, 4, 3), 'relative', 'Measured', `projected velocity A (xyz): ${src}`);
}

function dyeMetrics(inputs: MetricInputs, out: MetricSet, render: Vec3): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'fluid-fire') return;
  const t = primaryView(inputs, 'dye');
  if (!t)
    return ['fluid.dye-inside-collider-max', 'fluid.dye-boundary-max', 'fluid.advection-displacement-error'].forEach((k) =>
      out.missing(k, 'dye atlas missing'),
    );
  const dye = unatlas(t, render);
  const [nx, ny, nz] = render;
  let inside = 0;
  let insideVoxels = 0;
  let boundary = 0;
  let mass = 0;
  const centroid = [0, 0, 0];
  for (let k = 0; k < nz; k++) {
    for (let j = 0; j < ny; j++) {
      for (let i = 0; i < nx; i++) {
        const d = dye[(i + nx * (j + ny * k)) * 4]!;
        const p = voxelCentre(i, j, k, render, g.worldSize);
        if (g.collider !== 'none' && (g.collider === 'box' ? boxSdf : ellipsoidSdf)(p, g.colliderCenter, g.colliderHalfExtents) < 0) {
          insideVoxels++;
          inside = Math.max(inside, d);
        }
        if (i === 0 || j === 0 || k === 0 || i === nx - 1 || j === ny - 1 || k === nz - 1) boundary = Math.max(boundary, d);
        mass += d;
        p.forEach((v, a) => (centroid[a]! += v * d));
      }
    }
  }
  if (g.collider !== 'none' && insideVoxels > 0)
    out.put(
      'fluid.dye-inside-collider-max',
      inside,
      'density',
      'Measured',
      `max dye density over the ${insideVoxels} render voxels inside the ${g.collider} collider (analytic SDF < 0), ${inputs.adapter}`,
    );
  out.put(
    'fluid.dye-boundary-max',
    boundary,
    'density',
    'Measured',
    `max dye density on the outermost voxel shell of the ${render.join(' x ')} render grid after ${g.steps} steps, ${inputs.adapter}`,
  );
  // The analytic displacement holds for free flow only.
  if (g.scenario !== 'translation' || g.collider !== 'none') return;
  // Expected: each step's projected velocity is damped once more before the dye moves with it.
  const keep = Math.max(1 - g.stepSeconds * 0.25, 0);
  let travelled = 0;
  for (let s = 1; s <= g.steps; s++) travelled += keep ** s * g.stepSeconds;
  const expected = g.translationVelocity.map((v) => v * travelled);
  const measured = centroid.map((c) => c / mass);
  const axes = [0, 2].filter((a) => expected[a] !== 0);
  const err = Math.max(...axes.map((a) => Math.abs(measured[a]! - expected[a]!) / Math.abs(expected[a]!)));
  out.put('derived.fluid.expected-displacement-x', expected[0]!, 'm', 'Derived', `sum over ${g.steps} steps of vx * (1 - 0.25 dt)^s * dt`);
  out.put(
    'fluid.advection-displacement-error',
    err,
    'relative',
    'Measured',
    `max over the horizontal axes of |dye-centroid displacement - expected| / expected (measured ${measured.map((m) => m.toFixed(4)).join(', ')} m), ${inputs.adapter}`,
  );
}

/** The raymarch ends at scene depth: no emission where the opaque occluder covers, though there is fire behind it. */
function occluderMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'fluid-fire' || !g.occluder) return;
  const keys = ['fluid.emission-behind-occluder-max', 'fluid.fire-behind-occluder-max'];
  const occluded = primaryView(inputs, 'emission-occluded');
  const open = primaryView(inputs, 'emission-unoccluded');
  if (!occluded || !open) return keys.forEach((k) => out.missing(k, 'emission views missing'));
  let hidden = 0;
  let behind = 0;
  let covered = 0;
  for (let i = 0; i < occluded.width * occluded.height; i++) {
    const o = i * occluded.channels;
    if (!(occluded.data[o + 3]! > 0.5)) continue;
    covered++;
    hidden = Math.max(hidden, occluded.data[o]!, occluded.data[o + 1]!, occluded.data[o + 2]!);
    behind = Math.max(behind, open.data[o]!, open.data[o + 1]!, open.data[o + 2]!);
  }
  if (covered === 0) return keys.forEach((k) => out.missing(k, 'the occluder covers no pixel'));
  out.put(
    keys[0]!,
    hidden,
    'linear radiance',
    'Measured',
    `max emission of the depth-tested raymarch over the ${covered} pixels the opaque occluder covers, ${inputs.adapter}`,
  );
  out.put(
    keys[1]!,
    behind,
    'linear radiance',
    'Measured',
    `max emission over the same pixels with the depth test off: the fire the occluder hides, ${inputs.adapter}`,
  );
}
