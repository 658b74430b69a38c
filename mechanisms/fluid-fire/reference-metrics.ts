import { IcosahedronGeometry } from 'three';
import { floatToHalf, halfToFloat } from '../../server/image/half-float.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { type MetricInputs, type MetricSet, primaryView, seedValues } from '../shared/metric-set.js';
import { curlField } from './curl-reference.js';
import { atlasLayout, boxSdf, ellipsoidSdf, FORCES_DYE, forcesRegion, gridDims, type Vec3, voxelCentre } from './grid.js';
import { type FirePreset, runSteps, type StepInputs } from './step-reference.js';

/** A 3D field back from its slice atlas (tile t = slice z), channels kept. */
export function unatlas(t: DecodedTarget, dims: Vec3): Float32Array {
  const [nx, ny, nz] = dims;
  const { tilesX } = atlasLayout(dims);
  const out = new Float32Array(nx * ny * nz * t.channels);
  for (let z = 0; z < nz; z++) {
    const ox = (z % tilesX) * nx;
    const oy = Math.floor(z / tilesX) * ny;
    for (let y = 0; y < ny; y++) {
      for (let x = 0; x < nx; x++) {
        const src = ((oy + y) * t.width + ox + x) * t.channels;
        out.set(t.data.subarray(src, src + t.channels), (x + nx * (y + ny * z)) * t.channels);
      }
    }
  }
  return out;
}

/** The seedValues a preset is read from, with their value counts. */
const PRESET_KEYS = {
  'shader-step': 2,
  'buoyancy-smoke': 2,
  turbulence: 8,
  'damping-fade': 2,
  'vorticity-confinement': 1,
  'dye-decay': 3,
  emission: 5,
  collision: 4,
  'pressure-iterations': 1,
} as const;

/** The seed's preset from the manifest's seedValues (Authored), or why it cannot be assembled. */
export function presetOf(inputs: MetricInputs): FirePreset | string {
  const v: Record<string, number[]> = {};
  for (const [key, count] of Object.entries(PRESET_KEYS)) {
    const values = seedValues(inputs, key, count);
    if (typeof values === 'string') return values;
    v[key] = values;
  }
  const [turb, dye, emit, col] = [v.turbulence!, v['dye-decay']!, v.emission!, v.collision!];
  return {
    // The shader step is the base step times the simulation speed.
    dt: v['shader-step']![0]! * v['shader-step']![1]!,
    buoyancy: v['buoyancy-smoke']![0]!,
    smokeWeight: v['buoyancy-smoke']![1]!,
    frequency: turb[0]!,
    turbulenceDecay: turb[1]!,
    turbulenceStrength: turb[2]!,
    thermalOffset: [turb[3]!, turb[4]!],
    ambientOffset: [turb[5]!, turb[6]!],
    turbulenceScale: turb[7]!,
    damping: v['damping-fade']![0]!,
    boundaryFade: v['damping-fade']![1]!,
    confinement: v['vorticity-confinement']![0]!,
    dissipation: dye[0]!,
    cooling: dye[1]!,
    ageResetDensity: dye[2]!,
    emitDensity: emit[0]!,
    emitDensityDivisor: emit[1]!,
    emitTemperature: emit[2]!,
    emitTemperatureScale: emit[3]!,
    emitMultiplier: emit[4]!,
    margin: col[0]!,
    normalStep: col[1]!,
    boundaryWidth: col[2]!,
    friction: col[3]!,
    jacobiIterations: v['pressure-iterations']![0]!,
  };
}

/** The emitter's vertices as the page uploads them: an icosphere (detail 2) moved to its centre, float32. */
export function emitterVertices(radius: number, centre: Vec3): Float32Array {
  const geometry = new IcosahedronGeometry(radius, 2);
  const out = new Float32Array(geometry.getAttribute('position').array as Float32Array);
  geometry.dispose();
  for (let i = 0; i < out.length; i += 3) for (let a = 0; a < 3; a++) out[i + a]! += centre[a]!;
  return out;
}

/**
 * max |gpu - cpu| / max |cpu| over the chosen channels of an RGBA GPU field and an RGBA (stride 4)
 * or scalar (stride 1) CPU field; with regions, the worst of that ratio taken within each region,
 * so a small term in one region is not hidden by a large one in another (region -1: left out).
 */
