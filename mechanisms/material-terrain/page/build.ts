import * as THREE from 'three/webgpu';
import { float, fwidth, max, mx_noise_float, normalize, normalView, positionWorld, select, smoothstep, sqrt, transformNormalToView, vec2, vec3 } from 'three/tsl';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';
import { hdrTarget, scenePass } from '../../shared/page/targets.js';
import { rgb } from '../../shared/page/material-causes.js';
import { UNIFORM_RADIANCE } from '../../material-plate/page/build.js';
import { channelView, deviceLimitFacts, drawCovered, packed, rgbView } from '../../shared/page/material-views.js';
import { MATERIAL_TERRAIN_FACTS } from '../facts.js';

type N = THREE.Node<'float'>;
type V2 = THREE.Node<'vec2'>;

/** Authored response bundles, in semantic-id order; adjacent identities differ in colour and roughness. */
export const TERRAIN_IDENTITIES = [
  { id: 'grass', colour: [0.09, 0.16, 0.04], roughness: 0.8, wetness: 0, normalStrength: 1 },
  { id: 'cliff-rock', colour: [0.22, 0.2, 0.18], roughness: 0.6, wetness: 0, normalStrength: 1.6 },
  { id: 'dry-sand', colour: [0.55, 0.45, 0.3], roughness: 0.95, wetness: 0, normalStrength: 0.6 },
  { id: 'wet-sand', colour: [0.3, 0.24, 0.16], roughness: 0.3, wetness: 0.8, normalStrength: 0.4 },
  { id: 'submerged-sand', colour: [0.2, 0.17, 0.12], roughness: 0.5, wetness: 1, normalStrength: 0.3 },
  { id: 'reef', colour: [0.28, 0.12, 0.16], roughness: 0.75, wetness: 1, normalStrength: 1.2 },
] as const;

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
      .mul(s.x.mul(1.6).add(mx_noise_float(s.mul(3)).mul(0.12)).add(smoothstep(0.1, 0.35, s.x).mul(1.2)))
      .add(graph.waterRestElevationMeters);
  };
  const e = elevation(metres);
  const delta = graph.extentMeters * 1e-3;
  const dx = elevation(metres.add(vec2(delta, 0))).sub(elevation(metres.sub(vec2(delta, 0)))).div(2 * delta);
  const dy = elevation(metres.add(vec2(0, delta))).sub(elevation(metres.sub(vec2(0, delta)))).div(2 * delta);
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
  const submerged = step(above.negate(), 0);
  const land = submerged.oneMinus();
  const reef = submerged.mul(step(depth, graph.reefDepthMeters));
  const submergedSand = submerged.sub(reef);
  const wet = land.mul(step(above, graph.wetBandMeters).oneMinus());
  const dry = land.sub(wet).mul(step(above, graph.wetBandMeters + graph.beachBandMeters).oneMinus());
  const rest = land.sub(wet).sub(dry);
  const cliff = rest.mul(step(slope, graph.cliffSlope));
  const grass = rest.sub(cliff);
  const weights = [grass, cliff, dry, wet, submergedSand, reef];

  let semanticId: N = float(0);
  let best: N = weights[0]!;
  weights.forEach((wi, i) => {
    if (i === 0) return;
    semanticId = select(wi.greaterThan(best), float(i), semanticId);
    best = max(best, wi);
  });
  const sum = <T extends N>(f: (i: number) => T) => weights.map((wi, i) => f(i).mul(wi)).reduce((a, b) => a.add(b));
  const bundle = (i: number) => TERRAIN_IDENTITIES[i]!;
  const colour = sum((i) => rgb(bundle(i).colour).mul(i === 0 ? moisture.mul(0.2).add(0.9) : float(1)) as unknown as N);
  const roughness = sqrt(sum((i) => float(bundle(i).roughness ** 2)));
  const normalStrength = sum((i) => float(bundle(i).normalStrength));
  let wetness = sum((i) => float(bundle(i).wetness));
  let waterDepth: N = depth;
  if (graph.coastSource === 'material-noise') {
    // Known mistake: the material invents its own coastline from local noise.
    const local = mx_noise_float(metres.div(graph.extentMeters).mul(9)).mul(H * 0.4);
    wetness = step(local.sub(above), 0);
    waterDepth = max(above.add(local).negate(), 0);
  }
  const worldNormal = normalize(vec3(dx.mul(normalStrength).negate(), dy.mul(normalStrength).negate(), 1));

  const material = new THREE.MeshStandardNodeMaterial();
  material.colorNode = colour;
  material.roughnessNode = roughness;
  material.metalnessNode = float(0);
  material.normalNode = transformNormalToView(worldNormal);
  material.envNode = UNIFORM_RADIANCE.mul(0.5);

  const plate = new THREE.Mesh(new THREE.PlaneGeometry(size, size), material);
  const scene = new THREE.Scene();
  scene.add(plate);
  scene.add(new THREE.DirectionalLight(0xffffff, 2).translateX(size * 0.3).translateZ(size));
  const camera = new THREE.OrthographicCamera(-size / 2, size / 2, size / 2, -size / 2, size * 0.1, size * 10);
  camera.position.set(0, 0, size);

  const hdr = hdrTarget(width, height, 'terrain-hdr');
  const ch = (name: string, value: THREE.Node<'vec4'>) => channelView(renderer, name, `channel.${name}`, scene, camera, value, width, height);
  const views: ReadbackView[] = [
    { name: 'hdr', role: 'final-hdr', target: hdr, texelType: 'float16', draw: () => drawCovered(renderer, hdr, () => renderer.render(scene, camera)) },
    ch('semantic-id', packed(semanticId)),
    ch('colour', rgbView(colour as unknown as THREE.Node<'vec3'>)),
    ch('roughness', packed(roughness)),
    ch('normal', rgbView(normalView)),
    ch('wetness', packed(wetness)),
    ch('elevation', packed(e)),
    ch('water-depth', packed(waterDepth)),
    ch('coast-distance', packed(coastDistance)),
  ];

  return {
    draw: views[0]!.draw,
    views,
    passes: () => [scenePass('forward', hdr)],
    nodeCounts: () => ({}),
    facts: {
      [MATERIAL_TERRAIN_FACTS.fieldVersion]: graph.fieldVersion,
      [MATERIAL_TERRAIN_FACTS.waterRestElevationM]: graph.waterRestElevationMeters,
      'built.identity-count': TERRAIN_IDENTITIES.length,
      ...deviceLimitFacts(renderer),
    },
    dispose() {
      for (const v of views) v.target.dispose();
      material.dispose();
      plate.geometry.dispose();
    },
  };
};
