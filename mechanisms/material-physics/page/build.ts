import { attribute, float, uniform } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { UNIFORM_RADIANCE } from '../../material-plate/page/build.js';
import { deviceLimitFacts, plateCamera, sceneView } from '../../shared/page/material-views.js';
import { scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder, ArmOf } from '../../shared/page/types.js';
import { PHYSICS_FACTS, PHYSICS_PROPERTIES, PHYSICS_STATES, type PhysicsState } from '../facts.js';
import { type BoundRecord, declaredFields, pairRestitution, resolveImpact } from '../pair-law.js';
import type { PhysicsProperty } from '../params.js';

type Graph = ArmOf<'material-physics'>['graph'];

/** What the known mistake `fabricated` fills in for an omitted property: plausible-looking constants. */
const PLAUSIBLE: Record<PhysicsProperty, number> = {
  density: 1600,
  staticFriction: 0.6,
  dynamicFriction: 0.5,
  restitution: 0.3,
  normalDamping: 50,
};

/** The roughness the render surface shows now, read from its built material (a uniform) or its geometry (the budgeted tier's attribute). */
function renderRoughness(mesh: THREE.Mesh): number {
  const node = (mesh.material as THREE.MeshStandardNodeMaterial).roughnessNode as unknown as { value?: unknown };
  if (typeof node?.value === 'number') return node.value;
  return mesh.geometry.getAttribute('tileRoughness').getX(0);
}

/**
 * The collider's PhysicsMaterialId and record, bound to the semantic slot through the registry; the
 * known mistakes derive it from the render side instead (its response bundle id, its current LOD
 * material, its roughness), fabricate omitted properties or drop the record's declarations.
 */
function bindCollider(graph: Graph, i: number, surface: THREE.Mesh): BoundRecord {
  const slot = graph.slots[i]!;
  let id = slot.physicsMaterialId;
  if (graph.idDerivation === 'physics-from-response') id = surface.userData.responseBundleId as string;
  if (graph.physicsSource === 'render-lod')
    id = graph.slots[(surface.material as THREE.Material).userData.slotIndex as number]!.physicsMaterialId;
  const registered = graph.physicsMaterials.find((r) => r.id === id);
  let record: BoundRecord = registered
    ? { ...registered, properties: { ...registered.properties }, omitted: [...registered.omitted] }
    : { id, properties: {} };
  if (graph.physicsSource === 'pbr') {
    const r = renderRoughness(surface);
    record.properties = { ...record.properties, staticFriction: 0.3 + 0.7 * r, dynamicFriction: 0.2 + 0.6 * r, restitution: 0.9 * (1 - r) };
  }
  if (graph.unsupportedProperties === 'fabricated') {
    for (const p of record.omitted ?? []) record.properties[p] = PLAUSIBLE[p];
    record.omitted = [];
  }
  if (graph.recordForm === 'coefficients-only') record = { id: record.id, properties: record.properties };
  return record;
}

/**
 * The material / physics boundary on one row of semantic surface slots. Each slot is a render
 * surface (its MeshStandardNodeMaterial, userData naming its MaterialResponseBundleId) and an
 * invisible collider proxy (userData carrying its PhysicsMaterialId and registry record). Three
 * states are built: `full` (per-slot materials), `wet` (the same slots' shader state darker and
 * shinier) and `budgeted` (the quality transition: one shared material with per-tile attributes).
 * In each state the colliders are bound from the built surfaces and every ordered slot pair's
 * normal impact is solved through the pair lookup; the facts are read back from those colliders.
 */
