import { describe, expect, it } from 'vitest';
import {
  boxSdf,
  divergenceField,
  divergenceResidual,
  ellipsoidSdf,
  fluidTextures,
  gridDims,
  jacobiStep,
  newestPressure,
  textureBytes3d,
  type Vec3,
  voxelCentre,
  workgroups,
} from '../../mechanisms/fluid-fire/grid.js';
import { type FirePreset, project } from '../../mechanisms/fluid-fire/step-reference.js';

const SEED_BOX: Vec3 = [7.6200376, 5.9751163, 3.7697034];

/** An RGBA field from a function of the voxel index; SDF all open (distance 1). */
function field(dims: Vec3, f: (i: number, j: number, k: number) => Vec3): Float32Array {
  const out = new Float32Array(dims[0] * dims[1] * dims[2] * 4);
  for (let k = 0; k < dims[2]; k++)
    for (let j = 0; j < dims[1]; j++) for (let i = 0; i < dims[0]; i++) out.set([...f(i, j, k), 0], (i + dims[0] * (j + dims[1] * k)) * 4);
  return out;
}
/** The projection with a static collider (surface velocity zero): only the Jacobi count and the boundary response matter. */
function cpuProjection(velocityB: Float32Array, sdf: Float32Array, dims: Vec3, jacobiIterations: number) {
  const preset = { jacobiIterations, boundaryWidth: 0.1, friction: 0.9 } as FirePreset;
  const none = { data: [], dims: [1, 1, 1] as Vec3 };
  const n = dims[0] * dims[1] * dims[2];
  const inputs = { physics: dims, render: dims, worldSize: dims, preset, curl: none, sdf, sdfVelocity: new Float64Array(n * 4) };
  return project({ ...inputs, emitterVertices: new Float32Array(), tintFactor: 0 }, Float64Array.from(velocityB), new Float64Array(n));
}
const open = (dims: Vec3) => field(dims, () => [0, 1, 0]).map((v, i) => (i % 4 === 3 ? 1 : v));

describe('fluid grids and textures', () => {
  it("derives the seed's grids from its world box: render 100 x 78 x 49, physics 80 x 63 x 40", () => {
    expect(gridDims(SEED_BOX, 100)).toEqual([100, 78, 49]);
    expect(gridDims(SEED_BOX, 80)).toEqual([80, 63, 40]);
    expect(gridDims([1, 1, 1], 4)).toEqual([4, 4, 4]);
    expect(() => gridDims([1, 0, 1], 4)).toThrow(RangeError);
    expect(() => gridDims([1, 1, 1], 0)).toThrow(RangeError);
  });
  it('owns 11 textures with bytes from format and size; 4x4x4 workgroups round up', () => {
    const t = fluidTextures([80, 63, 40], [100, 78, 49], 64);
    expect(t).toHaveLength(11);
    expect(textureBytes3d(t.find((x) => x.name === 'curl-noise')!)).toBe(8 * 64 ** 3);
    expect(textureBytes3d(t.find((x) => x.name === 'pressure-a')!)).toBe(4 * 80 * 63 * 40);
    expect(workgroups([80, 63, 40])).toEqual([20, 16, 10]);
  });
  it('finds the pressure the last Jacobi iteration wrote from the fields: A after an even count, B after an odd one', () => {
    const dims: Vec3 = [4, 3, 2];
    const n = 24;
    const sdf = new Float32Array(n * 4).fill(1);
    sdf[5 * 4 + 3] = -1; // one solid voxel
    const div = Float64Array.from({ length: n }, (_, v) => Math.sin(v * 1.7));
    let a: Float64Array = new Float64Array(n);
    let b: Float64Array = new Float64Array(n);
    const run = (iterations: number) => {
      a = new Float64Array(n);
      b = new Float64Array(n);
      for (let it = 0; it < iterations; it++) {
        if (it % 2 === 0) b = jacobiStep(a, div, sdf, dims);
        else a = jacobiStep(b, div, sdf, dims);
      }
      return newestPressure(a, b, div, sdf, dims);
    };
    expect(run(4).newest).toBe('pressure-a');
    expect(run(4).residualA).toBe(0);
    expect(run(3).newest).toBe('pressure-b');
    expect(run(1).newest).toBe('pressure-b');
    // Hand-computed: voxel 0 of J(0) has neighbours +x, +y, +z open, so (0 - div0) / 3.
    expect(jacobiStep(new Float64Array(n), div, sdf, dims)[0]).toBeCloseTo(-div[0]! / 3, 12);
    expect(jacobiStep(new Float64Array(n), div, sdf, dims)[5]).toBe(0);
  });
  it('box SDF: negative inside, the face distance outside, voxel centres symmetric about 0', () => {
    expect(boxSdf([0, 0, 0], [0, 0, 0], [1, 1, 1])).toBe(-1);
    expect(boxSdf([3, 0, 0], [0, 0, 0], [1, 1, 1])).toBe(2);
    expect(boxSdf([2, 2, 1], [0, 0, 0], [1, 1, 1])).toBeCloseTo(Math.SQRT2, 12);
    expect(voxelCentre(0, 0, 0, [2, 2, 2], [2, 2, 2])).toEqual([-0.5, -0.5, -0.5]);
    // The ellipsoid estimate is exact on its axes and finite at its centre.
    expect(ellipsoidSdf([1, 0, 0], [0, 0, 0], [1, 2, 3])).toBe(0);
    expect(ellipsoidSdf([2, 0, 0], [0, 0, 0], [1, 2, 3])).toBeCloseTo(1, 12);
    expect(ellipsoidSdf([0, 0, 0], [0, 0, 0], [1, 2, 3])).toBe(-1);
  });
});

describe('divergence and the CPU projection', () => {
  const dims: Vec3 = [6, 5, 4];
  it('a uniform field has zero divergence; v = (x, 0, 0) has 1 per voxel inside', () => {
    expect(
      divergenceResidual(
        field(dims, () => [1, 2, 3]),
        open(dims),
        dims,
      ).max,
    ).toBe(0);
    const d = divergenceField(
      field(dims, (i) => [i, 0, 0]),
      open(dims),
      dims,
    );
    expect(d[2 + 6 * (2 + 5 * 1)]).toBe(1);
    // At the clamped edge the stencil sees half the step.
    expect(d[0]).toBe(0.5);
  });
  it('projection of a divergence-free field changes nothing; of a periodic source it lowers the residual', () => {
    const uniform = field(dims, () => [0.5, 0, 0]);
    const p = cpuProjection(uniform, open(dims), dims, 4);
    expect(Math.max(...p.pressureA.map(Math.abs))).toBe(0);
    // Zero net divergence (a constant source in a closed box has no solution to project onto).
    const source = field(dims, (i, j) => [0.1 * Math.sin((2 * Math.PI * i) / 6), 0.1 * Math.cos((2 * Math.PI * j) / 5), 0]);
    const before = divergenceResidual(source, open(dims), dims).rms;
    const after = divergenceResidual(Float32Array.from(cpuProjection(source, open(dims), dims, 40).velocityA), open(dims), dims).rms;
    expect(after).toBeLessThan(before);
  });
  it('writes zero velocity inside a solid', () => {
    const sdf = open(dims);
    sdf[3] = -1; // voxel 0 solid
    const p = cpuProjection(
      field(dims, () => [1, 1, 1]),
      sdf,
      dims,
      2,
    );
    expect([p.velocityA[0], p.velocityA[1], p.velocityA[2]]).toEqual([0, 0, 0]);
  });
});
