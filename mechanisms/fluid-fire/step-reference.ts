/**
 * The seed's whole fluid step on the CPU (float64 arithmetic, every store rounded to its texture's
 * format: rgba16float to binary16, r32float to float32), chained from the same reset as the GPU:
 * vorticity, velocity advection with buoyancy, turbulence, damping, boundary fade and confinement,
 * divergence, warm-started alternating Jacobi, projection with the moving-collider boundary
 * response, dye advection with collider correction, dissipation, cooling and nearest age, mesh
 * injection from dye A, and the swap. The curl field and the baked SDF are inputs (read back from
 * the GPU and gated on their own), so every other constant comes from the preset given here.
 */
import { floatToHalf, halfToFloat } from '../../server/image/half-float.js';
import { smoothstep } from '../shared/shader-math.js';
import { divergenceField, jacobiStep, OFFSETS, type Vec3 } from './grid.js';

/** The seed's preset constants a step uses (the caller reads them from the manifest's seedValues). */
export interface FirePreset {
  dt: number;
  buoyancy: number;
  smokeWeight: number;
  frequency: number;
  turbulenceDecay: number;
  turbulenceStrength: number;
  /** Thermal band offset per second of age (y, z) and ambient offset per second of time (y, z). */
  thermalOffset: [number, number];
  ambientOffset: [number, number];
  /** The combined band's extra factor (seed: 0.1). */
  turbulenceScale: number;
  damping: number;
  boundaryFade: number;
  confinement: number;
  dissipation: number;
  cooling: number;
  ageResetDensity: number;
  emitDensity: number;
  emitDensityDivisor: number;
  emitTemperature: number;
  emitTemperatureScale: number;
  emitMultiplier: number;
  /** Collision margin and the normal's central-difference step (m), used by the SDF check. */
  margin: number;
  normalStep: number;
  boundaryWidth: number;
  friction: number;
  jacobiIterations: number;
}

const half = (x: number) => halfToFloat(floatToHalf(x));
const halfAll = (a: Float64Array) => a.map(half);

/** A 4-channel field on a grid. */
export interface Field4 {
  data: ArrayLike<number>;
  dims: Vec3;
}

const clampI = (v: number, n: number) => Math.min(n - 1, Math.max(0, v));
const index = (i: number, j: number, k: number, d: Vec3) => clampI(i, d[0]) + d[0] * (clampI(j, d[1]) + d[1] * clampI(k, d[2]));

/** textureLoad of a clamped texel, 4 channels. */
function load(f: Field4, i: number, j: number, k: number): [number, number, number, number] {
  const v = index(i, j, k, f.dims) * 4;
  return [f.data[v]!, f.data[v + 1]!, f.data[v + 2]!, f.data[v + 3]!];
}

/** Linear filtering with clamp-to-edge, as a WebGPU sampler: texel centres at (i + 0.5) / n. */
export function sampleLinear(f: Field4, uvw: Vec3): [number, number, number, number] {
  const base: number[] = [];
  const frac: number[] = [];
  for (let a = 0; a < 3; a++) {
    const x = uvw[a]! * f.dims[a]! - 0.5;
    base.push(Math.floor(x));
    frac.push(x - Math.floor(x));
  }
  const out: [number, number, number, number] = [0, 0, 0, 0];
  for (let corner = 0; corner < 8; corner++) {
    const o = [corner & 1, (corner >> 1) & 1, (corner >> 2) & 1];
    const w = o.reduce((p, b, a) => p * (b ? frac[a]! : 1 - frac[a]!), 1);
    if (w === 0) continue;
    const t = load(f, base[0]! + o[0]!, base[1]! + o[1]!, base[2]! + o[2]!);
    for (let c = 0; c < 4; c++) out[c]! += w * t[c]!;
  }
  return out;
}

const cross = (a: number[], b: number[]) => [a[1]! * b[2]! - a[2]! * b[1]!, a[2]! * b[0]! - a[0]! * b[2]!, a[0]! * b[1]! - a[1]! * b[0]!];
const len = (a: number[]) => Math.hypot(a[0]!, a[1]!, a[2]!);