export const buildMaterialPhysics: ArmBuilder<'material-physics'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const n = graph.slots.length;
  const camera = plateCamera();
  const quad = new THREE.PlaneGeometry((2 / n) * 0.9, 1.6);
  const materials: THREE.Material[] = [];
  const geometries: THREE.BufferGeometry[] = [quad];

  const slotMaterial = (i: number, colourScale: number, roughness: number) => {
    const slot = graph.slots[i]!;
    const material = new THREE.MeshStandardNodeMaterial();
    material.colorNode = uniform(new THREE.Color(...slot.colour).multiplyScalar(colourScale));
    material.roughnessNode = uniform(roughness);
    material.metalnessNode = float(slot.metalness);
    material.envNode = UNIFORM_RADIANCE.mul(0.5);
    material.userData.slotIndex = i;
    materials.push(material);
    return material;
  };
  // The budgeted tier: one material for the whole row, per-tile colour and roughness as attributes.
  const shared = new THREE.MeshStandardNodeMaterial();
  shared.colorNode = attribute('tileColour', 'vec3');
  shared.roughnessNode = attribute('tileRoughness', 'float');
  shared.metalnessNode = attribute('tileMetalness', 'float');
  shared.envNode = UNIFORM_RADIANCE.mul(0.5);
  shared.userData.slotIndex = 0;
  materials.push(shared);
  const tileGeometry = (i: number) => {
    const slot = graph.slots[i]!;
    const g = quad.clone();
    const count = g.getAttribute('position').count;
    g.setAttribute('tileColour', new THREE.Float32BufferAttribute(Array.from({ length: count }, () => slot.colour).flat(), 3));
    g.setAttribute('tileRoughness', new THREE.Float32BufferAttribute(new Array(count).fill(slot.roughness), 1));
    g.setAttribute('tileMetalness', new THREE.Float32BufferAttribute(new Array(count).fill(slot.metalness), 1));
    geometries.push(g);
    return g;
  };

  const colliderBox = new THREE.BoxGeometry((2 / n) * 0.9, 1.6, 0.1);
  geometries.push(colliderBox);
  const facts: Record<string, number> = { 'built.slot-count': n, ...deviceLimitFacts(renderer) };
  const responseIds = graph.slots.map((s) => s.responseBundleId);
  const registryIds = graph.physicsMaterials.map((r) => r.id);

  const buildState = (state: PhysicsState) => {
    const scene = new THREE.Scene();
    scene.add(new THREE.DirectionalLight(0xffffff, 2).translateX(1).translateZ(2));
    const colliders: THREE.Mesh[] = [];
    graph.slots.forEach((slot, i) => {
      const surface =
        state === 'budgeted'
          ? new THREE.Mesh(tileGeometry(i), shared)
          : new THREE.Mesh(
              quad,
              state === 'wet'
                ? slotMaterial(i, graph.wetShaderState.colourScale, graph.wetShaderState.roughness)
                : slotMaterial(i, 1, slot.roughness),
            );
      surface.position.x = -1 + (2 * i + 1) / n;
      surface.userData.responseBundleId =
        graph.idDerivation === 'response-from-physics' ? `rb-${slot.physicsMaterialId}` : slot.responseBundleId;
      scene.add(surface);
      const collider = new THREE.Mesh(colliderBox);
      collider.visible = false;
      collider.position.copy(surface.position);
      collider.userData.physicsRecord = bindCollider(graph, i, surface);
      collider.userData.physicsMaterialId = (collider.userData.physicsRecord as BoundRecord).id;
      scene.add(collider);
      colliders.push(collider);
    });

    // Facts from the built objects: each surface's response id, each collider's id and record.
    scene.traverse((o) => {
      if (!(o instanceof THREE.Mesh)) return;
      const i = Math.round((o.position.x + 1) * (n / 2) - 0.5);
      if (o.visible) {
        facts[PHYSICS_FACTS.responseIndex(state, i)] = responseIds.indexOf(o.userData.responseBundleId as string);
        return;
      }
      const r = o.userData.physicsRecord as BoundRecord;
      facts[PHYSICS_FACTS.colliderIndex(state, i)] = registryIds.indexOf(o.userData.physicsMaterialId as string);
      facts[PHYSICS_FACTS.colliderVersion(state, i)] = r.version ?? -1;
      facts[PHYSICS_FACTS.declaredFields(state, i)] = declaredFields(r);
      for (const p of PHYSICS_PROPERTIES) {
        const v = r.properties[p];
        if (v !== undefined) facts[PHYSICS_FACTS.property(state, i, p)] = v;
        if (r.omitted?.includes(p)) facts[PHYSICS_FACTS.omitted(state, i, p)] = 1;
      }
    });
    // The contact solve of every ordered pair (i dropped onto j), from the colliders' records only.
    colliders.forEach((ci, i) =>
      colliders.forEach((cj, j) => {
        const [a, b] = [ci.userData.physicsRecord as BoundRecord, cj.userData.physicsRecord as BoundRecord];
        const e = pairRestitution(a, b, graph.pairLaws, graph.physicsMaterials, graph.pairKey);
        if (e === undefined) return;
        const damping =
          graph.pairLawSelection === 'restitution-plus-damping' ? (a.properties.normalDamping ?? 0) + (b.properties.normalDamping ?? 0) : 0;
        const impact = resolveImpact(e, graph.impactSpeedMps, graph.probeMassKg, damping);
        facts[PHYSICS_FACTS.rebound(state, i, j)] = impact.reboundMps;
        facts[PHYSICS_FACTS.dissipated(state, i, j)] = impact.dissipatedJ;
      }),
    );
    return sceneView(renderer, state, state === 'full' ? 'final-hdr' : `state.${state}`, scene, camera, width, height);
  };
  const views = PHYSICS_STATES.map(buildState);

  return {
    draw: views[0]!.draw,
    views,
    passes: () => views.map((v) => scenePass(v.name, v.target)),
    nodeCounts: () => ({}),
    facts,
    dispose() {
      for (const v of views) v.target.dispose();
      for (const m of materials) m.dispose();
      for (const g of geometries) g.dispose();
    },
  };
};
