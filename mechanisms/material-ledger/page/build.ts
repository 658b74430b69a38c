import {
  abs,
  dFdx,
  dFdy,
  dot,
  float,
  floor,
  fract,
  int,
  luminance,
  normalize,
  normalLocal,
  positionLocal,
  pow,
  select,
  sin,
  step,
  texture,
  transformNormalToView,
  triplanarTexture,
  uv,
  vec2,
  vec3,
} from 'three/tsl';
import * as THREE from 'three/webgpu';
import { UNIFORM_RADIANCE } from '../../material-plate/page/build.js';
import {
  channelViews,
  deviceLimitFacts,
  drawCovered,
  packed,
  plateCamera,
  renderObjectOf,
  rgbView,
  sceneView,
} from '../../shared/page/material-views.js';
import { wrapDraws } from '../../shared/page/shared-draws.js';
import { hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';
import { materialSamples, wgslLedger } from '../../shared/wgsl-ledger.js';
import { MATERIAL_LEDGER_FACTS } from '../facts.js';

type V2 = THREE.Node<'vec2'>;
type V3 = THREE.Node<'vec3'>;
/** Explicit derivatives of the coordinates (textureSampleGrad), else the implicit ones. */
type Grad = [V2, V2];
/** A texture lookup at texture coordinates: one sample operation. */
type Lookup = (uvNode: V2, grad?: Grad) => THREE.Node<'vec4'>;
interface NodeBuilderState {
  fragmentShader: string | null;
  vertexShader: string | null;
  bindings: { bindings: { name: string; texture?: THREE.Texture }[] }[];
}

/**
 * A UV-less body (an icosphere whose uv attribute is removed), so projection is triplanar: three
 * axis projections of an sRGB colour texture and a NoColorSpace data texture (roughness, occlusion),
 * plus optionally a NoColorSpace normal texture, blended with w_i = |n_i|^k / sum |n_j|^k.
 * After a real render the page counts the sample operations and bindings in the fragment WGSL
 * three generated for this material, next to the declared ledger (projections x lookups x taps).
 */
export const buildMaterialLedger: ArmBuilder<'material-ledger'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  // Live bytes as three accounts them (renderer.info.memory.total: textures, attributes, uniform
  // buffers), from before this arm allocated anything to the most after each of its draws.
  const bytesBefore = renderer.info.memory.total;
  const trackLiveBytes = () => {
    const live = renderer.info.memory.total - bytesBefore;
    facts[MATERIAL_LEDGER_FACTS.peakLiveBytes] = Math.max(facts[MATERIAL_LEDGER_FACTS.peakLiveBytes] ?? 0, live);
  };
  const camera = plateCamera();
  const textures: THREE.Texture[] = [];
  const make = (colorSpace: string, texel: (x: number, y: number) => number[]) => {
    const size = 8;
    const bytes = new Uint8Array(size * size * 4);
    for (let y = 0; y < size; y++) for (let x = 0; x < size; x++) bytes.set(texel(x, y), (y * size + x) * 4);
    const t = new THREE.DataTexture(bytes, size, size, THREE.RGBAFormat, THREE.UnsignedByteType);
    t.colorSpace = colorSpace;
    t.wrapS = t.wrapT = THREE.RepeatWrapping;
    t.magFilter = THREE.LinearFilter;
    t.minFilter = THREE.LinearMipmapLinearFilter;
    t.generateMipmaps = true;
    t.needsUpdate = true;
    textures.push(t);
    return t;
  };
  const checker = (x: number, y: number) => (x + y) % 2;
  const colourTexel = (x: number, y: number) => (checker(x, y) ? [200, 150, 110, 255] : [90, 70, 60, 255]);
  const colourMap = make(THREE.SRGBColorSpace, colourTexel);
  const dataTexel = (x: number, y: number) => [checker(x, y) ? 160 : 110, (x * 37 + y * 11) % 256, 0, 255];
  const normalTexel = (x: number, y: number) => [128 + ((x % 3) - 1) * 20, 128 + ((y % 3) - 1) * 20, 255, 255];
  // The data and normal maps as their own textures, or (layout `array`) as layers 0 and 1 of one array texture.
  const withColour = graph.arrayLanes === 'with-colour';
  const layers =
    graph.textureLayout === 'array' ? layeredTexture([dataTexel, normalTexel, ...(withColour ? [colourTexel] : [])], textures) : undefined;
  const ownLookup =
    (map: THREE.Texture): Lookup =>
    (uvNode, grad) =>
      withGrad(texture(map, uvNode), grad);
  // Every material lookup through the graph's tiling and manual taps (the unrelated map of the known mistake too).
  const tiled = (lookup: Lookup): Lookup => hexTiled(anisoTapped(lookup, graph.anisoTaps), graph.tiling);
  const dataMap = tiled(layers ? layerLookup(layers, 0) : ownLookup(make(THREE.NoColorSpace, dataTexel)));
  const normalMap = tiled(layers ? layerLookup(layers, 1) : ownLookup(make(THREE.NoColorSpace, normalTexel)));
  const unrelated = make(THREE.NoColorSpace, (x, y) => [(x * 53 + y * 29) % 256, 0, 0, 255]);

  // Object-space triplanar coordinates in texture periods, blend weights w_i = |n_i|^k / sum |n_j|^k from the object normal.
  const scale = graph.metersPerWorldUnit / graph.textureScaleMeters;
  const p = positionLocal.mul(scale);
  const weightsOf = (k: number) => {
    const sharpened = pow(abs(normalLocal), vec3(k, k, k));
    return sharpened.div(sharpened.x.add(sharpened.y).add(sharpened.z));
  };
  const w = weightsOf(graph.sharpness);
  const planes = [p.yz, p.zx, p.xy];
  const triplanarWith = (lookup: Lookup, weights: THREE.Node<'vec3'>) => {
    const s = planes.map((uvNode) => lookup(uvNode));
    return s[0]!.mul(weights.x).add(s[1]!.mul(weights.y)).add(s[2]!.mul(weights.z));
  };
  const triplanar = (lookup: Lookup) => triplanarWith(lookup, w);

  // Known mistake `with-colour`: the sRGB colour map read from a NoColorSpace layer, so it is never decoded.
  const lit = triplanar(tiled(layers && withColour ? layerLookup(layers, 2) : ownLookup(colourMap))).rgb;
  const curve = gradingCurve();
  // Known mistake `in-material`: the grading curve sampled in the material's own pipeline.
  const colour = graph.grading === 'in-material' ? graded(lit, curve) : lit;
  const data = triplanar(dataMap);
  const material = new THREE.MeshStandardNodeMaterial();
  material.colorNode = colour;
  // Known mistake `per-channel`: roughness from its own unrelated texture, outside the declared ledger.
  material.roughnessNode = graph.channelTextures === 'shared' ? data.r : triplanar(tiled(ownLookup(unrelated))).r;
  material.metalnessNode = float(0);
  // The data texture's second channel is cavity occlusion: data drives two slots from one lookup.
  material.aoNode = data.g.mul(0.5).add(0.5);
  if (graph.normalTexture) {
    // Each projection's tangent-space offset swizzled onto its axes (whiteout-style), then to view space.
    const offset = (lookup: Lookup) => planes.map((uvNode) => lookup(uvNode).xy.mul(2).sub(1));
    const [ox, oy, oz] = offset(normalMap) as [THREE.Node<'vec2'>, THREE.Node<'vec2'>, THREE.Node<'vec2'>];
    const local = normalLocal
      .add(vec3(0, ox.x, ox.y).mul(w.x))
      .add(vec3(oy.y, 0, oy.x).mul(w.y))
      .add(vec3(oz.x, oz.y, 0).mul(w.z));
    material.normalNode = normalize(transformNormalToView(normalize(local))) as unknown as V3;
  }
  material.envNode = UNIFORM_RADIANCE;

  const geometry = new THREE.IcosahedronGeometry(graph.bodyRadius, 6);
  if (graph.uvAttribute === 'removed') geometry.deleteAttribute('uv');
  const body = new THREE.Mesh(geometry, material);
  const scene = new THREE.Scene();
  scene.add(body);
  scene.add(new THREE.DirectionalLight(0xffffff, 2).translateX(0.5).translateZ(1));

  // Every texture made here but the unrelated one is the material's own (bound only where sampled).
  const materialTextures = new Set<THREE.Texture>(textures.filter((t) => t !== unrelated || graph.channelTextures === 'per-channel'));
  const lookups = 2 + (graph.normalTexture ? 1 : 0);
  const taps = graph.anisoTaps * (graph.tiling === 'hex' ? HEX_CELLS : 1);
  const facts: Record<string, number> = {
    [MATERIAL_LEDGER_FACTS.projectionCount]: planes.length,
    [MATERIAL_LEDGER_FACTS.declaredTextureLookups]: lookups,
    [MATERIAL_LEDGER_FACTS.manualTaps]: taps,
    'built.declared-material-samples': materialSamples([{ projections: planes.length, lookups, taps }]),
    [MATERIAL_LEDGER_FACTS.geometryHasUv]: geometry.hasAttribute('uv') ? 1 : 0,
    ...deviceLimitFacts(renderer),
    ...vertexStageStorageLimits(renderer),
  };
  const hdr = hdrTarget(width, height, 'ledger-hdr');
  const draw = () =>
    drawCovered(renderer, hdr, () => {
      renderer.render(scene, camera);
      trackLiveBytes();
      // Count once, after the first real render: the pipeline does not change afterwards.
      if (MATERIAL_LEDGER_FACTS.wgslFragmentSampleOps in facts) return;
      const state = renderObjectOf(renderer, scene, camera, hdr, body).getNodeBuilderState() as unknown as NodeBuilderState;
      // Binding names of the material's own textures; the rest (e.g. r185's DFG LUT) belong to the renderer.
      const own = new Set(
        state.bindings.flatMap((g) =>
          g.bindings.filter((b) => b.texture !== undefined && materialTextures.has(b.texture)).map((b) => b.name),
        ),
      );
      facts['built.wgsl.fragment-post-textures'] = state.bindings.flatMap((g) => g.bindings).filter((b) => b.texture === curve).length;
      for (const [stage, code] of [
        ['fragment', state.fragmentShader],
        ['vertex', state.vertexShader],
      ] as const) {
        if (code === null) continue;
        const l = wgslLedger(code, own);
        facts[`built.wgsl.${stage}-sample-ops`] = l.sampleOps;
        facts[`built.wgsl.${stage}-material-sample-ops`] = l.ownSampleOps;
        facts[`built.wgsl.${stage}-sampled-textures`] = l.sampledTextures;
        facts[`built.wgsl.${stage}-material-sampled-textures`] = l.ownSampledTextures;
        facts[`built.wgsl.${stage}-samplers`] = l.samplers;
        facts[`built.wgsl.${stage}-storage-textures`] = l.storageTextures;
        facts[`built.wgsl.${stage}-storage-buffers`] = l.storageBuffers;
      }
    });

  // Channel views of the lit body: its blend weights, its object normal, and its colour projection at k = 1 next to
  // r185's triplanarTexture() (3 samples, weights |n| / sum |n|) on the same texture, coordinates and scale.
  const channels = channelViews(
    renderer,
    scene,
    camera,
    [
      { name: 'triplanar-weights', role: 'channel.triplanar-weights', value: packed(w.x, w.y, w.z) },
      { name: 'normal-local', role: 'channel.normal-local', value: rgbView(normalLocal) },
      { name: 'own-triplanar-k1', role: 'channel.own-triplanar-k1', value: rgbView(triplanarWith(ownLookup(colourMap), weightsOf(1)).rgb) },
      {
        name: 'r185-triplanar',
        role: 'reference.r185-triplanar-texture',
        value: rgbView(triplanarTexture(texture(colourMap), null, null, float(scale)).rgb),
      },
    ],
    width,
    height,
  );
  const tracked = (d: () => void) => () => {
    d();
    trackLiveBytes();
  };
  const views = [
    { name: 'hdr', role: 'final-hdr', target: hdr, texelType: 'float16' as const, draw },
    ...(graph.grading === 'post-pass' ? [gradingPass(renderer, hdr, curve, draw, facts)] : []),
    ...wrapDraws([...channels, fragmentCountView(renderer, geometry, material.side, camera, width, height)], tracked),
  ];

  return {
    draw,
    views,
    passes: () => [scenePass('forward', hdr)],
    nodeCounts: () => ({}),
    facts,
    dispose() {
      for (const v of views) v.target.dispose();
      material.dispose();
      geometry.dispose();
      for (const t of textures) t.dispose();
      curve.dispose();
    },
  };
};

