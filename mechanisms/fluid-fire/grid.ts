/**
 * The volumetric-fluid-fire seed's grids and texture ownership, Derived from the world box: voxel
 * width from the longest axis, each axis rounded (never forced cubic), and the 11 3D textures with
 * their formats and bytes.
 */

export type Vec3 = [number, number, number];

/** Axis counts for a grid whose longest axis has `longest` voxels: round(size / (max(size) / longest)). */
export function gridDims(worldSize: Vec3, longest: number): Vec3 {
  if (!worldSize.every((s) => s > 0 && Number.isFinite(s)))
    throw new RangeError(`world size must be positive, got ${worldSize.join(' x ')}`);
  if (!Number.isInteger(longest) || longest < 1) throw new RangeError(`longest-axis voxels must be a positive integer, got ${longest}`);
  const width = Math.max(...worldSize) / longest;
  return worldSize.map((s) => Math.max(1, Math.round(s / width))) as Vec3;
}

export interface FluidTexture {
  name: string;
  format: 'rgba16float' | 'r32float';
  dims: Vec3;
}

const BYTES = { rgba16float: 8, r32float: 4 } as const;

/** The seed's 11 textures: curl noise (periodic, its own size), velocity/divergence/pressure/vorticity/SDF on physics, dye on render. */
export function fluidTextures(physics: Vec3, render: Vec3, curlSize: number): FluidTexture[] {
  const curl: Vec3 = [curlSize, curlSize, curlSize];
  return [
    { name: 'curl-noise', format: 'rgba16float', dims: curl },
    { name: 'velocity-a', format: 'rgba16float', dims: physics },
    { name: 'velocity-b', format: 'rgba16float', dims: physics },
    { name: 'dye-a', format: 'rgba16float', dims: render },
    { name: 'dye-b', format: 'rgba16float', dims: render },
    { name: 'divergence', format: 'r32float', dims: physics },
    { name: 'pressure-a', format: 'r32float', dims: physics },
    { name: 'pressure-b', format: 'r32float', dims: physics },
    { name: 'vorticity', format: 'rgba16float', dims: physics },
    { name: 'sdf', format: 'rgba16float', dims: physics },
    { name: 'sdf-velocity', format: 'rgba16float', dims: physics },
  ];
}

export const textureBytes3d = (t: FluidTexture) => BYTES[t.format] * t.dims[0] * t.dims[1] * t.dims[2];

/** The slice atlas a 3D field is read back as: z-slice t is tile (t % tilesX, floor(t / tilesX)). */
export function atlasLayout(dims: Vec3): { tilesX: number; tilesY: number } {
  const tilesX = Math.ceil(Math.sqrt(dims[2]));
  return { tilesX, tilesY: Math.ceil(dims[2] / tilesX) };
}

/**
 * The dye a `forces` reset writes (density, temperature, age, colour mass) in thirds of the volume
 * along x: heat alone (buoyancy and the thermal band), smoke alone (smoke weight and the ambient
 * band), and a thin tail just above the 0.01 age-reset density that one step's dissipation takes below it.
 */
export const FORCES_DYE = [
  [0, 0.6, 2, 0],
  [1, 0, 0.4, 0.5],
  [0.0106, 0.3, 0.7, 0.2],
] as const;
/** Which third of FORCES_DYE a normalized x coordinate lies in. */
export const forcesRegion = (u: number) => (u < 1 / 3 ? 0 : u < 2 / 3 ? 1 : 2);

/** The emission probe grid: temperature 0-12 along x, density 0-1 along y, colour mass 0 in the lower rows and 0.2 in the upper. */
export const EMISSION_PROBE = { width: 48, rows: 8, maxTemperature: 12, specialMass: 0.2 } as const;

/** Workgroups per axis for 4x4x4 groups: ceil(n / 4). */
export const workgroups = (dims: Vec3): Vec3 => dims.map((n) => Math.ceil(n / 4)) as Vec3;

/** Box SDF: q = |p| - h; length(max(q, 0)) + min(max(q.x, q.y, q.z), 0). */
export function boxSdf(p: Vec3, centre: Vec3, half: Vec3): number {
  const q = p.map((v, i) => Math.abs(v - centre[i]!) - half[i]!);
  const outside = Math.hypot(...q.map((v) => Math.max(v, 0)));
  return outside + Math.min(Math.max(q[0]!, q[1]!, q[2]!), 0);
}

/** Ellipsoid SDF estimate (the seed's): k0 = |q / r|, k1 = |q / r^2|, d = k0 (k0 - 1) / k1. */
export function ellipsoidSdf(p: Vec3, centre: Vec3, radii: Vec3): number {
  const q = p.map((v, i) => v - centre[i]!);
  const k0 = Math.hypot(...q.map((v, i) => v / radii[i]!));
  const k1 = Math.hypot(...q.map((v, i) => v / radii[i]! ** 2));
  return k1 > 0 ? (k0 * (k0 - 1)) / k1 : -Math.min(...radii);
}

/** World position (volume-local metres, origin at the box centre) of voxel (i, j, k) of a grid. */
export function voxelCentre(i: number, j: number, k: number, dims: Vec3, worldSize: Vec3): Vec3 {
  return [
    ((i + 0.5) / dims[0] - 0.5) * worldSize[0],
    ((j + 0.5) / dims[1] - 0.5) * worldSize[1],
    ((k + 0.5) / dims[2] - 0.5) * worldSize[2],
  ];
}

