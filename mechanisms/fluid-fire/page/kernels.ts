import * as TSLTyped from 'three/tsl';
import * as THREE from 'three/webgpu';
import type { GraphOf } from '../../shared/page/types.js';
import { FORCES_DYE, OFFSETS, type Vec3, workgroups } from '../grid.js';

/** TSL nodes in these kernels change width through loads, swizzles and selects that @types/three cannot follow. */
// biome-ignore lint/suspicious/noExplicitAny: TSL nodes change width through loads, swizzles and selects that @types/three cannot follow
type T = any;
/** The TSL builders, untyped here for the same reason. */
const {
  Fn,
  If,
  Loop,
  abs,
  clamp,
  cross,
  dot,
  exp,
  float,
  floor,
  globalId,
  instanceIndex,
  ivec3,
  length,
  max,
  min,
  mx_noise_vec3,
  select,
  smoothstep,
  storage,
  texture3D,
  textureStore,
  uniform,
  vec3,
  vec4,
}: T = TSLTyped;
type FluidGraph = GraphOf<'fluid-fire'>;

/** textureLoad on a 3D texture (r185's build exports no texture3DLoad): a texture3D node without its sampler. */
export const texture3DLoad = (t: THREE.Texture, coord?: T): T => texture3D(t, coord).setSampler(false);

/** The seed's preset constants (volumetric-fluid-fire configuration contract, Authored). */
export const FIRE = {
  buoyancy: 2.3729,
  smokeWeight: 0.15,
  damping: 0.25,
  densityDissipation: 1.02,
  cooling: 0.4831,
  vorticity: 7.01,
  turbulenceFrequency: 6.81,
  turbulenceDecay: 0.76,
  turbulenceStrength: 0.2,
  curlMultiplier: 5.82,
  collisionMargin: 0.034,
  boundaryWidth: 0.1,
  friction: 0.9,
  emitDensity: 0.644,
  emitTemperature: 8.5,
} as const;

export function storage3d(dims: Vec3, format: 'rgba16float' | 'r32float', name: string): THREE.Storage3DTexture {
  const t = new THREE.Storage3DTexture(dims[0], dims[1], dims[2]);
  t.format = format === 'r32float' ? THREE.RedFormat : THREE.RGBAFormat;
  t.type = format === 'r32float' ? THREE.FloatType : THREE.HalfFloatType;
  // r32float is not filterable: pressure and divergence are only ever loaded.
  t.magFilter = t.minFilter = format === 'r32float' ? THREE.NearestFilter : THREE.LinearFilter;
  t.wrapR = t.wrapS = t.wrapT = THREE.ClampToEdgeWrapping;
  t.name = name;
  return t;
}

/** A 4x4x4 kernel over a grid: global IDs outside the grid are rejected before any texture access. */
function kernel(dims: Vec3, body: (id: T, coord: T) => void) {
  return Fn(() => {
    const id: T = globalId;
    If(id.x.lessThan(dims[0]).and(id.y.lessThan(dims[1])).and(id.z.lessThan(dims[2])), () => body(id, ivec3(id)));
  })().compute(workgroups(dims), [4, 4, 4]);
}

/** Clamped integer neighbour coordinate. */
const clampCoord = (c: T, d: Vec3) => clamp(c, ivec3(0, 0, 0), ivec3(d[0] - 1, d[1] - 1, d[2] - 1));
const uvwOf = (id: T, d: Vec3): T =>
  vec3(id)
    .add(0.5)
    .div(vec3(...d));

export interface FluidTextures {
  curl: THREE.Storage3DTexture;
  velocityA: THREE.Storage3DTexture;
  velocityB: THREE.Storage3DTexture;
  dyeA: THREE.Storage3DTexture;
  dyeB: THREE.Storage3DTexture;
  divergence: THREE.Storage3DTexture;
  pressureA: THREE.Storage3DTexture;
  pressureB: THREE.Storage3DTexture;
  vorticity: THREE.Storage3DTexture;
  sdf: THREE.Storage3DTexture;
  sdfVelocity: THREE.Storage3DTexture;
}

/**
 * Every compute entry of the seed's fixed schedule, built once. Dye kernels exist for both
 * ownership parities, since step 9 swaps which texture is dye A.
 */