/**
 * The vertex stage's own storage limits (WebGPU maxStorageBuffersInVertexStage /
 * maxStorageTexturesInVertexStage), which a compatibility-mode device may set to 0 while the
 * per-shader-stage aggregate stays 8; absent on a browser that does not expose them.
 */
function vertexStageStorageLimits(renderer: THREE.WebGPURenderer): Record<string, number> {
  const limits = (renderer.backend as unknown as { device?: GPUDevice }).device?.limits as unknown as Record<string, number> | undefined;
  const facts: Record<string, number> = {};
  for (const [key, name] of [
    [MATERIAL_LEDGER_FACTS.limitVertexStorageBuffers, 'maxStorageBuffersInVertexStage'],
    [MATERIAL_LEDGER_FACTS.limitVertexStorageTextures, 'maxStorageTexturesInVertexStage'],
  ] as const) {
    if (typeof limits?.[name] === 'number') facts[key] = limits[name];
  }
  return facts;
}

/** RGBA8 NoColorSpace layers of one 8 x 8 array texture, filtered and mipmapped like the separate maps. */
function layeredTexture(texels: ((x: number, y: number) => number[])[], textures: THREE.Texture[]): THREE.DataArrayTexture {
  const size = 8;
  const bytes = new Uint8Array(size * size * 4 * texels.length);
  texels.forEach((texel, layer) => {
    for (let y = 0; y < size; y++) for (let x = 0; x < size; x++) bytes.set(texel(x, y), ((layer * size + y) * size + x) * 4);
  });
  const t = new THREE.DataArrayTexture(bytes, size, size, texels.length);
  t.colorSpace = THREE.NoColorSpace;
  t.wrapS = t.wrapT = THREE.RepeatWrapping;
  t.magFilter = THREE.LinearFilter;
  t.minFilter = THREE.LinearMipmapLinearFilter;
  t.generateMipmaps = true;
  t.needsUpdate = true;
  textures.push(t);
  return t;
}