export function relativeError(
  gpu: ArrayLike<number>,
  cpu: ArrayLike<number>,
  stride: number,
  channels: number[],
  regionOf: (voxel: number) => number = () => 0,
): number {
  const err = new Map<number, number>();
  const scale = new Map<number, number>();
  for (let v = 0; v < cpu.length / stride; v++) {
    const r = regionOf(v);
    if (r < 0) continue;
    for (const c of channels) {
      err.set(r, Math.max(err.get(r) ?? 0, Math.abs(gpu[v * 4 + c]! - cpu[v * stride + c]!)));
      scale.set(r, Math.max(scale.get(r) ?? 0, Math.abs(cpu[v * stride + c]!)));
    }
  }
  let worst = 0;
  for (const [r, e] of err) worst = Math.max(worst, scale.get(r)! > 0 ? e / scale.get(r)! : e);
  return worst;
}

/** The baked SDF (normal, distance) against the seed's box/ellipsoid formula, margin and 0.1 m normal step. */
function sdfMetrics(inputs: MetricInputs, out: MetricSet, physics: Vec3, preset: FirePreset | string): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'fluid-fire' || g.collider === 'none') return;
  const keys = ['fluid.sdf-distance-error', 'fluid.sdf-normal-error'];
  const t = primaryView(inputs, 'sdf');
  if (typeof preset === 'string') return keys.forEach((k) => out.missing(k, preset));
  if (!t) return keys.forEach((k) => out.missing(k, 'sdf atlas missing'));
  const sdf = unatlas(t, physics);
  const f = (p: Vec3) => (g.collider === 'box' ? boxSdf : ellipsoidSdf)(p, g.colliderCenter, g.colliderHalfExtents);
  let distErr = 0;
  let distScale = 0;
  let normalErr = 0;
  const h = preset.normalStep;
  for (let k = 0; k < physics[2]; k++)
    for (let j = 0; j < physics[1]; j++)
      for (let i = 0; i < physics[0]; i++) {
        const v = (i + physics[0] * (j + physics[1] * k)) * 4;
        const p = voxelCentre(i, j, k, physics, g.worldSize);
        const d = f(p) * (1 - preset.margin);
        distErr = Math.max(distErr, Math.abs(sdf[v + 3]! - d));
        distScale = Math.max(distScale, Math.abs(d));
        const grad = [0, 1, 2].map((a) => {
          const [hi, lo] = [[...p] as Vec3, [...p] as Vec3];
          hi[a]! += h;
          lo[a]! -= h;
          return f(hi) - f(lo);
        });
        const n = Math.hypot(...grad) + 1e-6;
        for (let a = 0; a < 3; a++) normalErr = Math.max(normalErr, Math.abs(sdf[v + a]! - grad[a]! / n));
      }
  const src = `over the ${physics.join(' x ')} physics voxels, the seed's ${g.collider} formula at each voxel centre (float64), ${inputs.adapter}`;
  out.put(keys[0]!, distErr / distScale, 'relative', 'Measured', `max |baked distance - d(p) x (1 - ${preset.margin})| / max |d| ${src}`);
  out.put(keys[1]!, normalErr, 'unit normal', 'Measured', `max |baked normal - central-difference normal at ${h} m| per component ${src}`);
}

/** The reset the page writes: velocity A and dye A (pressure zero). */
function resetState(inputs: MetricInputs, physics: Vec3, render: Vec3): { velocity: Float64Array; dye: Float64Array } {
  const g = inputs.manifest.graph;
  if (g.kind !== 'fluid-fire') throw new Error('not a fluid graph');
  const velocity = new Float64Array(physics[0] * physics[1] * physics[2] * 4);
  const dye = new Float64Array(render[0] * render[1] * render[2] * 4);
  if (g.scenario === 'translation') for (let v = 0; v < velocity.length / 4; v++) velocity.set([...g.translationVelocity, 0], v * 4);
  for (let k = 0; k < render[2]; k++)
    for (let j = 0; j < render[1]; j++)
      for (let i = 0; i < render[0]; i++) {
        const v = (i + render[0] * (j + render[1] * k)) * 4;
        const p = voxelCentre(i, j, k, render, g.worldSize);
        if (g.scenario === 'translation') dye[v] = Math.exp(-(p[0] ** 2 + p[1] ** 2 + p[2] ** 2) / 0.36);
        else if (g.scenario === 'forces') dye.set(FORCES_DYE[forcesRegion((i + 0.5) / render[0])], v);
      }
  const half = (a: Float64Array) => a.map((x) => halfToFloat(floatToHalf(x)));
  return { velocity: half(velocity), dye: half(dye) };
}

/**
 * The GPU fields after `steps` steps against the CPU's own `steps` steps of the seed's preset from
 * the same reset, the CPU taking only the read-back curl field and baked SDF and surface velocity.
 */
