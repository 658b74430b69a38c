import {
  abs,
  clamp,
  color,
  dot,
  exp,
  float,
  fract,
  instancedBufferAttribute,
  instanceIndex,
  length,
  max,
  mix,
  normalize,
  normalView,
  normalWorld,
  positionGeometry,
  positionView,
  positionWorld,
  pow,
  saturate,
  sin,
  uniform,
  uv,
  vec3,
  vec4,
} from 'three/tsl';
import * as THREE from 'three/webgpu';
import { recordDraws } from '../../shared/page/drawn-objects.js';
import { describeTarget, hdrTarget } from '../../shared/page/targets.js';
import type { ArmBuilder, ArmOf, ReadbackView } from '../../shared/page/types.js';
import {
  ATTRIBUTE_SLICES,
  AUDIT_START_OFFSET,
  BOUND_SLICES,
  DensePool,
  entityRandom,
  finalTimeOf,
  runSchedule,
  type SliceName,
} from '../effect-pool.js';

type PoolGraph = ArmOf<'spark-pool'>['graph'];

/** The audit target is this many slots wide; one pixel per slot. */
const AUDIT_WIDTH = 128;
/** The sprite footprint view: one sprite quad filling a square target of this many pixels. */
const FOOTPRINT_SIZE = 64;

/** The circular sprite: a fragment of the unit quad survives within `radius` of its centre (uv units). */
const spriteMask = (radius: number) => length(uv().sub(0.5)).lessThanEqual(radius);

/**
 * The spark state of one instance as TSL nodes, shared by the drawn mesh and the audit views: age,
 * the seed's trajectory (the integrated decayed velocity v0 (1 - e^(-k age)) / k multiplied by age
 * again, plus a * age^2), the linear scale max((L - age) * s / L, 0) and the HDR colour from
 * core * multiplier toward the end colour over normalized age.
 */
function sparkState(graph: PoolGraph, attrs: Record<SliceName, THREE.InstancedBufferAttribute>, time: THREE.Node<'float'>) {
  const node = <T extends 'vec3' | 'float'>(k: SliceName) => instancedBufferAttribute(attrs[k]) as unknown as THREE.Node<T>;
  const start = node<'vec3'>('startPosition');
  const velocity = node<'vec3'>('startVelocity');
  const acceleration = node<'vec3'>('acceleration');
  const spawnTime = node<'float'>('spawnTimeSeconds');
  const age = time.sub(spawnTime);
  const k = float(graph.velocityDecay);
  const decayed = velocity.mul(float(1).sub(exp(k.negate().mul(age)))).div(k);
  const centre = start.add(decayed.mul(age)).add(acceleration.mul(age.mul(age)));
  const life = float(graph.lifetimeSeconds);
  const scale = max(life.sub(age).mul(graph.maxScale).div(life), 0);
  const core = color(...graph.sparkCoreColour).mul(graph.sparkMultiplier);
  const sparkColour = mix(core, color(...graph.sparkEndColour), clamp(age.div(life), 0, 1));
  return { start, velocity, spawnTime, age, centre, scale, sparkColour };
}

/**
 * The debris material's terms (seed, Debris dissolve): the albedo (grey or orange by isOrange) under
 * a directional fake-AO tint (a cool dark tint facing down, none facing up: this graph's values),
 * a Fresnel-shaped colour response (1 - |N . V|)^3 in a warm rim colour (this graph's), and a low
 * environment term, albedo * debrisEnvironment; the final colour is their sum.
 */
function debrisShading(graph: PoolGraph, isOrange: THREE.Node<'float'>) {
  const albedo = mix(color(0.35, 0.3, 0.28), color(1, 0.45, 0.1), isOrange);
  const up = saturate(normalize(normalWorld).y.mul(0.5).add(0.5));
  const ao = albedo.mul(mix(color(0.35, 0.38, 0.5), color(1, 1, 1), up));
  const facing = abs(dot(normalize(normalView), normalize(positionView.negate())));
  const fresnel = color(1, 0.6, 0.3)
    .mul(pow(float(1).sub(facing), 3))
    .mul(0.6);
  const environment = albedo.mul(graph.debrisEnvironment);
  return { albedo, ao, fresnel, environment, final: ao.add(fresnel).add(environment) };
}