const layerLookup =
  (layers: THREE.DataArrayTexture, layer: number): Lookup =>
  (uvNode, grad) =>
    withGrad(texture(layers, uvNode).depth(int(layer)), grad);

/** Explicit derivatives when given: offset or tapped coordinates keep the footprint of the untiled ones. */
const withGrad = (sample: THREE.TextureNode, grad?: Grad): THREE.Node<'vec4'> => (grad ? sample.grad(grad[0], grad[1]) : sample);

/** Hex tiling blends three cells: three filtered samples per lookup. */
const HEX_CELLS = 3;

/**
 * Hex tiling (Mikkelsen 2022, JCGT 11(2), after Heitz and Neyret 2018): the coordinates on a
 * triangle grid skewed from the hexagon lattice, the three lattice vertices around the fragment
 * each a random offset of the texture, blended by the barycentric weights; every sample uses the
 * derivatives of the untiled coordinates so the offsets add no mip discontinuity.
 */
function hexTiled(lookup: Lookup, tiling: 'plain' | 'hex'): Lookup {
  if (tiling === 'plain') return lookup;
  return (uvNode) => {
    const grad: Grad = [dFdx(uvNode), dFdy(uvNode)];
    const st = uvNode.mul(2 * Math.sqrt(3));
    const skewed = vec2(st.x.sub(st.y.mul(0.57735027)), st.y.mul(1.15470054));
    const base = floor(skewed);
    const f = fract(skewed);
    const z = float(1).sub(f.x).sub(f.y);
    const s = step(float(0), z.negate());
    const s2 = s.mul(2).sub(1);
    const cells: [V2, THREE.Node<'float'>][] = [
      [base.add(vec2(s, s)), z.negate().mul(s2)],
      [base.add(vec2(s, s.oneMinus())), s.sub(f.y.mul(s2))],
      [base.add(vec2(s.oneMinus(), s)), s.sub(f.x.mul(s2))],
    ];
    const offset = (v: V2) => fract(sin(vec2(dot(v, vec2(127.1, 311.7)), dot(v, vec2(269.5, 183.3)))).mul(43758.5453));
    const [first, ...rest] = cells.map(([vertex, weight]) => lookup(uvNode.add(offset(vertex)), grad).mul(weight));
    return rest.reduce((sum, v) => sum.add(v), first!);
  };
}