function eachVoxel(d: Vec3, f: (i: number, j: number, k: number, v: number) => void) {
  for (let k = 0; k < d[2]; k++) for (let j = 0; j < d[1]; j++) for (let i = 0; i < d[0]; i++) f(i, j, k, i + d[0] * (j + d[1] * k));
}

/** Step 2: omega = curl(velocity A) by clamped central differences (x0.5), stored half. */
export function vorticityOf(velocity: Field4): Float64Array {
  const d = velocity.dims;
  const out = new Float64Array(d[0] * d[1] * d[2] * 4);
  eachVoxel(d, (i, j, k, v) => {
    const diff = (o: readonly number[]) => {
      const p = load(velocity, i + o[0]!, j + o[1]!, k + o[2]!);
      const m = load(velocity, i - o[0]!, j - o[1]!, k - o[2]!);
      return [0, 1, 2].map((c) => (p[c]! - m[c]!) * 0.5);
    };
    const [dx, dy, dz] = [diff([1, 0, 0]), diff([0, 1, 0]), diff([0, 0, 1])];
    out.set([dy[2]! - dz[1]!, dz[0]! - dx[2]!, dx[1]! - dy[0]!, 0], v * 4);
  });
  return halfAll(out);
}

export interface StepInputs {
  physics: Vec3;
  render: Vec3;
  worldSize: Vec3;
  preset: FirePreset;
  /** Read-back curl field (cube of side curlSize). */
  curl: Field4;
  /** Read-back baked SDF (normal.xyz, distance.w) and surface velocity. */
  sdf: ArrayLike<number>;
  sdfVelocity: ArrayLike<number>;
  /** Emitter vertex positions (volume-local metres, float32 as uploaded) and the tint factor. */
  emitterVertices: Float32Array;
  tintFactor: number;
}

/** Step 3: backtrace velocity A through velocity / worldSize and add the forces, stored half into velocity B. */
export function advectVelocity(s: StepInputs, velocityA: Field4, dyeA: Field4, vorticity: Field4, time: number): Float64Array {
  const { physics: d, worldSize: world, preset: p } = s;
  const aspect = [world[0] / world[1], 1, world[2] / world[1]];
  const curlAt = (q: number[]) => sampleLinear(s.curl, q.map((x, a) => x * aspect[a]!) as Vec3);
  const out = new Float64Array(d[0] * d[1] * d[2] * 4);
  eachVoxel(d, (i, j, k, vi) => {
    const uvw = [(i + 0.5) / d[0], (j + 0.5) / d[1], (k + 0.5) / d[2]];
    const v0 = load(velocityA, i, j, k);
    const prev = uvw.map((u, a) => u - (v0[a]! / world[a]!) * p.dt) as Vec3;
    const v = sampleLinear(velocityA, prev).slice(0, 3);
    const [density, temperature, age] = sampleLinear(dyeA, uvw as Vec3);
    v[1]! += (temperature * p.buoyancy - density * p.smokeWeight) * p.dt;
    const f = p.frequency;
    const thermal = curlAt([uvw[0]!, uvw[1]! + (age * p.thermalOffset[0]) / f, uvw[2]! + (age * p.thermalOffset[1]) / f]);
    const ambient = curlAt([uvw[0]!, uvw[1]! + (time * p.ambientOffset[0]) / f, uvw[2]! + (time * p.ambientOffset[1]) / f]);
    const tw = p.turbulenceStrength * temperature * Math.exp(-age * p.turbulenceDecay);
    const aw = p.turbulenceStrength * density;
    for (let c = 0; c < 3; c++) v[c]! += (thermal[c]! * tw + ambient[c]! * aw) * p.turbulenceStrength * p.turbulenceScale * p.dt;
    const keep = Math.max(1 - p.dt * p.damping, 0);
    const edge = Math.min(...uvw.map((u) => Math.min(u, 1 - u)));
    const fade = smoothstep(0, p.boundaryFade, edge);
    for (let c = 0; c < 3; c++) v[c]! *= keep * fade;
    const w = (o: readonly number[]) => len(load(vorticity, i + o[0]!, j + o[1]!, k + o[2]!));
    const eta = [0, 1, 2].map((a) => {
      const o = [0, 0, 0];
      o[a] = 1;
      return (w(o) - w(o.map((x) => -x))) * 0.5 * 0.5;
    });
    const n = eta.map((e) => e / (len(eta) + 1e-5));
    const force = cross(n, load(vorticity, i, j, k));
    for (let c = 0; c < 3; c++) v[c]! += force[c]! * p.confinement * p.dt;
    out.set([...v, 0], vi * 4);
  });
  return halfAll(out);
}

