import {
  color,
  dot,
  float,
  fract,
  instancedBufferAttribute,
  instanceIndex,
  mix,
  positionGeometry,
  sin,
  smoothstep,
  uniform,
  vec3,
  vec4,
} from 'three/tsl';
import * as THREE from 'three/webgpu';
import { describeTarget, hdrTarget } from '../../shared/page/targets.js';
import type { ArmBuilder, ArmOf, ReadbackView } from '../../shared/page/types.js';
import { ATTRIBUTE_SLICES, AUDIT_START_OFFSET, DensePool, entityRandom, runSchedule } from '../effect-pool.js';

type PoolGraph = ArmOf<'spark-pool'>['graph'];

/** The audit target is this many slots wide; one pixel per slot. */
const AUDIT_WIDTH = 128;

/**
 * One preallocated InstancedMesh whose per-instance attributes are the pool's slices (start,
 * velocity, acceleration, spawn time, lifetime). Position is analytic in age (the seed's
 * start + v*t + a*t^2), so nothing is simulated on the CPU per frame and no burst allocates.
 */
function poolMesh(graph: PoolGraph, pool: DensePool) {
  const attrs = Object.fromEntries(
    (Object.keys(ATTRIBUTE_SLICES) as (keyof typeof ATTRIBUTE_SLICES)[]).map((k) => [
      k,
      new THREE.InstancedBufferAttribute(pool.slices[k], ATTRIBUTE_SLICES[k]),
    ]),
  ) as Record<keyof typeof ATTRIBUTE_SLICES, THREE.InstancedBufferAttribute>;
  const time = uniform(0);
  const start = instancedBufferAttribute(attrs.start) as unknown as THREE.Node<'vec3'>;
  const velocity = instancedBufferAttribute(attrs.velocity) as unknown as THREE.Node<'vec3'>;
  const acceleration = instancedBufferAttribute(attrs.acceleration) as unknown as THREE.Node<'vec3'>;
  const spawnTime = instancedBufferAttribute(attrs.spawnTime) as unknown as THREE.Node<'float'>;
  const lifetime = instancedBufferAttribute(attrs.lifetime) as unknown as THREE.Node<'float'>;
  const age = time.sub(spawnTime);
  const alive = age.greaterThanEqual(0).and(age.lessThan(lifetime));
  const fade = float(1).sub(smoothstep(0, lifetime, age));

  const debris = graph.particles === 'debris';
  const material = new THREE.MeshBasicNodeMaterial({ depthWrite: debris });
  if (!debris) {
    material.blending = THREE.AdditiveBlending;
    material.transparent = true;
  }
  // A dead instance collapses to its origin: no fragment, nothing reallocated.
  material.positionNode = alive.select(
    positionGeometry
      .mul(debris ? 0.12 : 0.04)
      .add(start)
      .add(velocity.mul(age))
      .add(acceleration.mul(age.mul(age))),
    vec3(0),
  );
  if (debris) {
    // Per-instance dissolve: a fragment survives while its fixed noise value exceeds the life fraction.
    const noise = fract(sin(dot(positionGeometry, vec3(12.9898, 78.233, 37.719))).mul(43758.5453));
    material.maskNode = noise.greaterThanEqual(age.div(lifetime));
    material.colorNode = vec4(color(0.35, 0.3, 0.28), 1);
  } else
    material.colorNode = vec4(
      mix(color(1, 0.35, 0.08), color(1, 0.9, 0.6), fade)
        .mul(fade)
        .mul(graph.sparkMultiplier),
      1,
    );

  const geometry = new THREE.IcosahedronGeometry(1, 0);
  const mesh = new THREE.InstancedMesh(geometry, material, graph.capacity);
  mesh.frustumCulled = false;
  mesh.count = pool.count;

  // The audit: slot i draws one pixel at (i % W, i / W) holding its entity id and two of its attributes.
  const entityAttr = new THREE.InstancedBufferAttribute(new Float32Array(graph.capacity), 1);
  // The y flip to top-origin rows reverses the winding: draw both sides.
  const auditMaterial = new THREE.MeshBasicNodeMaterial({ side: THREE.DoubleSide });
  const rows = Math.ceil(graph.capacity / AUDIT_WIDTH);
  const slot = float(instanceIndex);
  const px = slot.mod(AUDIT_WIDTH).add(0.5).add(positionGeometry.x);
  const py = slot.div(AUDIT_WIDTH).floor().add(0.5).add(positionGeometry.y);
  auditMaterial.vertexNode = vec4(px.div(AUDIT_WIDTH).mul(2).sub(1), float(1).sub(py.div(rows).mul(2)), 0, 1);
  auditMaterial.colorNode = vec4(
    instancedBufferAttribute(entityAttr) as unknown as THREE.Node<'float'>,
    spawnTime,
    start.x.add(AUDIT_START_OFFSET),
    1,
  );
  const auditGeometry = new THREE.PlaneGeometry(1, 1);
  const audit = new THREE.InstancedMesh(auditGeometry, auditMaterial, graph.capacity);
  audit.frustumCulled = false;

  const upload = () => {
    for (const a of Object.values(attrs)) a.needsUpdate = true;
    for (let i = 0; i < graph.capacity; i++) entityAttr.array[i] = pool.slotEntity[i]!;
    entityAttr.needsUpdate = true;
    mesh.count = pool.count;
    audit.count = pool.count;
  };
  return {
    mesh,
    audit,
    auditRows: rows,
    time,
    upload,
    dispose() {
      geometry.dispose();
      auditGeometry.dispose();
      material.dispose();
      auditMaterial.dispose();
    },
  };
}