/**
 * Manual anisotropic filtering: `taps` samples spread evenly along the footprint's major axis (the
 * longer of the coordinate derivatives), each filtered with the minor axis as both derivatives, so
 * its mip level follows the short side of the footprint instead of the long one.
 */
function anisoTapped(lookup: Lookup, taps: number): Lookup {
  if (taps === 1) return lookup;
  return (uvNode, grad) => {
    const [dx, dy] = grad ?? [dFdx(uvNode), dFdy(uvNode)];
    const xMajor = dot(dx, dx).greaterThan(dot(dy, dy));
    const major = select(xMajor, dx, dy);
    const minor = select(xMajor, dy, dx);
    const samples = Array.from({ length: taps }, (_, i) => lookup(uvNode.add(major.mul((i + 0.5) / taps - 0.5)), [minor, minor]));
    return samples
      .slice(1)
      .reduce((sum, v) => sum.add(v), samples[0]!)
      .div(taps);
  };
}

/**
 * Fragments rasterized per pixel: the body's geometry with the material's face culling, no depth
 * test, each fragment adding 1 (additive blending into a cleared half-float target): the frame
 * record's overdraw, exact as long as the count stays below 2048.
 */
function fragmentCountView(
  renderer: THREE.WebGPURenderer,
  geometry: THREE.BufferGeometry,
  side: THREE.Side,
  camera: THREE.Camera,
  width: number,
  height: number,
): ReadbackView {
  const counter = new THREE.MeshBasicNodeMaterial({ side, transparent: true, depthTest: false, depthWrite: false });
  counter.blending = THREE.AdditiveBlending;
  counter.colorNode = vec3(1, 1, 1);
  const scene = new THREE.Scene();
  scene.add(new THREE.Mesh(geometry, counter));
  return sceneView(renderer, 'fragment-count', 'channel.fragment-count', scene, camera, width, height);
}