/**
 * Steps 4-6: divergence (float32), warm-started alternating Jacobi from the previous pressure A,
 * gradient subtraction, then within the 0.1 m boundary the velocity blended toward the surface
 * velocity by proximity x friction with any inward relative-normal velocity removed; zero in solids.
 */
export function project(
  s: StepInputs,
  velocityB: Float64Array,
  pressureA: Float64Array,
): { divergence: Float64Array; pressureA: Float64Array; pressureB: Float64Array; velocityA: Float64Array } {
  const { physics: d, preset: p } = s;
  const [nx, ny, nz] = d;
  const sdf = Float32Array.from(s.sdf);
  const divergence = divergenceField(Float32Array.from(velocityB), sdf, d).map(Math.fround);
  let a = pressureA;
  let b = new Float64Array(a.length);
  for (let it = 0; it < p.jacobiIterations; it++) {
    if (it % 2 === 0) b = jacobiStep(a, divergence, sdf, d).map(Math.fround);
    else a = jacobiStep(b, divergence, sdf, d).map(Math.fround);
  }
  const solid = (v: number) => sdf[v * 4 + 3]! < 0;
  const inGrid = (i: number, j: number, k: number) => i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz;
  const velocityA = new Float64Array(nx * ny * nz * 4);
  eachVoxel(d, (i, j, k, v) => {
    const pc = a[v]!;
    const pn = (o: readonly number[]) => {
      const [ii, jj, kk] = [i + o[0]!, j + o[1]!, k + o[2]!];
      const w = ii + nx * (jj + ny * kk);
      return inGrid(ii, jj, kk) && !solid(w) ? a[w]! : pc;
    };
    const grad = [0, 1, 2].map((c) => (pn(OFFSETS[2 * c]!) - pn(OFFSETS[2 * c + 1]!)) * 0.5);
    const vel = [0, 1, 2].map((c) => velocityB[v * 4 + c]! - grad[c]!);
    const nrm = [sdf[v * 4]!, sdf[v * 4 + 1]!, sdf[v * 4 + 2]!];
    const surface = [0, 1, 2].map((c) => s.sdfVelocity[v * 4 + c]!);
    const dist = sdf[v * 4 + 3]!;
    if (dist >= 0 && dist < p.boundaryWidth) {
      const blend = (1 - dist / p.boundaryWidth) * p.friction;
      for (let c = 0; c < 3; c++) vel[c] = vel[c]! + (surface[c]! - vel[c]!) * blend;
      const inward = Math.min((vel[0]! - surface[0]!) * nrm[0]! + (vel[1]! - surface[1]!) * nrm[1]! + (vel[2]! - surface[2]!) * nrm[2]!, 0);
      for (let c = 0; c < 3; c++) vel[c]! -= nrm[c]! * inward;
    }
    velocityA.set(dist < 0 ? [0, 0, 0, 0] : [...vel, 0], v * 4);
  });
  return { divergence, pressureA: a, pressureB: b, velocityA: halfAll(velocityA) };
}