export function stepReferenceMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'fluid-fire') return;
  const physics = gridDims(g.worldSize, g.physicsVoxels);
  const render = gridDims(g.worldSize, g.renderVoxels);
  const preset = presetOf(inputs);
  sdfMetrics(inputs, out, physics, preset);
  if (!g.cpuReference) return;
  const keys = [
    'fluid.ref.vorticity-error',
    'fluid.ref.velocity-b-y-error',
    'fluid.ref.velocity-b-xz-error',
    'fluid.ref.velocity-a-error',
    'fluid.ref.pressure-a-error',
    'fluid.ref.dye-density-error',
    'fluid.ref.dye-temperature-error',
    'fluid.ref.dye-age-error',
    'fluid.ref.dye-mass-error',
    'fluid.sdf-velocity-error',
  ];
  if (typeof preset === 'string') return keys.forEach((k) => out.missing(k, preset));
  const names = ['curl-noise', 'sdf', 'sdf-velocity', 'vorticity', 'velocity-b', 'velocity-a', 'pressure-a', 'dye'] as const;
  const views = names.map((n) => primaryView(inputs, n));
  if (views.some((v) => !v)) return keys.forEach((k) => out.missing(k, `field atlases missing (${names.join(', ')} needed)`));
  const curlDims: Vec3 = [g.curlSize, g.curlSize, g.curlSize];
  const [curl, sdf, sdfVelocity, vorticity, vb, va, pa, dye] = views.map((v, i) =>
    unatlas(v!, i === 0 ? curlDims : i === 7 ? render : physics),
  ) as Float32Array[];
  const s: StepInputs = {
    physics,
    render,
    worldSize: g.worldSize,
    preset,
    curl: { data: curl!, dims: curlDims },
    sdf: sdf!,
    sdfVelocity: sdfVelocity!,
    emitterVertices: g.scenario === 'fire' ? emitterVertices(g.emitterRadius, g.emitterCenter) : new Float32Array(),
    tintFactor: g.emitTintFactor,
  };
  curlMetrics(inputs, out, curl!);
  const reset = resetState(inputs, physics, render);
  const cpu = runSteps(s, reset.velocity, reset.dye, g.steps, g.startSeconds);
  // A forces reset is normalised within each third of its dye; other scenarios over the whole grid.
  // Voxels beside another third are left out: their filtered reads mix two thirds, and a sampler's
  // weight precision times the contrast between them would swamp the thin third's own values.
  const third = (dims: Vec3) => (v: number) => {
    if (g.scenario !== 'forces') return 0;
    const [a, b, c] = [-0.5, 0.5, 1.5].map((o) => forcesRegion(((v % dims[0]) + o) / dims[0]));
    return a === b && b === c ? b! : -1;
  };
  const src = `max |GPU - CPU| / max |CPU| after ${g.steps} steps from the same reset: the CPU steps the seed's preset (seedValues, dt ${preset.dt.toPrecision(4)} s) in float64 with every store rounded to its texture's format, from the read-back curl field, SDF and surface velocity only; ${inputs.adapter}`;
  const put = (key: string, what: string, gpu: Float32Array, ref: Float64Array, stride: number, channels: number[]) => {
    const regions = third(gpu === dye ? render : physics);
    out.put(
      key,
      relativeError(gpu, ref, stride, channels, regions),
      'relative',
      'Measured',
      `${what}: ${src}${g.scenario === 'forces' ? ' (worst within each third of the reset dye, voxels beside another third left out)' : ''}`,
    );
  };
  put(keys[0]!, 'vorticity (curl of velocity A, step 2)', vorticity!, cpu.vorticity, 4, [0, 1, 2]);
  put(keys[1]!, 'velocity B y (advection, buoyancy and smoke, damping, fade, confinement)', vb!, cpu.velocityB, 4, [1]);
  put(keys[2]!, 'velocity B x and z (advection, turbulence bands, damping, fade, confinement)', vb!, cpu.velocityB, 4, [0, 2]);
  put(keys[3]!, 'projected velocity A (boundary response at the moving collider)', va!, cpu.velocityA, 4, [0, 1, 2]);
  put(keys[4]!, 'pressure A (warm-started Jacobi)', pa!, cpu.pressureA, 1, [0]);
  ['density', 'temperature', 'age', 'mass'].forEach((what, c) => {
    put(keys[5 + c]!, `dye ${what} (advection, dissipation/cooling/age, injection)`, dye!, cpu.dye, 4, [c]);
  });
  // Surface velocity v + w x (p - centre) at each physics voxel centre, against the baked field.
  const expected = new Float64Array(physics[0] * physics[1] * physics[2] * 4);
  if (g.collider !== 'none')
    for (let k = 0; k < physics[2]; k++)
      for (let j = 0; j < physics[1]; j++)
        for (let i = 0; i < physics[0]; i++) {
          const r = voxelCentre(i, j, k, physics, g.worldSize).map((x, a) => x - g.colliderCenter[a]!);
          const w = g.colliderAngularVelocity;
          const wxr = [w[1] * r[2]! - w[2] * r[1]!, w[2] * r[0]! - w[0] * r[2]!, w[0] * r[1]! - w[1] * r[0]!];
          expected.set([0, 1, 2].map((a) => g.colliderVelocity[a]! + wxr[a]!).concat(0), (i + physics[0] * (j + physics[1] * k)) * 4);
        }
  out.put(
    keys[9]!,
    relativeError(sdfVelocity!, expected, 4, [0, 1, 2]),
    'relative',
    'Measured',
    `max |baked surface velocity - (v + w x (p - centre))| / max |v + w x r| over the physics voxel centres, ${inputs.adapter}`,
  );
}