/** A 16 x 1 NoColorSpace grading curve (a gentle S on luminance), linearly filtered, clamped. */
function gradingCurve(): THREE.DataTexture {
  const size = 16;
  const bytes = new Uint8Array(size * 4);
  for (let i = 0; i < size; i++) {
    const x = i / (size - 1);
    bytes.set([Math.round(255 * (0.6 + 0.8 * x * x * (3 - 2 * x)) * 0.5), 0, 0, 255], i * 4);
  }
  const t = new THREE.DataTexture(bytes, size, 1, THREE.RGBAFormat, THREE.UnsignedByteType);
  t.colorSpace = THREE.NoColorSpace;
  t.magFilter = t.minFilter = THREE.LinearFilter;
  t.needsUpdate = true;
  return t;
}

/** Colour scaled by the curve at its luminance: one sample of the curve. */
const graded = (colour: V3, curve: THREE.Texture): V3 => colour.mul(texture(curve, vec2(luminance(colour), 0.5)).r.mul(2));

/**
 * The grading as a sibling post pass: a full-view quad whose own material samples the scene colour
 * and the curve, rendered after the scene into its own target. After its first render the page
 * counts the post pipeline's fragment WGSL: its sample operations on those two textures and its
 * sampled-texture bindings, the post pass's own ledger.
 */
function gradingPass(
  renderer: THREE.WebGPURenderer,
  hdr: THREE.RenderTarget,
  curve: THREE.Texture,
  drawScene: () => void,
  facts: Record<string, number>,
): ReadbackView {
  const post = new THREE.MeshBasicNodeMaterial();
  post.colorNode = graded(texture(hdr.texture, uv()).rgb, curve);
  const quad = new THREE.Mesh(new THREE.PlaneGeometry(2, 2), post);
  const scene = new THREE.Scene();
  scene.add(quad);
  const camera = plateCamera();
  const target = hdrTarget(hdr.width, hdr.height, 'ledger-graded');
  return {
    name: 'graded',
    role: 'post.grading',
    target,
    texelType: 'float16',
    draw: () => {
      drawScene();
      drawCovered(renderer, target, () => renderer.render(scene, camera));
      if ('built.wgsl.post-sample-ops' in facts) return;
      const state = renderObjectOf(renderer, scene, camera, target, quad).getNodeBuilderState() as unknown as NodeBuilderState;
      const own = new Set(
        state.bindings.flatMap((g) => g.bindings.filter((b) => b.texture === hdr.texture || b.texture === curve).map((b) => b.name)),
      );
      if (state.fragmentShader === null) return;
      const l = wgslLedger(state.fragmentShader, own);
      facts['built.wgsl.post-sample-ops'] = l.ownSampleOps;
      facts['built.wgsl.post-sampled-textures'] = l.sampledTextures;
    },
  };
}
