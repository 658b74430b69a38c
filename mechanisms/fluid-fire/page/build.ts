import { bloom } from 'three/addons/tsl/display/BloomNode.js';
import * as TSLTyped from 'three/tsl';
import * as THREE from 'three/webgpu';
import { describeTarget, hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';
import { FLUID_FIRE_FACTS } from '../facts.js';
import { atlasLayout, EMISSION_PROBE, fluidTextures, gridDims, type Vec3 } from '../grid.js';
import {
  computeWgsl,
  constantLoopBounds,
  type Dispatch,
  fragmentWgslOfDraw,
  guardBounds,
  recordDispatches,
  workgroupSize,
} from './dispatches.js';
import { type FluidTextures, fluidKernels, storage3d, texture3DLoad } from './kernels.js';

// biome-ignore lint/suspicious/noExplicitAny: TSL nodes change width through loads, swizzles and selects that @types/three cannot follow
type T = any;
/** The TSL builders, untyped here for the same reason. */
const {
  Fn,
  If,
  Loop,
  clamp,
  color,
  dot,
  exp,
  float,
  floor,
  fract,
  int,
  ivec3,
  max,
  min,
  mix,
  perspectiveDepthToViewZ,
  screenCoordinate,
  screenUV,
  select,
  smoothstep,
  texture,
  texture3D,
  uniform,
  vec3,
  vec4,
}: T = TSLTyped;

const KEYS: Record<string, keyof FluidTextures> = {
  'curl-noise': 'curl',
  'velocity-a': 'velocityA',
  'velocity-b': 'velocityB',
  'dye-a': 'dyeA',
  'dye-b': 'dyeB',
  divergence: 'divergence',
  'pressure-a': 'pressureA',
  'pressure-b': 'pressureB',
  vorticity: 'vorticity',
  sdf: 'sdf',
  'sdf-velocity': 'sdfVelocity',
};

/** z-slices of a 3D texture laid out as tiles in one float32 target: tile t holds slice z = t. */
function atlasView(
  renderer: THREE.WebGPURenderer,
  name: string,
  role: string,
  texture: THREE.Storage3DTexture,
  dims: Vec3,
): ReadbackView & { node: T; dispose(): void } {
  const { tilesX, tilesY } = atlasLayout(dims);
  const coord: T = ivec3(0).toVar();
  const node: T = texture3DLoad(texture, coord);
  const tiles = Fn(() => {
    const px: T = int(floor(screenCoordinate.x));
    const py: T = int(floor(screenCoordinate.y));
    const z = py.div(dims[1]).mul(tilesX).add(px.div(dims[0]));
    const out: T = vec4(0).toVar();
    If(z.lessThan(dims[2]), () => {
      coord.assign(ivec3(px.mod(dims[0]), py.mod(dims[1]), z));
      out.assign(node);
    });
    return out;
  })();
  return { ...nodeView(renderer, name, role, dims[0] * tilesX, dims[1] * tilesY, tiles), node };
}

/** Interleaved-gradient noise at a pixel plus frameId * 0.118033988749895, fractional part: the seed's ray offset. */
export const raymarchJitter = (pixel: T, frameId: T): T =>
  fract(fract(float(52.9829189).mul(fract(pixel.x.mul(0.06711056).add(pixel.y.mul(0.00583715))))).add(frameId.mul(0.118033988749895)));

/**
 * The seed's emission per unit length from a dye sample: palette(T / 10) x (T^3 x 14.78 + 1) x
 * density^1.5 x mix(1, exp(-2 density^1.5), smoothstep(0.2, 0, T)), replaced by its length times
 * the special colour where colour mass exceeds 0.1. Hex colours are sRGB, converted to linear.
 */
export const fireEmission = (density: T, temperatureIn: T, mass: T): T => {
  const crisp = max(density, 0).pow(1.5);
  const temperature = max(temperatureIn, 0);
  const radiance = temperature.pow(3).mul(14.78).add(1);
  const absorption = mix(float(1), exp(crisp.mul(-2)), smoothstep(0.2, 0, temperature));
  const tn = temperature.div(10);
  const palette = mix(
    mix(mix(vec3(0), color(0xff5900), smoothstep(0.01, 0.1, tn)), color(0xffff6c), smoothstep(0.3, 0.5, tn)),
    color(0xffffff),
    smoothstep(0.7, 0.8, tn),
  );
  const ordinary = palette.mul(radiance).mul(crisp).mul(absorption);
  return select(mass.greaterThan(0.1), color(0x00ffff).mul(ordinary.length()), ordinary);
};

/** A float32 view of a fullscreen node over its own pixels. */
function nodeView(
  renderer: THREE.WebGPURenderer,
  name: string,
  role: string,
  width: number,
  height: number,
  node: T,
): ReadbackView & { dispose(): void } {
  const target = new THREE.RenderTarget(width, height, { type: THREE.FloatType, depthBuffer: false });
  target.texture.name = `fluid-${name}`;
  const material = new THREE.NodeMaterial();
  material.fragmentNode = node;
  const quad = new THREE.QuadMesh(material);
  return {
    name,
    role,
    target,
    texelType: 'float32',
    draw: () => {
      renderer.setRenderTarget(target);
      quad.render(renderer);
    },
    dispose: () => {
      target.dispose();
      material.dispose();
    },
  };
}

/** fireEmission over the probe grid (pixel (i, j): T = 12 (i + 0.5) / 48, density (j mod 8 + 0.5) / 8, mass 0 or 0.2). */
function emissionProbe(renderer: THREE.WebGPURenderer) {
  const { width, rows, maxTemperature, specialMass } = EMISSION_PROBE;
  const px: T = floor(screenCoordinate.x);
  const py: T = floor(screenCoordinate.y);
  const temperature = px.add(0.5).div(width).mul(maxTemperature);
  const density = py.mod(rows).add(0.5).div(rows);
  const mass = select(py.lessThan(rows), float(0), float(specialMass));
  return nodeView(
    renderer,
    'emission-probe',
    'diagnostic.emission-probe',
    width,
    rows * 2,
    vec4(fireEmission(density, temperature, mass), 1),
  );
}

/** raymarchJitter at every pixel of a 32 x 32 view for frame ids 0, 1, 2 and 3 (RGBA). */
const jitterProbe = (renderer: THREE.WebGPURenderer) =>
  nodeView(
    renderer,
    'jitter-probe',
    'diagnostic.jitter-probe',
    32,
    32,
    vec4(...[0, 1, 2, 3].map((f) => raymarchJitter(screenCoordinate, float(f)))),
  );

/** The bloom over the raw volume; after each draw, `facts` gets the BloomNode's own uniforms and its bright target's size. */
function bloomView(
  renderer: THREE.WebGPURenderer,
  hdr: THREE.RenderTarget,
  size: readonly [number, number],
  facts: Record<string, number>,
): ReadbackView & { dispose(): void } {
  const source = texture(hdr.texture);
  const glow = bloom(source, 0.01, 0.1, 13);
  glow.setResolutionScale(0.5);
  const pipeline = new THREE.RenderPipeline(renderer, source.add(glow));
  pipeline.outputColorTransform = false;
  const target = hdrTarget(size[0], size[1], 'fluid-bloom');
  return {
    name: 'hdr-bloom',
    role: 'final-hdr',
    target,
    texelType: 'float16',
    draw: () => {
      renderer.setRenderTarget(target);
      pipeline.render();
      const bright = (glow as unknown as { _renderTargetBright: THREE.RenderTarget })._renderTargetBright;
      facts['built.fluid.bloom.strength'] = glow.strength.value as number;
      facts['built.fluid.bloom.radius'] = glow.radius.value as number;
      facts['built.fluid.bloom.threshold'] = glow.threshold.value as number;
      facts['built.fluid.bloom.bright-width'] = bright.width;
      facts['built.fluid.bloom.bright-height'] = bright.height;
    },
    dispose: () => {
      pipeline.dispose();
      target.dispose();
    },
  };
}

/**
 * The seed's bounded fluid fire: 11 owned 3D textures, 4x4x4 kernels, and per step the fixed
 * schedule (vorticity, velocity advection with forces, divergence, alternating Jacobi, projection,
 * dye advection, mesh-vertex injection, dye swap). Each frame resets and runs `steps` steps, so
 * every frame computes the same state; then a 22-step raymarch of the dye at the volume scale.
 */
export const buildFluidFire: ArmBuilder<'fluid-fire'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const physics = gridDims(graph.worldSize, graph.physicsVoxels);
  const render = gridDims(graph.worldSize, graph.renderVoxels);
  const ledger = fluidTextures(physics, render, graph.curlSize);
  const tex = Object.fromEntries(ledger.map((t) => [KEYS[t.name]!, storage3d(t.dims, t.format, t.name)])) as unknown as FluidTextures;
  const emitter = graph.scenario === 'fire' ? new THREE.IcosahedronGeometry(graph.emitterRadius, 2) : null;
  const vertices = new Float32Array(emitter ? (emitter.getAttribute('position').array as Float32Array) : []);
  for (let i = 0; i < vertices.length; i += 3) for (let a = 0; a < 3; a++) vertices[i + a]! += graph.emitterCenter[a]!;
  const k = fluidKernels(graph, tex, physics, render, vertices);

  let parity = 0;
  const simulate = () => {
    parity = 0;
    renderer.compute([k.resetPhysics, k.resetDye, k.bake]);
    for (let s = 0; s < graph.steps; s++) {
      k.time.value = graph.startSeconds + s * graph.stepSeconds;
      const d = k.dyeSteps[parity]!;
      const jacobi = Array.from({ length: graph.jacobiIterations }, (_, i) => (i % 2 === 0 ? k.jacobiAB : k.jacobiBA));
      renderer.compute([k.vorticity, d.velocity, k.divergence, ...jacobi, k.project, d.dye, ...(k.hasEmitter ? [d.inject] : [])]);
      parity ^= 1;
    }
  };
  // The first frame's dispatches (the reset and bake, then the first step) are read from the GPU
  // encoder with each kernel's generated WGSL: workgroup size, workgroup counts, grid guard, order.
  const curlDispatches = recordDispatches(renderer, () => renderer.compute(k.curl));
  let firstFrame: Dispatch[] | null = null;

  // The raymarch and the dye views read whichever texture is dye A now.
  const dyeNow = texture3D(tex.dyeA);
  const syncDye = () => {
    const a = parity === 0 ? tex.dyeA : tex.dyeB;
    dyeNow.value = a;
    atlases.at(-1)!.node.value = a;
  };

  const camera = new THREE.PerspectiveCamera(50, width / height, 0.1, 100);
  camera.position.set(0, 0, Math.max(...graph.worldSize) * 1.6);
  camera.lookAt(0, 0, 0);
  camera.updateMatrixWorld();
  const invView = uniform(camera.matrixWorld);
  const invProjection = uniform(camera.projectionMatrixInverse);
  const half = vec3(...graph.worldSize).mul(0.5);
  const size = [Math.max(1, Math.round(width * graph.volumeScale)), Math.max(1, Math.round(height * graph.volumeScale))] as const;

  // The opaque scene (the occluder, lit) with its depth: the volume composites over it and stops at it.
  const scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 0.6));
  const occluder = new THREE.Mesh(
    new THREE.BoxGeometry(...(graph.occluderHalfExtents.map((h) => h * 2) as [number, number, number])),
    new THREE.MeshStandardNodeMaterial({ color: 0x606870, roughness: 0.8 }),
  );
  occluder.position.set(...graph.occluderCenter);
  occluder.visible = graph.occluder;
  scene.add(occluder);
  const sceneTarget = new THREE.RenderTarget(size[0], size[1], {
    type: THREE.HalfFloatType,
    depthTexture: new THREE.DepthTexture(size[0], size[1]),
  });
  sceneTarget.texture.name = 'fluid-scene';
  const useDepth = uniform(1);
  const withScene = uniform(1);
  const rayMaterial = new THREE.NodeMaterial();
  rayMaterial.fragmentNode = Fn(() => {
    const ndc = vec4(screenUV.x.mul(2).sub(1), float(1).sub(screenUV.y.mul(2)), 1, 1);
    const viewDir: T = invProjection.mul(ndc);
    const dir: T = invView.mul(vec4(viewDir.xyz.div(viewDir.w), 0)).xyz.normalize();
    const origin: T = vec3(camera.position.x, camera.position.y, camera.position.z);
    const t0 = half.negate().sub(origin).div(dir);
    const t1 = half.sub(origin).div(dir);
    const near = max(max(min(t0.x, t1.x), min(t0.y, t1.y)), min(t0.z, t1.z)).max(0);
    // Scene depth -> distance along this ray; the march never passes opaque geometry.
    const viewZ = perspectiveDepthToViewZ(texture(sceneTarget.depthTexture!, screenUV).x, camera.near, camera.far);
    const forward = vec3(0, 0, -1);
    const sceneT = viewZ.negate().div(max(dot(dir, forward), 1e-4));
    const far = min(min(min(max(t0.x, t1.x), max(t0.y, t1.y)), max(t0.z, t1.z)), select(useDepth.greaterThan(0), sceneT, float(1e9)));
    const colour: T = vec3(0).toVar();
    If(far.greaterThan(near), () => {
      const stepLength = far.sub(near).div(graph.raymarchSteps);
      // Every frame marches as frame 0, so the frames the harness samples are the same image.
      const jitter = raymarchJitter(screenCoordinate, float(0));
      Loop(graph.raymarchSteps, ({ i }: { i: T }) => {
        const p = origin.add(dir.mul(near.add(float(i).add(jitter).mul(stepLength))));
        const dye: T = dyeNow.sample(p.div(vec3(...graph.worldSize)).add(0.5)).level(0);
        colour.addAssign(fireEmission(dye.x, dye.y, dye.w).mul(stepLength));
      });
    });
    const under = texture(sceneTarget.texture, screenUV);
    return vec4(clamp(colour.add(under.rgb.mul(withScene)), 0, 60000), select(withScene.greaterThan(0), float(1), under.a));
  })();
  const rayQuad = new THREE.QuadMesh(rayMaterial);
  const hdr = hdrTarget(size[0], size[1], 'fluid-hdr');
  const march = (target: THREE.RenderTarget, depth: number, sceneColour: number) => {
    useDepth.value = depth;
    withScene.value = sceneColour;
    renderer.setRenderTarget(target);
    rayQuad.render(renderer);
  };
  const draw = () => {
    if (firstFrame) simulate();
    else firstFrame = recordDispatches(renderer, simulate);
    syncDye();
    renderer.setClearColor(0x000000, 0);
    renderer.setRenderTarget(sceneTarget);
    renderer.render(scene, camera);
    if (FLUID_FIRE_FACTS.raymarchLoops in facts) return march(hdr, 1, 1);
    // The loops of the raymarch as three generated its fragment shader for the render object it drew.
    const bounds = constantLoopBounds(fragmentWgslOfDraw(renderer, rayQuad, () => march(hdr, 1, 1)) ?? '');
    facts[FLUID_FIRE_FACTS.raymarchLoops] = bounds.length;
    if (bounds.length) facts[FLUID_FIRE_FACTS.raymarchLoopBound] = bounds[0]!;
  };
  // Emission only (alpha = occluder coverage), with and without the depth test: what the occluder hides.
  const emissionView = (name: string, depth: number): ReadbackView & { dispose(): void } => {
    const target = hdrTarget(size[0], size[1], `fluid-${name}`);
    return {
      name,
      role: `diagnostic.${name}`,
      target,
      texelType: 'float16',
      draw: () => march(target, depth, 0),
      dispose: () => target.dispose(),
    };
  };
  const emissions = graph.occluder ? [emissionView('emission-occluded', 1), emissionView('emission-unoccluded', 0)] : [];

  // With the bloom feature: the seed's half-resolution bloom (strength 0.01, radius 0.1, HDR threshold 13) over the raw volume.
  const bloomFacts: Record<string, number> = {};
  const bloomed = arm.features.includes('bloom') ? bloomView(renderer, hdr, size, bloomFacts) : null;

  const probes = [emissionProbe(renderer), jitterProbe(renderer)];
  const atlases = [
    atlasView(renderer, 'velocity-b', 'field.velocity-before-projection', tex.velocityB, physics),
    atlasView(renderer, 'velocity-a', 'field.velocity-after-projection', tex.velocityA, physics),
    atlasView(renderer, 'divergence', 'field.divergence-of-velocity-b', tex.divergence, physics),
    atlasView(renderer, 'pressure-a', 'field.pressure-a', tex.pressureA, physics),
    atlasView(renderer, 'pressure-b', 'field.pressure-b', tex.pressureB, physics),
    atlasView(renderer, 'sdf', 'field.sdf-normal-distance', tex.sdf, physics),
    ...(graph.cpuReference
      ? [
          atlasView(renderer, 'curl-noise', 'field.curl-noise', tex.curl, [graph.curlSize, graph.curlSize, graph.curlSize]),
          atlasView(renderer, 'vorticity', 'field.vorticity', tex.vorticity, physics),
          atlasView(renderer, 'sdf-velocity', 'field.sdf-surface-velocity', tex.sdfVelocity, physics),
        ]
      : []),
    atlasView(renderer, 'dye', 'field.dye-density-temperature-age-mass', tex.dyeA, render),
  ];
  const bytesPerTexel = (t: THREE.Storage3DTexture) => (t.type === THREE.FloatType ? 4 : 2) * (t.format === THREE.RedFormat ? 1 : 4);
  // One object: the bloom view writes its facts into it when it draws, after build returns it.
  const facts: Record<string, number> = Object.assign(bloomFacts, {
    [FLUID_FIRE_FACTS.fluidTextures]: Object.keys(tex).length,
    'built.fluid.emitter-vertices': vertices.length / 3,
    'built.fluid.workgroup-size': 4,
  });
  for (const [grid, t] of [
    [FLUID_FIRE_FACTS.physicsGrid, tex.velocityA],
    [FLUID_FIRE_FACTS.renderGrid, tex.dyeA],
  ] as const) {
    const { width: x, height: y, depth: z } = t.image as { width: number; height: number; depth: number };
    [x, y, z].forEach((v, a) => (facts[`${grid}${'xyz'[a]}`] = v));
  }
  for (const t of Object.values(tex))
    facts[`built.fluid.texture.${t.name}.bytes`] = bytesPerTexel(t) * t.image.width * t.image.height * t.image.depth;
  // Kernel codes: the seed's schedule step each compute entry performs (0: the curl precompute, 10: this page's reset).
  const codes = new Map<unknown, number>([
    [k.curl, 0],
    [k.resetPhysics, 10],
    [k.resetDye, 10],
    [k.bake, 1],
    [k.vorticity, 2],
    [k.divergence, 4],
    [k.jacobiAB, 5],
    [k.jacobiBA, 5],
    [k.project, 6],
    ...k.dyeSteps.flatMap((d): [unknown, number][] => [
      [d.velocity, 3],
      [d.dye, 7],
      [d.inject, 8],
    ]),
  ]);
  /** The curl dispatch and the first frame's up to its second step: kernel code, counts, WGSL workgroup size and guard. */
  const dispatchFacts = () => {
    const all = [...curlDispatches, ...(firstFrame ?? [])];
    const secondStep = all.findIndex((d, i) => codes.get(d.node) === 2 && all.slice(0, i).some((e) => codes.get(e.node) === 2));
    const recorded = secondStep < 0 ? all : all.slice(0, secondStep);
    facts['built.fluid.dispatches'] = recorded.length;
    recorded.forEach((d, i) => {
      const wgsl = computeWgsl(renderer, d.node);
      const put = (what: string, v: readonly number[]) => v.forEach((x, a) => (facts[`built.fluid.dispatch.${i}.${what}-${'xyz'[a]}`] = x));
      facts[`built.fluid.dispatch.${i}.kernel`] = codes.get(d.node) ?? -1;
      put('groups', d.groups);
      put('workgroup', workgroupSize(wgsl));
      put('guard', guardBounds(wgsl));
    });
  };

  return {
    draw: () => {
      const first = !firstFrame;
      draw();
      if (first) dispatchFacts();
    },
    views: [
      { name: 'hdr', role: 'final-hdr-no-bloom', target: hdr, texelType: 'float16', draw: () => undefined },
      ...(bloomed ? [bloomed] : []),
      ...emissions,
      ...probes,
      ...atlases,
    ],
    passes: () => [
      scenePass('fluid-scene', sceneTarget),
      { name: 'fluid-raymarch', kind: 'fullscreen', attachments: describeTarget(hdr, () => ['output']) },
    ],
    nodeCounts: () => ({}),
    facts,
    dispose() {
      for (const t of Object.values(tex)) t.dispose();
      for (const a of [...atlases, ...emissions, ...probes, ...(bloomed ? [bloomed] : [])]) a.dispose();
      hdr.dispose();
      sceneTarget.dispose();
      occluder.geometry.dispose();
      rayMaterial.dispose();
      emitter?.dispose();
    },
  };
};