export function fluidKernels(g: FluidGraph, tex: FluidTextures, physics: Vec3, render: Vec3, emitterVertices: Float32Array) {
  const world = vec3(...g.worldSize);
  const dt = uniform(g.stepSeconds);
  const time = uniform(0);
  const toUvw = (v: T): T => (g.velocityConversion === 'world-size' ? v.div(world) : v);
  const sdfAt = (c: T): T => texture3DLoad(tex.sdf, clampCoord(c, physics));
  const solidAt = (c: T): T => sdfAt(c).w.lessThan(0);
  const inGrid = (c: T, d: Vec3): T =>
    c.x
      .greaterThanEqual(0)
      .and(c.y.greaterThanEqual(0))
      .and(c.z.greaterThanEqual(0))
      .and(c.x.lessThan(d[0]))
      .and(c.y.lessThan(d[1]))
      .and(c.z.lessThan(d[2]));

  // Precompute: the periodic curl field, central differences of noise, unnormalised and times 5.82.
  const curlSize: Vec3 = [g.curlSize, g.curlSize, g.curlSize];
  const curl = kernel(curlSize, (id, c) => {
    const p: T = vec3(id)
      .div(g.curlSize)
      .mul(vec3(g.worldSize[0] / g.worldSize[1], 1, g.worldSize[2] / g.worldSize[1]))
      .mul(FIRE.turbulenceFrequency);
    const e = 0.1;
    // The six noise lookups n(p + e a) - n(p - e a), a per axis, in one loop body: SwiftShader inlines
    // every function call, so six written-out lookups compile six copies of the noise. The offsets and
    // signs are exact (+-0.1 or 0, times +-1), so each difference is the same float as written out.
    const dx0: T = vec3(0).toVar();
    const dy0: T = vec3(0).toVar();
    const dz0: T = vec3(0).toVar();
    Loop(6, ({ i }: { i: T }) => {
      const sign: T = select(i.mod(2).equal(0), float(1), float(-1));
      const onX: T = i.lessThan(2);
      const onZ: T = i.greaterThanEqual(4);
      const offset: T = vec3(select(onX, e, 0), select(onX.or(onZ), 0, e), select(onZ, e, 0)).mul(sign);
      const n: T = mx_noise_vec3(p.add(offset)).mul(sign);
      If(onX, () => dx0.addAssign(n))
        .ElseIf(onZ, () => dz0.addAssign(n))
        .Else(() => dy0.addAssign(n));
    });
    // The offset in grid units is e / frequency; the seed does not divide by twice it.
    const scale = g.curlDifferences === 'seed' ? FIRE.curlMultiplier : FIRE.curlMultiplier / ((2 * e) / FIRE.turbulenceFrequency);
    const v = vec3(dy0.z.sub(dz0.y), dz0.x.sub(dx0.z), dx0.y.sub(dy0.x)).mul(scale);
    textureStore(tex.curl, c, vec4(v, 0));
  });

  // Reset before every run, so each frame computes the same deterministic steps: zero fields, or the
  // translation test's uniform velocity and a Gaussian dye blob at the centre.
  const translation = g.scenario === 'translation';
  const resetPhysics = kernel(physics, (_id, c) => {
    textureStore(tex.velocityA, c, translation ? vec4(...g.translationVelocity, 0) : vec4(0));
    textureStore(tex.pressureA, c, vec4(0));
    textureStore(tex.pressureB, c, vec4(0));
  });
  const resetDye = kernel(render, (id, c) => {
    const p: T = uvwOf(id, render).sub(0.5).mul(world);
    const u = uvwOf(id, render).x;
    const forces = select(
      u.lessThan(1 / 3),
      vec4(...FORCES_DYE[0]),
      select(u.lessThan(2 / 3), vec4(...FORCES_DYE[1]), vec4(...FORCES_DYE[2])),
    );
    const rest = g.scenario === 'forces' ? forces : vec4(0);
    textureStore(tex.dyeA, c, translation ? vec4(exp(dot(p, p).div(-0.36)), 0, 0, 0) : rest);
  });

  // 1. Bake the collider (margin, normal by central differences at 0.1 m, surface velocity).
  const half = vec3(...g.colliderHalfExtents);
  const centre = vec3(...g.colliderCenter);
  const boxSdf = (p: T): T => {
    const q = abs(p.sub(centre)).sub(half);
    return length(max(q, vec3(0))).add(min(max(q.x, max(q.y, q.z)), 0));
  };
  // Ellipsoid (the radii are the half extents): k0 = |p / r|, k1 = |p / r^2|, d = k0 (k0 - 1) / k1.
  const ellipsoidSdf = (p: T): T => {
    const q = p.sub(centre);
    const k0 = length(q.div(half));
    const k1 = length(q.div(half.mul(half)));
    return k0.mul(k0.sub(1)).div(max(k1, 1e-6));
  };
  const colliderSdf = g.collider === 'ellipsoid' ? ellipsoidSdf : boxSdf;
  const bake = kernel(physics, (id, c) => {
    const p: T = uvwOf(id, physics).sub(0.5).mul(world);
    if (g.collider === 'none') {
      textureStore(tex.sdf, c, vec4(0, 1, 0, 1e3));
      textureStore(tex.sdfVelocity, c, vec4(0));
      return;
    }
    const h = 0.1;
    const grad = vec3(
      colliderSdf(p.add(vec3(h, 0, 0))).sub(colliderSdf(p.sub(vec3(h, 0, 0)))),
      colliderSdf(p.add(vec3(0, h, 0))).sub(colliderSdf(p.sub(vec3(0, h, 0)))),
      colliderSdf(p.add(vec3(0, 0, h))).sub(colliderSdf(p.sub(vec3(0, 0, h)))),
    );
    const normal = grad.div(length(grad).add(1e-6));
    textureStore(tex.sdf, c, vec4(normal, colliderSdf(p).mul(1 - FIRE.collisionMargin)));
    textureStore(tex.sdfVelocity, c, vec4(vec3(...g.colliderVelocity).add(cross(vec3(...g.colliderAngularVelocity), p.sub(centre))), 0));
  });

  // 2. Vorticity from velocity A.
  const vel = (t: THREE.Storage3DTexture, c: T): T => texture3DLoad(t, clampCoord(c, physics)).xyz;
  const vorticity = kernel(physics, (_id, c) => {
    const d = (o: [number, number, number]) => vel(tex.velocityA, c.add(ivec3(...o)));
    const dx = d([1, 0, 0])
      .sub(d([-1, 0, 0]))
      .mul(0.5);
    const dy = d([0, 1, 0])
      .sub(d([0, -1, 0]))
      .mul(0.5);
    const dz = d([0, 0, 1])
      .sub(d([0, 0, -1]))
      .mul(0.5);
    textureStore(tex.vorticity, c, vec4(dy.z.sub(dz.y), dz.x.sub(dx.z), dx.y.sub(dy.x), 0));
  });

  // 3. Advect velocity A into B with buoyancy, turbulence, damping, boundary fade and confinement.
  const advectVelocity = (dyeRead: THREE.Storage3DTexture) =>
    kernel(physics, (id, c) => {
      const uvw = uvwOf(id, physics);
      const v0: T = vel(tex.velocityA, c);
      const prev = uvw.sub(toUvw(v0).mul(dt));
      const v: T = texture3D(tex.velocityA, prev).level(0).xyz.toVar();
      const dye: T = texture3D(dyeRead, uvw).level(0);
      v.y.addAssign(dye.y.mul(FIRE.buoyancy).sub(dye.x.mul(FIRE.smokeWeight)).mul(dt));
      const f = FIRE.turbulenceFrequency;
      const curlAt = (q: T): T =>
        texture3D(tex.curl, q.mul(vec3(g.worldSize[0] / g.worldSize[1], 1, g.worldSize[2] / g.worldSize[1]))).level(0).xyz;
      const thermal = curlAt(uvw.add(vec3(0, dye.z.mul(-0.6), dye.z.mul(0.13)).div(f)))
        .mul(FIRE.turbulenceStrength)
        .mul(dye.y)
        .mul(exp(dye.z.mul(-FIRE.turbulenceDecay)));
      const ambient = curlAt(uvw.add(vec3(0, time.mul(0.15), time.mul(0.01)).div(f)))
        .mul(FIRE.turbulenceStrength)
        .mul(dye.x);
      const combined = g.turbulenceCombination === 'seed' ? FIRE.turbulenceStrength : 1;
      v.addAssign(thermal.add(ambient).mul(combined).mul(0.1).mul(dt));
      v.mulAssign(max(float(1).sub(dt.mul(FIRE.damping)), 0));
      const edge = min(min(uvw, vec3(1).sub(uvw)).x, min(min(uvw, vec3(1).sub(uvw)).y, min(uvw, vec3(1).sub(uvw)).z));
      v.mulAssign(smoothstep(0, 0.02, edge));
      const w = (o: [number, number, number]): T => length(texture3DLoad(tex.vorticity, clampCoord(c.add(ivec3(...o)), physics)).xyz);
      const eta = vec3(w([1, 0, 0]).sub(w([-1, 0, 0])), w([0, 1, 0]).sub(w([0, -1, 0])), w([0, 0, 1]).sub(w([0, 0, -1]))).mul(0.5 * 0.5);
      const omega = texture3DLoad(tex.vorticity, c).xyz;
      v.addAssign(
        cross(eta.div(length(eta).add(1e-5)), omega)
          .mul(FIRE.vorticity)
          .mul(dt),
      );
      textureStore(tex.velocityB, c, vec4(v, 0));
    });

  // 4. Divergence of velocity B; a solid neighbour contributes the current velocity reflected across its normal.
  const divergence = kernel(physics, (_id, c) => {
    const vc: T = vel(tex.velocityB, c);
    const nb = (o: readonly [number, number, number]): T => {
      const cc = c.add(ivec3(...o));
      const s: T = sdfAt(cc);
      const reflected = vc.sub(s.xyz.mul(min(dot(vc, s.xyz), 0).mul(2)));
      return select(s.w.lessThan(0), reflected, vel(tex.velocityB, cc));
    };
    const d = nb(OFFSETS[0])
      .x.sub(nb(OFFSETS[1]).x)
      .add(nb(OFFSETS[2]).y.sub(nb(OFFSETS[3]).y))
      .add(nb(OFFSETS[4]).z.sub(nb(OFFSETS[5]).z))
      .mul(0.5);
    textureStore(tex.divergence, c, vec4(d, 0, 0, 0));
  });

  // 5. One Jacobi iteration: zero in solids; open-fluid neighbours only, divided by their count.
  const jacobi = (src: THREE.Storage3DTexture, dst: THREE.Storage3DTexture) =>
    kernel(physics, (_id, c) => {
      const sum: T = float(0).toVar();
      const count: T = float(0).toVar();
      for (const o of OFFSETS) {
        const cc = c.add(ivec3(...o));
        const open = inGrid(cc, physics).and(solidAt(cc).not());
        sum.addAssign(select(open, texture3DLoad(src, clampCoord(cc, physics)).x, 0));
        count.addAssign(select(open, 1, 0));
      }
      const p = select(solidAt(c).or(count.equal(0)), 0, sum.sub(texture3DLoad(tex.divergence, c).x).div(max(count, 1)));
      textureStore(dst, c, vec4(p, 0, 0, 0));
    });

  // 6. Subtract the pressure-A gradient (a solid or outside neighbour has the centre's pressure); zero inside solids.
  const project = kernel(physics, (_id, c) => {
    const pc: T = texture3DLoad(tex.pressureA, c).x;
    const pn = (o: readonly [number, number, number]): T => {
      const cc = c.add(ivec3(...o));
      return select(inGrid(cc, physics).and(solidAt(cc).not()), texture3DLoad(tex.pressureA, clampCoord(cc, physics)).x, pc);
    };
    const grad = vec3(pn(OFFSETS[0]).sub(pn(OFFSETS[1])), pn(OFFSETS[2]).sub(pn(OFFSETS[3])), pn(OFFSETS[4]).sub(pn(OFFSETS[5]))).mul(0.5);
    const v: T = vel(tex.velocityB, c).sub(grad).toVar();
    const s: T = sdfAt(c);
    const surface: T = texture3DLoad(tex.sdfVelocity, c).xyz;
    // Within the hard boundary width, outside the solid: blend toward the surface velocity by
    // proximity x friction, then remove any remaining inward velocity relative to the surface.
    const near = s.w.greaterThanEqual(0).and(s.w.lessThan(FIRE.boundaryWidth));
    const blend = float(1).sub(s.w.div(FIRE.boundaryWidth)).mul(FIRE.friction);
    v.assign(select(near, v.add(surface.sub(v).mul(blend)), v));
    const inward = min(dot(v.sub(surface), s.xyz), 0);
    v.subAssign(select(near, s.xyz.mul(inward), vec3(0)));
    textureStore(tex.velocityA, c, select(s.w.lessThan(0), vec4(0), vec4(v, 0)));
  });

  // 7. Advect dye A into B with velocity A; dissipation, cooling, nearest-neighbour age; nothing inside a solid.
  const physicsSdfAtUvw = (uvw: T): T => texture3DLoad(tex.sdf, clampCoord(ivec3(floor(uvw.mul(vec3(...physics)))), physics));
  const advectDye = (src: THREE.Storage3DTexture, dst: THREE.Storage3DTexture) =>
    kernel(render, (id, c) => {
      const uvw: T = uvwOf(id, render).toVar();
      const s: T = physicsSdfAtUvw(uvw);
      // A backtrace that begins inside a collider starts from the point pushed out along the normal.
      If(s.w.lessThan(0), () => {
        uvw.assign(uvw.add(s.xyz.mul(abs(s.w)).div(world)));
      });
      const prev = uvw.sub(toUvw(texture3D(tex.velocityA, uvw).level(0).xyz).mul(dt));
      const d: T = texture3D(src, prev).level(0);
      const nearestAge = texture3DLoad(src, clampCoord(ivec3(floor(prev.mul(vec3(...render)))), render)).z;
      const density = d.x.mul(max(float(1).sub(dt.mul(FIRE.densityDissipation)), 0));
      const out = vec4(
        density,
        d.y.mul(max(float(1).sub(dt.mul(FIRE.cooling)), 0)),
        select(density.lessThanEqual(0.01), 0, nearestAge.add(dt)),
        d.w.mul(max(float(1).sub(dt.mul(FIRE.densityDissipation)), 0)),
      );
      textureStore(dst, c, select(s.w.lessThan(0), vec4(0), out));
    });

  // 8. Mesh-vertex emission: one invocation per vertex, reading dye A, overwriting dye B at its voxel.
  const vertexCount = emitterVertices.length / 3;
  const vertices = storage(new THREE.StorageBufferAttribute(emitterVertices, 3), 'vec3', vertexCount).toReadOnly();
  const inject = (src: THREE.Storage3DTexture, dst: THREE.Storage3DTexture) =>
    Fn(() => {
      const p: T = vertices.element(instanceIndex);
      const uvw = p.div(world).add(0.5);
      const c: T = ivec3(floor(uvw.mul(vec3(...render))));
      If(inGrid(c, render).and(physicsSdfAtUvw(uvw).w.greaterThanEqual(0)), () => {
        const old: T = texture3DLoad(src, c);
        const added = float((FIRE.emitDensity / 20) * g.emitMultiplier);
        const density = clamp(old.x.add(added), 0, 1);
        const fresh = clamp(added.div(max(density, 0.001)), 0, 1);
        const mass = old.w.add(added.mul(g.emitTintFactor));
        textureStore(dst, c, vec4(density, old.y.add(FIRE.emitTemperature * 0.05), old.z.mul(float(1).sub(fresh)), mass));
      });
    })().compute(vertexCount, [64]);

  const dyeSteps = (a: THREE.Storage3DTexture, b: THREE.Storage3DTexture) => ({
    velocity: advectVelocity(a),
    dye: advectDye(a, b),
    inject: inject(a, b),
  });
  return {
    time,
    resetPhysics,
    resetDye,
    curl,
    bake,
    vorticity,
    divergence,
    jacobiAB: jacobi(tex.pressureA, tex.pressureB),
    jacobiBA: jacobi(tex.pressureB, tex.pressureA),
    project,
    /** Indexed by parity: 0 while dyeA is dye A, 1 after a swap. */
    dyeSteps: [dyeSteps(tex.dyeA, tex.dyeB), dyeSteps(tex.dyeB, tex.dyeA)] as const,
    hasEmitter: vertexCount > 0,
  };
}