/**
 * One preallocated InstancedMesh whose per-instance attributes are the pool's slices. Position is
 * analytic in age, so nothing is simulated on the CPU per frame and no burst allocates. Sparks are
 * quads in the view plane (the camera looks down -z), debris spheres of the graph's radius.
 */
function poolMesh(graph: PoolGraph, pool: DensePool) {
  const attrs = Object.fromEntries(
    (Object.keys(ATTRIBUTE_SLICES) as SliceName[]).map((k) => [k, new THREE.InstancedBufferAttribute(pool.slices[k], ATTRIBUTE_SLICES[k])]),
  ) as Record<SliceName, THREE.InstancedBufferAttribute>;
  const time = uniform(0);
  const st = sparkState(graph, attrs, time);
  const debris = graph.particles === 'debris';
  const isOrange = instancedBufferAttribute(attrs.isOrange) as unknown as THREE.Node<'float'>;
  const removal = instancedBufferAttribute(attrs.removalTimeSeconds) as unknown as THREE.Node<'float'>;
  // Debris dissolve: the fraction of its own life a piece has used, against remaining lifetime.
  const dissolveThreshold = st.age.div(removal.sub(st.spawnTime));

  const material = new THREE.MeshBasicNodeMaterial({ depthWrite: debris });
  const shading = debrisShading(graph, isOrange);
  /** A debris piece's placement and dissolve, coloured `colour` (the drawn mesh and its term views share them). */
  const debrisLook = (m: THREE.MeshBasicNodeMaterial, colour: THREE.Node<'vec3'>) => {
    const alive = st.age.greaterThanEqual(0).and(st.age.lessThan(removal.sub(st.spawnTime)));
    // A dead piece collapses to its origin: no fragment, nothing reallocated.
    m.positionNode = alive.select(positionGeometry.add(st.centre), vec3(0));
    // Geometry-space noise: a fragment survives while its fixed noise value exceeds the life fraction.
    const noise = fract(sin(dot(positionGeometry, vec3(12.9898, 78.233, 37.719))).mul(43758.5453));
    m.maskNode = noise.greaterThanEqual(dissolveThreshold);
    m.colorNode = vec4(colour, 1);
    return m;
  };
  if (debris) debrisLook(material, shading.final);
  else {
    material.blending = THREE.AdditiveBlending;
    material.transparent = true;
    material.positionNode = positionGeometry.mul(st.scale).add(st.centre);
    material.maskNode = spriteMask(graph.spriteRadius);
    material.colorNode = vec4(st.sparkColour, 1);
  }

  const geometry = debris ? new THREE.IcosahedronGeometry(graph.debrisRadius, 1) : new THREE.PlaneGeometry(1, 1);
  for (const k of BOUND_SLICES[graph.particles]) geometry.setAttribute(k, attrs[k]);
  const mesh = new THREE.InstancedMesh(geometry, material, graph.capacity);
  mesh.frustumCulled = false;
  mesh.count = pool.count;
  // The debris material's terms, and the world normal and position they are read against, each its own mesh of the same pool.
  const termColours = {
    'debris-albedo': shading.albedo,
    'debris-ao': shading.ao,
    'debris-fresnel': shading.fresnel,
    'debris-environment': shading.environment,
    'debris-normal': normalize(normalWorld),
    'debris-position': positionWorld,
  };
  const terms = Object.fromEntries(
    debris
      ? Object.entries(termColours).map(([name, colour]) => {
          const t = new THREE.InstancedMesh(geometry, debrisLook(new THREE.MeshBasicNodeMaterial(), colour), graph.capacity);
          t.frustumCulled = false;
          return [name, t];
        })
      : [],
  ) as Partial<Record<keyof typeof termColours, THREE.InstancedMesh>>;

  // The audits: slot i draws one pixel at (i % W, i / W), each view holding part of its state.
  const entityAttr = new THREE.InstancedBufferAttribute(new Float32Array(graph.capacity), 1);
  const rows = Math.ceil(graph.capacity / AUDIT_WIDTH);
  const slot = float(instanceIndex);
  const px = slot.mod(AUDIT_WIDTH).add(0.5).add(positionGeometry.x);
  const py = slot.div(AUDIT_WIDTH).floor().add(0.5).add(positionGeometry.y);
  const auditGeometry = new THREE.PlaneGeometry(1, 1);
  const offset = vec3(AUDIT_START_OFFSET);
  const auditOf = (colour: THREE.Node<'vec4'>) => {
    // The y flip to top-origin rows reverses the winding: draw both sides.
    const m = new THREE.MeshBasicNodeMaterial({ side: THREE.DoubleSide });
    m.vertexNode = vec4(px.div(AUDIT_WIDTH).mul(2).sub(1), float(1).sub(py.div(rows).mul(2)), 0, 1);
    m.colorNode = colour;
    const a = new THREE.InstancedMesh(auditGeometry, m, graph.capacity);
    a.frustumCulled = false;
    return a;
  };
  const audits = {
    audit: auditOf(
      vec4(instancedBufferAttribute(entityAttr) as unknown as THREE.Node<'float'>, st.spawnTime, st.start.x.add(AUDIT_START_OFFSET), 1),
    ),
    // Alpha is 1 on every drawn slot (three writes opaque alpha), so each audit holds three values.
    'audit-state': auditOf(vec4(st.centre.add(offset), 1)),
    'audit-scale': auditOf(vec4(st.scale, st.age, 0, 1)),
    'audit-velocity': auditOf(vec4(st.velocity.add(offset), 1)),
    'audit-material': debris ? auditOf(vec4(isOrange, removal, dissolveThreshold, 1)) : auditOf(vec4(st.sparkColour, 1)),
  };

  const upload = () => {
    for (const a of Object.values(attrs)) a.needsUpdate = true;
    for (let i = 0; i < graph.capacity; i++) entityAttr.array[i] = pool.slotEntity[i]!;
    entityAttr.needsUpdate = true;
    mesh.count = pool.count;
    for (const a of [...Object.values(audits), ...Object.values(terms)]) a.count = pool.count;
  };
  return {
    mesh,
    audits,
    terms,
    auditRows: rows,
    time,
    upload,
    dispose() {
      geometry.dispose();
      auditGeometry.dispose();
      material.dispose();
      for (const a of [...Object.values(audits), ...Object.values(terms)]) (a.material as THREE.Material).dispose();
    },
  };
}

