import {
  array,
  dFdx,
  dFdy,
  emissive,
  Fn,
  float,
  fwidth,
  Loop,
  max,
  metalness,
  min,
  mix,
  mrt,
  mx_noise_float,
  normalize,
  normalView,
  positionLocal,
  positionWorld,
  select,
  smoothstep,
  sqrt,
  step as stepAt,
  transformNormalToView,
  vec2,
  vec3,
  vec4,
} from 'three/tsl';
import * as THREE from 'three/webgpu';
import { UNIFORM_RADIANCE } from '../../material-plate/page/build.js';
import { assignComponent, rgb } from '../../shared/page/material-causes.js';
import { type ChannelSpec, channelViews, deviceLimitFacts, drawCovered, packed, rgbView } from '../../shared/page/material-views.js';
import { hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';
import { MATERIAL_TERRAIN_FACTS } from '../facts.js';
import { GRASS_MOISTURE_RANGE, TERRAIN_IDENTITIES } from '../identities.js';

type N = THREE.Node<'float'>;
type V2 = THREE.Node<'vec2'>;

/**
 * The coupled terrain/coast set on one versioned field contract, all in metres:
 * elevation e(x, y), water-rest elevation w, water-column depth max(w - e, 0) Derived from them,
 * slope |grad e| from world-space central differences, signed coast distance (e - w) / slope,
 * moisture. Identity weights come only from these fields (filtered over their footprint), and
 * colour, roughness, normal, wetness and the semantic id all read those weights.
 */
export const buildMaterialTerrain: ArmBuilder<'material-terrain'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const size = graph.extentMeters / graph.metersPerWorldUnit;
  const metres = positionWorld.xy.mul(graph.metersPerWorldUnit);
  const H = graph.extentMeters * 0.05;
  const elevation = (q: V2): N => {
    const s = q.div(graph.extentMeters);
    return float(H)
      .mul(
        s.x
          .mul(1.6)
          .add(mx_noise_float(s.mul(3)).mul(0.12))
          .add(smoothstep(0.1, 0.35, s.x).mul(1.2)),
      )
      .add(graph.waterRestElevationMeters);
  };
  const e = elevation(metres);
  // Central differences of the elevation: one noise call in a loop over the four samples, not four inlined (SwiftShader's
  // compile time grows faster than the shader); every channel view's pipeline carries them.
  const delta = graph.extentMeters * 1e-3;
  const offsets = array([vec2(delta, 0), vec2(-delta, 0), vec2(0, delta), vec2(0, -delta)]);
  const gradient = Fn(() => {
    const centre = metres.toVar();
    const samples = vec4(0, 0, 0, 0).toVar();
    Loop(4, ({ i }) => assignComponent(samples, i, elevation(centre.add(offsets.element(i)))));
    return vec2(samples.x.sub(samples.y).div(2 * delta), samples.z.sub(samples.w).div(2 * delta));
  })() as unknown as V2;
  const [dx, dy] = [gradient.x, gradient.y];
  const slope = sqrt(dx.mul(dx).add(dy.mul(dy)));
  const w = float(graph.waterRestElevationMeters);
  const above = e.sub(w);
  const depth = max(above.negate(), 0);
  const moisture = mx_noise_float(metres.div(graph.extentMeters).mul(2).add(5)).mul(0.5).add(0.5);
  const coastDistance = above.div(max(slope, 1e-4));

  // Identity weights: thresholds on the contract's fields, each filtered over its own footprint.
  const step = (field: N, edge: number | N) => {
    const fw = fwidth(field);
    const e0 = typeof edge === 'number' ? float(edge) : edge;
    return smoothstep(e0.sub(fw), e0.add(fw), field);
  };
  /** Identity weights (grass, cliff, dry, wet, submerged sand, reef) from a height above the water line. */
  const x = metres.x;
  const [exFrom, exTo] = graph.reefExclusionMeters ?? [0, -1];
  const excluded = stepAt(exFrom, x).mul(stepAt(x, exTo));
  const weightsFrom = (a: N) => {
    const submerged = step(a.negate(), 0);
    const land = submerged.oneMinus();
    const reef = submerged.mul(step(max(a.negate(), 0), graph.reefDepthMeters));
    const wet = land.mul(step(a, graph.wetBandMeters).oneMinus());
    const dry = land.sub(wet).mul(step(a, graph.wetBandMeters + graph.beachBandMeters).oneMinus());
    const rest = land.sub(wet).sub(dry);
    const cliff = rest.mul(step(slope, graph.cliffSlope));
    // The hard semantic exclusion, applied after the filtered weights: excluded reef becomes submerged sand.
    const kept = reef.mul(excluded.oneMinus());
    return [rest.sub(cliff), cliff, dry, wet, submerged.sub(kept), kept];
  };
  const weights = weightsFrom(above);
  const land = weights.slice(0, 4).reduce((a, b) => a.add(b));

  let semanticId: N = float(0);
  let best: N = weights[0]!;
  weights.forEach((wi, i) => {
    if (i === 0) return;
    semanticId = select(wi.greaterThan(best), float(i), semanticId);
    best = max(best, wi);
  });
  const sum = <T extends N>(f: (i: number) => T) => weights.map((wi, i) => f(i).mul(wi)).reduce((a, b) => a.add(b));
  const bundle = (i: number) => TERRAIN_IDENTITIES[i]!;
  const [lo, hi] = GRASS_MOISTURE_RANGE;
  let colour = sum((i) => rgb(bundle(i).colour).mul(i === 0 ? moisture.mul(hi - lo).add(lo) : float(1)) as unknown as N);
  if (graph.shoreAlbedo === 'white-stripe') {
    // Known mistake: foam painted into the terrain albedo as a white stripe along the waterline.
    const stripe = land.mul(step(above, graph.wetBandMeters / 2).oneMinus());
    colour = colour.add(
      vec3(0.9, 0.9, 0.9)
        .sub(colour as unknown as THREE.Node<'vec3'>)
        .mul(stripe),
    ) as unknown as N;
  }
  // Roughness blends as alpha = roughness^2, then sqrt (seed); `linear` is the known mistake of blending roughness itself.
  let roughness =
    graph.roughnessBlend === 'linear' ? sum((i) => float(bundle(i).roughness)) : sqrt(sum((i) => float(bundle(i).roughness ** 2)));
  if (graph.roughnessSource === 'scalar') {
    // Known mistake: roughness as a scalar afterthought, not from the identities.
    roughness = float(0.5);
  } else if (graph.roughnessSource === 'own-noise') {
    // Known mistake: roughness modulated by its own noise, unrelated to the fields the other slots read.
    roughness = roughness.mul(mx_noise_float(metres.mul(0.7).add(17)).mul(0.3).add(1)).min(1);
  } else if (graph.roughnessSource === 'own-thresholds') {
    // Known mistake: roughness weights from thresholds of its own (the waterline raised by one wet band), so its transitions detach from colour and ids.
    const own = weightsFrom(above.sub(graph.wetBandMeters));
    roughness = sqrt(own.map((wi, i) => wi.mul(bundle(i).roughness ** 2)).reduce((x, y) => x.add(y)));
  }
  const normalStrength = sum((i) => float(bundle(i).normalStrength));
  let wetness = sum((i) => float(bundle(i).wetness));
  let waterDepth: N = depth;
  if (graph.coastSource === 'material-noise') {
    // Known mistake: the material invents its own coastline from local noise.
    const local = mx_noise_float(metres.div(graph.extentMeters).mul(9)).mul(H * 0.4);
    wetness = step(local.sub(above), 0);
    waterDepth = max(above.add(local).negate(), 0);
  }
  // The rasterized displaced surface's own facet normal, turned to face up (the target's y direction sets its sign).
  const facetCross = dFdy(positionWorld).cross(dFdx(positionWorld));
  const facet = normalize(facetCross.mul(facetCross.z.sign()));
  // Surface-gradient normal of the same scalar height.
  let [gx, gy] = [dx, dy];
  // Known mistake: the slope of the rasterized displaced surface in place of the field's.
  if (graph.normalSource === 'displaced-geometry') [gx, gy] = [facet.x.div(facet.z).negate(), facet.y.div(facet.z).negate()];
  let worldNormal = normalize(vec3(gx.mul(normalStrength).negate(), gy.mul(normalStrength).negate(), 1));
  // Terrain geometry owns the cliff's facets: on cliff rock the shading normal is the geometry's, not smoothed by the field.
  if (graph.cliffNormals === 'facets') worldNormal = normalize(mix(worldNormal, facet, weights[1]!));

  // Vertex displacement by the same elevation field, metre-valued height through metersPerWorldUnit
  // and the caster consumes the same local-space node.
  const displaced = positionLocal.add(vec3(0, 0, elevation(positionLocal.xy.mul(graph.metersPerWorldUnit)).div(graph.metersPerWorldUnit)));
  const material = new THREE.MeshStandardNodeMaterial();
  material.positionNode = displaced;
  material.castShadowPositionNode = graph.casterPosition === 'shared' ? displaced : positionLocal;
  // A single-sided plate casts from its lit face (the default shadow side of a front face is its back).
  material.shadowSide = THREE.DoubleSide;
  material.colorNode = colour;
  material.roughnessNode = roughness;
  material.metalnessNode = sum((i) => float(bundle(i).metalness));
  material.normalNode = transformNormalToView(worldNormal);
  material.envNode = UNIFORM_RADIANCE.mul(0.5);
  if (graph.seabed === 'cyan-emission') {
    // Known mistake: shallow water faked as cyan seabed emission instead of the water owner's transport.
    material.emissiveNode = vec3(0, 0.35, 0.4).mul(weights[4]!);
  }

  const plate = new THREE.Mesh(new THREE.PlaneGeometry(size, size, graph.displacementSegments, graph.displacementSegments), material);
  plate.castShadow = true;
  const scene = new THREE.Scene();
  scene.add(plate);
  scene.add(new THREE.DirectionalLight(0xffffff, 2).translateX(size * 0.3).translateZ(size));
  const camera = new THREE.OrthographicCamera(-size / 2, size / 2, size / 2, -size / 2, size * 0.1, size * 10);
  camera.position.set(0, 0, size);

  const hdr = hdrTarget(width, height, 'terrain-hdr');
  const caster = new THREE.MeshBasicNodeMaterial();
  const ch = (name: string, value: THREE.Node<'vec4'>): ChannelSpec => ({ name, role: `channel.${name}`, value });
  const views: ReadbackView[] = [
    {
      name: 'hdr',
      role: 'final-hdr',
      target: hdr,
      texelType: 'float16',
      draw: () => drawCovered(renderer, hdr, () => renderer.render(scene, camera)),
    },
    ...channelViews(
      renderer,
      scene,
      camera,
      [
        ch('semantic-id', packed(semanticId)),
        ch('colour', rgbView(colour as unknown as THREE.Node<'vec3'>)),
        ch('roughness', packed(roughness)),
        ch('normal', rgbView(normalView)),
        ch('wetness', packed(wetness)),
        // The emissive property of the lit material as lighting used it (the slot, not the graph's intent).
        ch('emission', rgbView(emissive)),
        // The field elevation and, beside it, the displaced surface's world height in metres.
        ch('elevation', packed(e, positionWorld.z.mul(graph.metersPerWorldUnit))),
        ch('water-depth', packed(waterDepth)),
        ch('coast-distance', packed(coastDistance)),
        // How far inside a transition (max over identities of min(w, 1 - w)), the reef weight, and the
        // metalness property as lighting used it.
        ch(
          'weight-probe',
          packed(
            weights.map((wi) => min(wi, wi.oneMinus())).reduce((a, b) => max(a, b)),
            weights[5]!,
            metalness,
          ),
        ),
      ],
      width,
      height,
    ),
    casterView(renderer, scene, camera, caster, packed(positionWorld.z.mul(graph.metersPerWorldUnit)), width, height),
  ];

  return {
    draw: views[0]!.draw,
    views,
    passes: () => [scenePass('forward', hdr)],
    nodeCounts: () => ({}),
    facts: {
      [MATERIAL_TERRAIN_FACTS.fieldVersion]: graph.fieldVersion,
      [MATERIAL_TERRAIN_FACTS.waterRestElevationM]: graph.waterRestElevationMeters,
      [MATERIAL_TERRAIN_FACTS.receivedShadowPositionSet]: material.receivedShadowPositionNode ? 1 : 0,
      'built.identity-count': TERRAIN_IDENTITIES.length,
      ...deviceLimitFacts(renderer),
    },
    dispose() {
      for (const v of views) v.target.dispose();
      material.dispose();
      caster.dispose();
      plate.geometry.dispose();
    },
  };
};

/**
 * The caster geometry as the renderer's shadow pass builds it: the scene drawn with a shadow-pass
 * override material, for which r185 substitutes each material's castShadowPositionNode (else its
 * positionNode), writing `value` (here the world height) through the MRT into `caster-height`.
 */
function casterView(
  renderer: THREE.WebGPURenderer,
  scene: THREE.Scene,
  camera: THREE.Camera,
  caster: THREE.MeshBasicNodeMaterial,
  value: THREE.Node<'vec4'>,
  width: number,
  height: number,
): ReadbackView {
  const name = 'caster-height';
  const target = hdrTarget(width, height, name);
  (caster as unknown as { isShadowPassMaterial: boolean }).isShadowPassMaterial = true;
  const outputs = mrt({ [name]: value });
  return {
    name,
    role: `channel.${name}`,
    target,
    texelType: 'float16',
    draw: () =>
      drawCovered(renderer, target, () => {
        const previous = renderer.getMRT();
        scene.overrideMaterial = caster;
        renderer.setMRT(outputs);
        try {
          renderer.render(scene, camera);
        } finally {
          renderer.setMRT(previous);
          scene.overrideMaterial = null;
        }
      }),
  };
}
