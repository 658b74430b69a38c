import { float, normalView, positionViewDirection, pow, vec3 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { UNIFORM_RADIANCE } from '../../material-plate/page/build.js';
import { BUILT_FACTS } from '../../shared/facts.js';
import { BUNDLES, rgb } from '../../shared/page/material-causes.js';
import { deviceLimitFacts, plateCamera, sceneView } from '../../shared/page/material-views.js';
import { scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';
import { MATERIAL_PROBE_FACTS } from '../facts.js';

/**
 * Fresnel and energy probes under uniform radiance 1 (a non-texture envNode, no lights):
 * - mirror plates: black dielectrics of the probe and water ior, black and white conductors, a
 *   clearcoat over a base that reflects nothing, and the gold conductor bundle. Every reflection is
 *   F0*A + F90*B with the same A, B at equal roughness and N.V, so F0 = (L - L_black)/(L_white - L_black);
 * - the same clearcoat and water plates at a grazing view (the seed's water-film mismatch);
 * - white furnace spheres (albedo 1, dielectric and conductor, per roughness), every N.V from 1 to 0.
 * The colour slot of the gold and furnace materials goes through the same function the identity
 * plate uses, so a Fresnel lobe multiplied into colorNode (known mistake) reaches these probes.
 */
export const buildMaterialProbe: ArmBuilder<'material-probe'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const camera = plateCamera();
  const plate = new THREE.PlaneGeometry(2, 2);
  const materials: THREE.Material[] = [];
  const views: ReadbackView[] = [];

  const colourSlot = (c: THREE.Node<'vec3'>): THREE.Node<'vec3'> =>
    graph.colorFresnel === 'multiplied'
      ? c.mul(
          float(0.04)
            .add(float(0.96).mul(pow(float(1).sub(normalView.dot(positionViewDirection).clamp(0, 1)), 5)))
            .add(1),
        )
      : c;

  const probe = (
    name: string,
    role: string,
    params: THREE.MeshPhysicalNodeMaterialParameters,
    angleDeg: number,
    colour?: THREE.Node<'vec3'>,
  ) => {
    const material = new THREE.MeshPhysicalNodeMaterial({ roughness: graph.probeRoughness, ...params });
    if (colour) material.colorNode = colour;
    material.envNode = UNIFORM_RADIANCE;
    materials.push(material);
    const mesh = new THREE.Mesh(plate, material);
    mesh.rotation.x = -THREE.MathUtils.degToRad(angleDeg);
    const scene = new THREE.Scene();
    scene.add(mesh);
    views.push(sceneView(renderer, name, role, scene, camera, width, height));
    return material;
  };
  const black = new THREE.Color(0, 0, 0);
  const white = new THREE.Color(1, 1, 1);

  const glass = probe('f0-dielectric', 'probe.dielectric', { color: black, metalness: 0, ior: graph.ior }, graph.viewAngleDeg);
  const water = probe('f0-water', 'probe.water', { color: black, metalness: 0, ior: graph.waterIor }, graph.viewAngleDeg);
  probe('f0-conductor-black', 'probe.conductor-black', { color: black, metalness: 1 }, graph.viewAngleDeg);
  probe('f0-conductor-white', 'probe.conductor-white', { color: white, metalness: 1 }, graph.viewAngleDeg);
  const gold = BUNDLES['antique-gold'].metal;
  probe('conductor-gold', 'probe.conductor-gold', { metalness: graph.goldMetalness }, graph.viewAngleDeg, colourSlot(rgb(gold)));
  if (graph.clearcoat) {
    // Base: black, specularIntensity 0 -> F0 = F90 = 0, so all reflection is the clearcoat lobe.
    const coat = { color: black, metalness: 0, specularIntensity: 0, clearcoat: 1, clearcoatRoughness: graph.probeRoughness };
    probe('f0-clearcoat', 'probe.clearcoat', coat, graph.viewAngleDeg);
    probe('grazing-clearcoat', 'probe.grazing-clearcoat', coat, graph.grazingViewDeg);
    probe('grazing-water', 'probe.grazing-water', { color: black, metalness: 0, ior: graph.waterIor }, graph.grazingViewDeg);
  }

  // White furnace: a row of dielectric spheres over a row of conductor spheres, one column per roughness.
  const furnace = new THREE.Scene();
  const n = graph.furnaceRoughness.length;
  const radius = Math.min(0.9 / n, 0.45);
  const sphere = new THREE.SphereGeometry(radius, 48, 24);
  graph.furnaceRoughness.forEach((r, i) => {
    for (const [row, metal] of [
      [0.5, 0],
      [-0.5, 1],
    ] as const) {
      const material = new THREE.MeshPhysicalNodeMaterial({ roughness: r, metalness: metal, ior: graph.ior });
      material.colorNode = colourSlot(vec3(1, 1, 1));
      material.envNode = UNIFORM_RADIANCE;
      materials.push(material);
      const mesh = new THREE.Mesh(sphere, material);
      mesh.position.set(-1 + (2 * i + 1) / n, row, 0);
      furnace.add(mesh);
    }
  });
  views.push(sceneView(renderer, 'furnace', 'probe.white-furnace', furnace, camera, width, height));

  const hdr = views[0]!;
  return {
    draw: hdr.draw,
    views,
    passes: () => [scenePass('probe', hdr.target)],
    nodeCounts: () => ({}),
    facts: {
      [BUILT_FACTS.dielectricProbeIor]: glass.ior,
      [MATERIAL_PROBE_FACTS.waterProbeIor]: water.ior,
      'built.conductor-gold-r': gold[0],
      'built.conductor-gold-g': gold[1],
      'built.conductor-gold-b': gold[2],
      'built.gold-metalness': graph.goldMetalness,
      [MATERIAL_PROBE_FACTS.viewAngleDeg]: graph.viewAngleDeg,
      [MATERIAL_PROBE_FACTS.grazingViewDeg]: graph.grazingViewDeg,
      ...deviceLimitFacts(renderer),
    },
    dispose() {
      for (const v of views) v.target.dispose();
      for (const m of materials) m.dispose();
      plate.dispose();
      sphere.dispose();
    },
  };
};