/**
 * The seed's pooled sparks: bursts spawned into a fixed pool, expired entities removed by dense
 * swap, one instanced draw. Views: the final raw HDR frame (bloom off), the same frame from a
 * second pool built from scratch with the same seed, the per-slot audit, and the HDR hierarchy
 * strip (spark core, projectile, laser, ordinary lit surface).
 */
export const buildSparkPool: ArmBuilder<'spark-pool'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const random = graph.random === 'seeded' ? (entity: number) => entityRandom(arm.seed, entity) : () => Math.random;
  const camera = new THREE.PerspectiveCamera(50, width / height, 0.1, 50);
  camera.position.set(0, 1.5, 6);
  camera.lookAt(0, 1.5, 0);
  const finalTime = (graph.bursts - 1) * graph.burstIntervalSeconds + graph.burstIntervalSeconds / 2;
  const facts: Record<string, number> = {};

  // Run the schedule on the live mesh, drawing a frame after every burst and watching the allocations.
  const build = (watch: boolean) => {
    const pool = new DensePool(graph.capacity, graph.swap);
    const m = poolMesh(graph, pool);
    const scene = new THREE.Scene();
    scene.add(m.mesh);
    const probe = hdrTarget(16, 16, 'spark-pool-burst');
    const memory = () => ({ geometries: renderer.info.memory.geometries, textures: renderer.info.memory.textures });
    let first = memory();
    let last = first;
    let meshMaxCount = 0;
    runSchedule(graph, pool, random, (b) => {
      m.upload();
      meshMaxCount = Math.max(meshMaxCount, m.mesh.count);
      m.time.value = b * graph.burstIntervalSeconds;
      renderer.setRenderTarget(probe);
      renderer.render(scene, camera);
      if (b === 0) first = memory();
      last = memory();
    });
    probe.dispose();
    if (watch) {
      facts['built.pool.capacity'] = graph.capacity;
      facts['built.pool.count'] = pool.count;
      facts['built.pool.max-occupancy'] = pool.maxOccupancy;
      // The renderer's own objects, not the pool's bookkeeping: the instance count each burst drew with and the slots allocated.
      facts['built.pool.mesh-max-count'] = meshMaxCount;
      facts['built.pool.instance-slots'] = m.mesh.instanceMatrix.count;
      facts['built.pool.dropped'] = pool.dropped;
      facts['built.pool.spawned'] = graph.bursts * graph.burstSize;
      facts['built.pool.geometries-after-first-burst'] = first.geometries;
      facts['built.pool.geometries-after-last-burst'] = last.geometries;
      facts['built.pool.textures-after-first-burst'] = first.textures;
      facts['built.pool.textures-after-last-burst'] = last.textures;
      facts['built.pool.audit-width'] = AUDIT_WIDTH;
    }
    m.time.value = finalTime;
    return { m, scene };
  };

  const live = build(true);
  const rerun = build(false);
  const hdr = hdrTarget(width, height, 'spark-hdr');
  const draw = () => {
    renderer.setRenderTarget(hdr);
    renderer.render(live.scene, camera);
  };
  const rerunTarget = hdrTarget(width, height, 'spark-hdr-rerun');
  const auditTarget = new THREE.RenderTarget(AUDIT_WIDTH, live.m.auditRows, { type: THREE.FloatType, depthBuffer: false });
  auditTarget.texture.name = 'spark-audit';
  const auditScene = new THREE.Scene();
  auditScene.add(live.m.audit);
  const hierarchy = hierarchyStrip(graph);
  const hierarchyTarget = hdrTarget(width, height, 'spark-hierarchy');

  const views: ReadbackView[] = [
    { name: 'hdr', role: 'final-hdr', target: hdr, texelType: 'float16', draw },
    {
      name: 'hdr-rerun',
      role: 'diagnostic.same-seed-second-pool',
      target: rerunTarget,
      texelType: 'float16',
      draw: () => {
        renderer.setRenderTarget(rerunTarget);
        renderer.render(rerun.scene, camera);
      },
    },
    {
      name: 'audit',
      role: 'diagnostic.slot-entity-spawn-time-start-x',
      target: auditTarget,
      texelType: 'float32',
      draw: () => {
        renderer.setRenderTarget(auditTarget);
        renderer.setClearColor(0x000000, 0);
        renderer.render(auditScene, camera);
      },
    },
    {
      name: 'hierarchy',
      role: 'diagnostic.hdr-hierarchy-bloom-off',
      target: hierarchyTarget,
      texelType: 'float16',
      draw: () => {
        renderer.setRenderTarget(hierarchyTarget);
        renderer.render(hierarchy.scene, hierarchy.camera);
      },
    },
  ];
  return {
    draw,
    views,
    passes: () => [{ name: 'sparks', kind: 'scene', attachments: [...describeTarget(hdr, () => ['output'])] }],
    nodeCounts: () => ({}),
    facts,
    dispose() {
      for (const v of views) v.target.dispose();
      live.m.dispose();
      rerun.m.dispose();
      hierarchy.dispose();
    },
  };
};

/** Four columns left to right: spark core, projectile, laser (unlit HDR multipliers) and an ordinary lit surface. */
function hierarchyStrip(graph: PoolGraph) {
  const scene = new THREE.Scene();
  const camera = new THREE.OrthographicCamera(-2, 2, 1, -1, 0.1, 10);
  camera.position.z = 2;
  const geometry = new THREE.PlaneGeometry(0.8, 1.6);
  const materials: THREE.Material[] = [];
  [graph.sparkMultiplier, graph.projectileMultiplier, graph.laserMultiplier].forEach((k, i) => {
    const m = new THREE.MeshBasicNodeMaterial();
    m.colorNode = vec4(color(1, 0.8, 0.6).mul(k), 1);
    materials.push(m);
    scene.add(new THREE.Mesh(geometry, m).translateX(-1.5 + i));
  });
  const surface = new THREE.MeshStandardNodeMaterial({ color: 0xbfbfbf, roughness: 0.8 });
  materials.push(surface);
  scene.add(new THREE.Mesh(geometry, surface).translateX(1.5));
  scene.add(new THREE.DirectionalLight(0xffffff, 2).translateZ(1));
  return { scene, camera, dispose: () => [geometry, ...materials].forEach((d) => d.dispose()) };
}