/** The instanced attributes of the drawn pool mesh as the renderer's render object holds them. */
function drawnPoolFacts(drawn: THREE.Object3D[], pool: THREE.InstancedMesh, facts: Record<string, number>): void {
  const mesh = drawn.find((o) => o === pool) as THREE.InstancedMesh | undefined;
  facts['drawn.pool.draws'] = drawn.filter((o) => o === pool).length;
  if (!mesh) return;
  facts['drawn.pool.instance-matrix-slots'] = mesh.instanceMatrix.count;
  const position = mesh.geometry.attributes.position!;
  let radius = 0;
  for (let i = 0; i < position.count; i++) radius = Math.max(radius, Math.hypot(position.getX(i), position.getY(i), position.getZ(i)));
  facts['drawn.pool.geometry-radius'] = radius;
  const instanced = Object.entries(mesh.geometry.attributes).filter(([, a]) => a instanceof THREE.InstancedBufferAttribute);
  facts['drawn.pool.instanced-attributes'] = instanced.length;
  for (const [name, a] of instanced) {
    facts[`drawn.pool.attribute.${name}.item-size`] = a.itemSize;
    facts[`drawn.pool.attribute.${name}.slots`] = a.count;
  }
}

/**
 * The seed's pooled sparks: bursts spawned into a fixed pool, expired entities removed by dense
 * swap, one instanced draw. Views: the final raw HDR frame (bloom off), the same frame from a
 * second pool built from scratch with the same seed, the per-slot audits (entity map; position and
 * scale; start velocity; colour, or debris material data and dissolve threshold), one sprite's
 * footprint, and the HDR hierarchy strip (spark core, projectile, laser, ordinary lit surface).
 */