/**
 * The seed's diagnosis "a zero dye age with nonzero density points to repeated injection": advection
 * adds dt to every surviving voxel's age, so dense voxels of age exactly zero must be the voxels the
 * emitter's vertices inject into, and repeated injection keeps some of those at zero.
 */
export function zeroAgeMetrics(inputs: MetricInputs, out: MetricSet): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'fluid-fire' || g.scenario !== 'fire') return;
  const keys = ['fluid.zero-age-dense-outside-emitter', 'fluid.zero-age-dense-at-emitter'];
  const decay = seedValues(inputs, 'dye-decay', 3);
  const t = primaryView(inputs, 'dye');
  if (typeof decay === 'string') return keys.forEach((k) => out.missing(k, decay));
  if (!t) return keys.forEach((k) => out.missing(k, 'dye atlas missing'));
  const render = gridDims(g.worldSize, g.renderVoxels);
  const dye = unatlas(t, render);
  const injected = new Set<number>();
  const vertices = emitterVertices(g.emitterRadius, g.emitterCenter);
  for (let e = 0; e < vertices.length; e += 3) {
    const c = [0, 1, 2].map((a) => Math.floor(Math.fround(Math.fround(vertices[e + a]! / g.worldSize[a]!) + 0.5) * render[a]!));
    if (c.every((x, a) => x >= 0 && x < render[a]!)) injected.add(c[0]! + render[0] * (c[1]! + render[1] * c[2]!));
  }
  let outside = 0;
  let at = 0;
  for (let v = 0; v < dye.length / 4; v++) {
    if (!(dye[v * 4]! > decay[2]!) || dye[v * 4 + 2] !== 0) continue;
    if (injected.has(v)) at++;
    else outside++;
  }
  const src = `render voxels with density > ${decay[2]} (the seed's age-reset density) and age exactly 0 after ${g.steps} steps, against the ${injected.size} voxels the emitter's vertices inject into, ${inputs.adapter}`;
  out.put(keys[0]!, outside, 'voxels', 'Measured', `${src}: outside them`);
  out.put(keys[1]!, at, 'voxels', 'Measured', `${src}: among them`);
}

/** The read-back curl texture against the seed's curl of the graph's noise (seedValues.curl: frequency, offset x frequency, multiplier). */
function curlMetrics(inputs: MetricInputs, out: MetricSet, curl: Float32Array): void {
  const g = inputs.manifest.graph;
  if (g.kind !== 'fluid-fire') return;
  const seed = seedValues(inputs, 'curl', 3);
  if (typeof seed === 'string') return out.missing('fluid.curl-error', seed);
  const [frequency, offset, multiplier] = seed as [number, number, number];
  const aspect = [g.worldSize[0] / g.worldSize[1], 1, g.worldSize[2] / g.worldSize[1]] as const;
  // The offset is 0.1 / frequency in grid coordinates, so 0.1 in the noise's own coordinates.
  const expected = curlField(g.curlSize, aspect, frequency, (offset / frequency) * frequency, multiplier);
  out.put(
    'fluid.curl-error',
    relativeError(curl, expected, 4, [0, 1, 2]),
    'relative',
    'Measured',
    `max |curl texture - CPU curl| / max |CPU curl| over the ${g.curlSize}^3 texture: central differences of MaterialX Perlin vector noise (the graph's noise, ported) at p = (id / ${g.curlSize}) x aspect x ${frequency}, offset ${offset} / ${frequency}, unnormalised, x ${multiplier}; ${inputs.adapter}`,
  );
}