/** Steps 7-8: dye A advected by velocity A into dye B, then mesh injection from dye A overwriting dye B. */
export function advectDye(s: StepInputs, dyeA: Field4, velocityA: Field4): Float64Array {
  const { physics, render: d, worldSize: world, preset: p } = s;
  const sdfField: Field4 = { data: s.sdf, dims: physics };
  const sdfAtUvw = (uvw: number[]) => load(sdfField, ...(uvw.map((u, a) => Math.floor(u * physics[a]!)) as [number, number, number]));
  const keepDensity = Math.max(1 - p.dt * p.dissipation, 0);
  const keepHeat = Math.max(1 - p.dt * p.cooling, 0);
  const out = new Float64Array(d[0] * d[1] * d[2] * 4);
  eachVoxel(d, (i, j, k, vi) => {
    let uvw = [(i + 0.5) / d[0], (j + 0.5) / d[1], (k + 0.5) / d[2]];
    const sd = sdfAtUvw(uvw);
    if (sd[3] < 0) uvw = uvw.map((u, a) => u + (sd[a]! * Math.abs(sd[3])) / world[a]!);
    const vel = sampleLinear(velocityA, uvw as Vec3);
    const prev = uvw.map((u, a) => u - (vel[a]! / world[a]!) * p.dt);
    const dye = sampleLinear(dyeA, prev as Vec3);
    const age = load(dyeA, ...(prev.map((u, a) => Math.floor(u * d[a]!)) as [number, number, number]))[2];
    const density = dye[0] * keepDensity;
    const value = [density, dye[1] * keepHeat, density <= p.ageResetDensity ? 0 : age + p.dt, dye[3] * keepDensity];
    out.set(sd[3] < 0 ? [0, 0, 0, 0] : value, vi * 4);
  });
  const added = (p.emitDensity / p.emitDensityDivisor) * p.emitMultiplier;
  for (let e = 0; e < s.emitterVertices.length; e += 3) {
    const uvw = [0, 1, 2].map((a) => Math.fround(Math.fround(s.emitterVertices[e + a]! / world[a]!) + 0.5));
    const c = uvw.map((u, a) => Math.floor(Math.fround(u * d[a]!)));
    if (c.some((x, a) => x < 0 || x >= d[a]!) || sdfAtUvw(uvw)[3] < 0) continue;
    const old = load(dyeA, c[0]!, c[1]!, c[2]!);
    const density = Math.min(Math.max(old[0] + added, 0), 1);
    const fresh = Math.min(Math.max(added / Math.max(density, 0.001), 0), 1);
    const value = [density, old[1] + p.emitTemperature * p.emitTemperatureScale, old[2] * (1 - fresh), old[3] + added * s.tintFactor];
    out.set(value, (c[0]! + d[0] * (c[1]! + d[1] * c[2]!)) * 4);
  }
  return halfAll(out);
}

export interface StepState {
  velocityA: Float64Array;
  velocityB: Float64Array;
  vorticity: Float64Array;
  divergence: Float64Array;
  pressureA: Float64Array;
  pressureB: Float64Array;
  dye: Float64Array;
}

/** `steps` steps from the given reset (velocity A, dye A; pressure zero), step s at time start + s * dt: the fields as they stand after the last. */
export function runSteps(s: StepInputs, velocity0: Float64Array, dye0: Float64Array, steps: number, start: number): StepState {
  const n = s.physics[0] * s.physics[1] * s.physics[2];
  let state: StepState = {
    velocityA: velocity0,
    velocityB: new Float64Array(n * 4),
    vorticity: new Float64Array(n * 4),
    divergence: new Float64Array(n),
    pressureA: new Float64Array(n),
    pressureB: new Float64Array(n),
    dye: dye0,
  };
  for (let step = 0; step < steps; step++) {
    const vel: Field4 = { data: state.velocityA, dims: s.physics };
    const dye: Field4 = { data: state.dye, dims: s.render };
    const vorticity = vorticityOf(vel);
    const velocityB = advectVelocity(s, vel, dye, { data: vorticity, dims: s.physics }, start + step * s.preset.dt);
    const projected = project(s, velocityB, state.pressureA);
    const dyeB = advectDye(s, dye, { data: projected.velocityA, dims: s.physics });
    state = { ...projected, velocityB, vorticity, dye: dyeB };
  }
  return state;
}