export const buildSparkPool: ArmBuilder<'spark-pool'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const random = graph.random === 'seeded' ? (entity: number) => entityRandom(arm.seed, entity) : () => Math.random;
  const camera = new THREE.PerspectiveCamera(50, width / height, 0.1, 50);
  camera.position.set(0, 1.5, 6);
  camera.lookAt(0, 1.5, 0);
  const finalTime = finalTimeOf(graph);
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
  let recorded = false;
  const draw = () => {
    const render = () => {
      renderer.setRenderTarget(hdr);
      renderer.render(live.scene, camera);
    };
    if (recorded) return render();
    recorded = true;
    drawnPoolFacts(
      recordDraws(renderer, render).map((d) => d.object),
      live.m.mesh,
      facts,
    );
  };
  const rerunTarget = hdrTarget(width, height, 'spark-hdr-rerun');
  const auditView = (name: keyof typeof live.m.audits, role: string): ReadbackView => {
    const target = new THREE.RenderTarget(AUDIT_WIDTH, live.m.auditRows, { type: THREE.FloatType, depthBuffer: false });
    target.texture.name = `spark-${name}`;
    const scene = new THREE.Scene();
    scene.add(live.m.audits[name]);
    return {
      name,
      role,
      target,
      texelType: 'float32',
      draw: () => {
        renderer.setRenderTarget(target);
        renderer.setClearColor(0x000000, 0);
        renderer.render(scene, camera);
      },
    };
  };
  const termView = ([name, mesh]: [string, THREE.InstancedMesh]): ReadbackView => {
    const target = new THREE.RenderTarget(width, height, { type: THREE.FloatType, depthBuffer: true });
    target.texture.name = `spark-${name}`;
    const scene = new THREE.Scene();
    scene.add(mesh);
    return {
      name,
      role: `diagnostic.${name}`,
      target,
      texelType: 'float32',
      draw: () => {
        renderer.setRenderTarget(target);
        renderer.setClearColor(0x000000, 0);
        renderer.render(scene, camera);
      },
    };
  };
  // The eye the debris Fresnel term is read against.
  (['x', 'y', 'z'] as const).forEach((a) => (facts[`drawn.camera.world-${a}`] = camera.position[a]));
  const footprint = spriteFootprint(graph);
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
    auditView('audit', 'diagnostic.slot-entity-spawn-time-start-x'),
    auditView('audit-state', 'diagnostic.slot-position-plus-8'),
    auditView('audit-scale', 'diagnostic.slot-scale-and-age'),
    auditView('audit-velocity', 'diagnostic.slot-start-velocity-plus-8'),
    auditView(
      'audit-material',
      graph.particles === 'debris' ? 'diagnostic.slot-is-orange-removal-time-dissolve-threshold' : 'diagnostic.slot-hdr-colour',
    ),
    ...(Object.entries(live.m.terms) as [string, THREE.InstancedMesh][]).map(termView),
    ...(footprint
      ? [
          {
            name: 'sprite-footprint',
            role: 'diagnostic.one-sprite-quad-filling-the-view',
            target: footprint.target,
            texelType: 'float16' as const,
            draw: () => {
              renderer.setRenderTarget(footprint.target);
              renderer.setClearColor(0x000000, 0);
              renderer.render(footprint.scene, footprint.camera);
            },
          },
        ]
      : []),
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
      footprint?.dispose();
    },
  };
};

/** One spark sprite quad (the spark material's mask) exactly filling an orthographic view; none for debris. */
function spriteFootprint(graph: PoolGraph) {
  if (graph.particles === 'debris') return null;
  const scene = new THREE.Scene();
  const camera = new THREE.OrthographicCamera(-0.5, 0.5, 0.5, -0.5, 0.1, 10);
  camera.position.z = 1;
  const geometry = new THREE.PlaneGeometry(1, 1);
  const material = new THREE.MeshBasicNodeMaterial();
  material.maskNode = spriteMask(graph.spriteRadius);
  material.colorNode = vec4(1);
  scene.add(new THREE.Mesh(geometry, material));
  const target = hdrTarget(FOOTPRINT_SIZE, FOOTPRINT_SIZE, 'spark-sprite-footprint');
  return {
    scene,
    camera,
    target,
    dispose: () => [geometry, material].forEach((d) => d.dispose()),
  };
}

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