/** RMS and max |divergence| (the seed's rule, see divergenceField) over the open voxels of a field. */
export function divergenceResidual(velocity: Float32Array, sdf: Float32Array, dims: Vec3): { rms: number; max: number; voxels: number } {
  const d = divergenceField(velocity, sdf, dims);
  let sum = 0;
  let max = 0;
  let voxels = 0;
  for (let v = 0; v < d.length; v++) {
    if (sdf[v * 4 + 3]! < 0) continue;
    if (!Number.isFinite(d[v]!)) return { rms: NaN, max: NaN, voxels };
    sum += d[v]! ** 2;
    max = Math.max(max, Math.abs(d[v]!));
    voxels++;
  }
  return { rms: voxels ? Math.sqrt(sum / voxels) : NaN, max, voxels };
}

/** The six face neighbours, in the +x, -x, +y, -y, +z, -z order every stencil here uses. */
export const OFFSETS = [
  [1, 0, 0],
  [-1, 0, 0],
  [0, 1, 0],
  [0, -1, 0],
  [0, 0, 1],
  [0, 0, -1],
] as const;

/**
 * The seed's divergence, 0.5 * ((vR.x - vL.x) + (vU.y - vD.y) + (vF.z - vB.z)) with clamped edges,
 * a solid neighbour contributing the current velocity reflected across its normal (velocity and
 * SDF both RGBA).
 */
export function divergenceField(velocity: Float32Array, sdf: Float32Array, dims: Vec3): Float64Array {
  const [nx, ny, nz] = dims;
  const idx = (i: number, j: number, k: number) =>
    Math.min(nx - 1, Math.max(0, i)) + nx * (Math.min(ny - 1, Math.max(0, j)) + ny * Math.min(nz - 1, Math.max(0, k)));
  const out = new Float64Array(nx * ny * nz);
  for (let k = 0; k < nz; k++) {
    for (let j = 0; j < ny; j++) {
      for (let i = 0; i < nx; i++) {
        const v = i + nx * (j + ny * k);
        const vc = [velocity[v * 4]!, velocity[v * 4 + 1]!, velocity[v * 4 + 2]!];
        const comp = (o: readonly [number, number, number], axis: number) => {
          const w = idx(i + o[0], j + o[1], k + o[2]);
          if (!(sdf[w * 4 + 3]! < 0)) return velocity[w * 4 + axis]!;
          const nrm = [sdf[w * 4]!, sdf[w * 4 + 1]!, sdf[w * 4 + 2]!];
          const d = Math.min(vc[0]! * nrm[0]! + vc[1]! * nrm[1]! + vc[2]! * nrm[2]!, 0);
          return vc[axis]! - nrm[axis]! * 2 * d;
        };
        out[v] =
          0.5 *
          (comp(OFFSETS[0], 0) -
            comp(OFFSETS[1], 0) +
            comp(OFFSETS[2], 1) -
            comp(OFFSETS[3], 1) +
            comp(OFFSETS[4], 2) -
            comp(OFFSETS[5], 2));
      }
    }
  }
  return out;
}

/**
 * One of the seed's Jacobi iterations: zero in solids; for a fluid voxel, the open in-grid
 * neighbours' pressure minus the divergence, divided by their count (pressure and divergence scalar,
 * SDF RGBA).
 */
export function jacobiStep(pressure: ArrayLike<number>, divergence: ArrayLike<number>, sdf: Float32Array, dims: Vec3): Float64Array {
  const [nx, ny, nz] = dims;
  const inGrid = (i: number, j: number, k: number) => i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz;
  const solid = (v: number) => sdf[v * 4 + 3]! < 0;
  const out = new Float64Array(nx * ny * nz);
  for (let k = 0; k < nz; k++) {
    for (let j = 0; j < ny; j++) {
      for (let i = 0; i < nx; i++) {
        const v = i + nx * (j + ny * k);
        let sum = 0;
        let count = 0;
        for (const o of OFFSETS) {
          const [ii, jj, kk] = [i + o[0], j + o[1], k + o[2]];
          const w = ii + nx * (jj + ny * kk);
          if (inGrid(ii, jj, kk) && !solid(w)) {
            sum += pressure[w]!;
            count++;
          }
        }
        out[v] = solid(v) || count === 0 ? 0 : (sum - divergence[v]!) / count;
      }
    }
  }
  return out;
}

/**
 * Which of two ping-pong pressures the last Jacobi iteration wrote, from the fields alone: the
 * newer one is one iteration of the older (same divergence), so the pair with the smaller residual
 * max |J(older) - newer| names it. Scalars, SDF RGBA.
 */
export function newestPressure(
  a: ArrayLike<number>,
  b: ArrayLike<number>,
  divergence: ArrayLike<number>,
  sdf: Float32Array,
  dims: Vec3,
): { newest: 'pressure-a' | 'pressure-b'; residualA: number; residualB: number } {
  const residual = (older: ArrayLike<number>, newer: ArrayLike<number>) => {
    const j = jacobiStep(older, divergence, sdf, dims);
    let r = 0;
    for (let v = 0; v < j.length; v++) r = Math.max(r, Math.abs(j[v]! - newer[v]!));
    return r;
  };
  const residualA = residual(b, a);
  const residualB = residual(a, b);
  return { newest: residualA <= residualB ? 'pressure-a' : 'pressure-b', residualA, residualB };
}
