import { float, instancedBufferAttribute, instanceIndex, positionGeometry, uniform, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { BUILT_FACTS } from '../../shared/facts.js';
import { recordDraws, recordingPipelinesOnFirstDraw, watchPipelines } from '../../shared/page/drawn-objects.js';
import { describeTarget, hdrTarget } from '../../shared/page/targets.js';
import type { ArmBuilder, ArmOf, ReadbackView } from '../../shared/page/types.js';
import { GLITCH_AUDIT_OFFSET, type HandoverState, handoverSequenceTimes, handoverState } from '../derived.js';
import { HOLOGRAM_FACTS } from '../facts.js';
import { glitched, type HandoverUniforms, type ShellOptions, shellMaterial } from './material.js';

/** The seed's handover timing: 0.25 shapes/s, a 1.5 s linear sweep, 0.1 range margins, 0.5 rad/s spin. */
export const HANDOVER = { cycleSpeed: 0.25, sweepSeconds: 1.5, margin: 0.1, spin: 0.5 } as const;
/** Shape set: a unit sphere (spins) and a unit sphere lifted 0.6 (its bounding box differs). */
const SHAPES = [
  { lift: 0, spins: true },
  { lift: 0.6, spins: false },
] as const;
const SET_Y = 0;
const FOV = 50;

/**
 * Holographic projection shells. Views: the additive two-shape handover at the graph's absolute
 * time, each shape alone without discards, the surviving world height of current and next, the
 * scanline density of a near and a far shell, and the pre-falloff Fresnel of a squashed instance.
 */
export const buildHologram: ArmBuilder<'hologram'> = (renderer, arm) => {
  watchPipelines(renderer);
  const { graph, width, height } = arm;
  const aspect = width / height;
  const u: HandoverUniforms = {
    time: uniform(graph.timeSeconds),
    current: uniform(0, 'int'),
    next: uniform(1, 'int'),
    progress: uniform(0),
  };

  const geometries = SHAPES.map((s) => new THREE.SphereGeometry(1, 64, 32).translate(0, s.lift, 0));
  for (const g of geometries) g.computeBoundingBox();
  const boxes = geometries.map((g) => g.boundingBox!);
  const shared = {
    min: Math.min(...boxes.map((b) => b.min.y)) + SET_Y - HANDOVER.margin,
    max: Math.max(...boxes.map((b) => b.max.y)) + SET_Y + HANDOVER.margin,
  };
  const perShape = boxes.map((b) => ({ min: b.min.y + SET_Y - HANDOVER.margin, max: b.max.y + SET_Y + HANDOVER.margin }));
  const rangeOf = (i: number) => (graph.sweepRange === 'per-shape' ? perShape[i]! : shared);
  const rangeUniforms = SHAPES.map((_, i) => ({ minY: uniform(rangeOf(i).min), maxY: uniform(rangeOf(i).max) }));

  const base: Omit<ShellOptions, 'output' | 'handover'> = {
    glitch: graph.glitch,
    scanlineFade: graph.scanlineFade,
    scanlineFilter: graph.scanlineFilter,
    rimNormal: graph.rimNormal,
    fresnelIncidence: graph.fresnelIncidence,
  };
  const materials: THREE.NodeMaterial[] = [];
  const spinning: THREE.Mesh[] = [];
  const material = (o: ShellOptions) => {
    const m = shellMaterial(u, o);
    materials.push(m);
    return m;
  };
  const shapeMesh = (i: number, o: Pick<ShellOptions, 'output'> & { gated: boolean }) => {
    const mesh = new THREE.Mesh(
      geometries[i]!,
      material({ ...base, output: o.output, handover: o.gated ? { index: i, ...rangeUniforms[i]! } : null }),
    );
    mesh.position.y = SET_Y;
    mesh.name = `shape-${i}`;
    if (SHAPES[i]!.spins) spinning.push(mesh);
    return mesh;
  };
  const sceneOf = (...meshes: THREE.Object3D[]) => {
    const s = new THREE.Scene();
    s.add(...meshes);
    return s;
  };
  const handover = sceneOf(shapeMesh(0, { output: 'additive', gated: true }), shapeMesh(1, { output: 'additive', gated: true }));
  const facts: Record<string, number> = {};

  // The driver: every frame reads the cycle index, sweep progress and spin from one elapsed time.
  const drive = (elapsed: number) => {
    const s = handoverState(elapsed, SHAPES.length, HANDOVER.cycleSpeed, HANDOVER.sweepSeconds);
    u.time.value = elapsed;
    u.current.value = s.current;
    u.next.value = s.next;
    u.progress.value = s.progress;
    for (const m of spinning) m.rotation.set(elapsed * HANDOVER.spin, elapsed * HANDOVER.spin, 0);
    return s;
  };
  const { current, next, progress } = runSequence(renderer, graph, handover, drive, facts);
  const alone = SHAPES.map((_, i) => sceneOf(shapeMesh(i, { output: 'additive', gated: false })));
  const heights = [current, next].map((i) => sceneOf(shapeMesh(i, { output: 'height', gated: true })));
  const spinPhase = sceneOf(shapeMesh(0, { output: 'phase', gated: false }));
  const ordered = (reversed: number) =>
    sceneOf(
      ...SHAPES.map((_, i) => {
        const m = shapeMesh(i, { output: 'additive', gated: false });
        m.renderOrder = reversed ? SHAPES.length - i : i;
        return m;
      }),
    );
  drive(sequenceTimes(graph).at(-1)!);

  const camera = new THREE.PerspectiveCamera(FOV, aspect, 0.05, Math.max(100, graph.farDistance * 2, graph.cameraDistance * 2));
  // The eye sits at the live sweep line, whose plane then projects to one screen row: shapes that
  // share one world-height cut cannot overlap in the image, so additive brightness cannot double.
  const sweepLine = shared.min + progress * (shared.max - shared.min);
  const look = new THREE.Vector3(0, sweepLine, 0);
  const elevation = (graph.cameraElevationDeg * Math.PI) / 180;
  camera.position.set(0, look.y + graph.cameraDistance * Math.sin(elevation), graph.cameraDistance * Math.cos(elevation));
  camera.lookAt(look);
  camera.updateMatrixWorld();
  const viewDir = look.clone().sub(camera.position).normalize();

  // Far shell: a sphere filling a fixed angle at farDistance; near shell: the same seen from 1.6 radii.
  const farRadius = graph.farDistance * 0.06;
  const farMesh = new THREE.Mesh(new THREE.SphereGeometry(1, 64, 32), material({ ...base, output: 'density', handover: null }));
  farMesh.scale.setScalar(farRadius);
  farMesh.position.copy(camera.position).addScaledVector(viewDir, graph.farDistance);
  const far = sceneOf(farMesh);
  const nearMesh = new THREE.Mesh(geometries[0]!, material({ ...base, output: 'density', handover: null }));
  nearMesh.position.copy(camera.position).addScaledVector(viewDir, 1.6);
  const near = sceneOf(nearMesh);
  const nearTermsMesh = new THREE.Mesh(geometries[0]!, material({ ...base, output: 'terms', handover: null }));
  nearTermsMesh.position.copy(nearMesh.position);
  const nearTerms = sceneOf(nearTermsMesh);

  // Rim check: a squashed, rotated instance, no glitch so the analytic ellipsoid is its exact reference.
  const rimGeometry = new THREE.SphereGeometry(1, 128, 64);
  const rimOf = (output: ShellOptions['output']) => {
    const mesh = new THREE.Mesh(rimGeometry, material({ ...base, glitch: false, output, handover: null }));
    mesh.scale.set(graph.rimScaleX, graph.rimScaleY, graph.rimScaleZ);
    mesh.rotation.set(0.35, 0.6, 0);
    mesh.position.copy(look);
    mesh.updateMatrixWorld();
    return mesh;
  };
  const rimFresnelMesh = rimOf('fresnel');
  // Incidence check: a coarse shell whose silhouette vertex normals face away from the eye, so
  // the interpolated normal does on its silhouette pixels (a smooth dense sphere shows none).
  const coarseGeometry = new THREE.SphereGeometry(1, 8, 4);
  const coarseMesh = new THREE.Mesh(coarseGeometry, material({ ...base, glitch: false, output: 'fresnel', handover: null }));
  coarseMesh.position.copy(look);
  const rimFresnel = sceneOf(rimFresnelMesh);
  const rimHdr = sceneOf(rimOf('additive'));

  const glitch = glitchAudit(renderer, graph, geometries[0]!, handover.children[0]!, camera);
  const targets: THREE.RenderTarget[] = [glitch.view.target];
  const view = (name: string, role: string, scene: THREE.Scene, float32 = false): ReadbackView => {
    const target = float32
      ? new THREE.RenderTarget(width, height, { type: THREE.FloatType })
      : hdrTarget(width, height, `hologram-${name}`);
    target.texture.name = `hologram-${name}`;
    targets.push(target);
    const render = () => {
      // Cleared to transparent black so alpha marks coverage; the renderer's clear state is restored.
      const colour = renderer.getClearColor(new THREE.Color());
      const alpha = renderer.getClearAlpha();
      renderer.setRenderTarget(target);
      renderer.setClearColor(0x000000, 0);
      renderer.render(scene, camera);
      renderer.setClearColor(colour, alpha);
    };
    // The shells' pass state as the GPU pipelines of the handover frame's render objects hold it.
    const draw = name === 'hdr' ? recordingPipelinesOnFirstDraw(renderer, render, 'drawn.hologram-shell', facts) : render;
    return { name, role, target, texelType: float32 ? 'float32' : 'float16', draw };
  };
  const views: ReadbackView[] = [
    view('hdr', 'final-hdr', handover),
    ...alone.map((s, i) => view(`shape-${i}-alone`, `diagnostic.shape-${i}-without-discards`, s)),
    view('height-current', `diagnostic.surviving-world-height-shape-${current}`, heights[0]!),
    view('height-next', `diagnostic.surviving-world-height-shape-${next}`, heights[1]!),
    view('near-density', 'diagnostic.scanline-density-after-keep-near', near),
    view('far-density', 'diagnostic.scanline-density-after-keep-far', far),
    view('rim-fresnel', 'diagnostic.fresnel-before-falloff-squashed-instance', rimFresnel),
    view('rim-hdr', 'diagnostic.additive-rim-squashed-instance', rimHdr),
    view('coarse-fresnel', 'diagnostic.fresnel-before-falloff-coarse-shell', sceneOf(coarseMesh)),
    view('rim-terms', 'diagnostic.density-fresnel-falloff-alpha-squashed-instance', sceneOf(rimOf('terms'))),
    view('near-terms', 'diagnostic.density-fresnel-falloff-alpha-near', nearTerms),
    view('spin-phase', 'diagnostic.world-y-band-before-keep-keep-spinning-shape', spinPhase, true),
    // Both shells without discards, overlapping, composed in one order and in the other.
    ...[0, 1].map((k) => view(`order-${k ? 'b' : 'a'}`, `diagnostic.both-shells-additive-order-${k ? 'b' : 'a'}`, ordered(k))),
    glitch.view,
  ];

  Object.assign(facts, {
    'built.hologram-current': current,
    'built.hologram-next': next,
    'built.hologram-progress': progress,
    [HOLOGRAM_FACTS.hologramShapes]: SHAPES.length,
    [HOLOGRAM_FACTS.sweepMinY]: shared.min,
    [HOLOGRAM_FACTS.sweepMaxY]: shared.max,
    'built.sweep-line-y': sweepLine,
    [BUILT_FACTS.cameraFovRad]: (FOV * Math.PI) / 180,
    [BUILT_FACTS.aspect]: aspect,
    'built.camera-x': camera.position.x,
    'built.camera-y': camera.position.y,
    'built.camera-z': camera.position.z,
  });
  SHAPES.forEach((shape, i) => (facts[`built.shape-${i}-spins`] = shape.spins ? 1 : 0));
  perShape.forEach((r, i) => {
    facts[`built.shape-${i}-min-y`] = r.min;
    facts[`built.shape-${i}-max-y`] = r.max;
  });
  rangeUniforms.forEach((r, i) => {
    facts[`built.shape-${i}-range-min-y`] = r.minY.value as number;
    facts[`built.shape-${i}-range-max-y`] = r.maxY.value as number;
  });
  camera.matrixWorld.elements.forEach((v, i) => (facts[`built.camera-matrix-${i}`] = v));
  rimFresnelMesh.matrixWorld.elements.forEach((v, i) => (facts[`built.rim-matrix-${i}`] = v));

  return {
    draw: views[0]!.draw,
    views,
    passes: () => [
      { name: 'hologram-shells', kind: 'forward-additive', attachments: targets.flatMap((t) => describeTarget(t, () => ['output'])) },
    ],
    nodeCounts: () => ({}),
    facts,
    dispose() {
      for (const t of targets) t.dispose();
      for (const m of materials) m.dispose();
      for (const g of geometries) g.dispose();
      rimGeometry.dispose();
      glitch.dispose();
      coarseGeometry.dispose();
      (farMesh.geometry as THREE.BufferGeometry).dispose();
    },
  };
};

/** `absolute` reads each frame's own time (the seed); `accumulated`, the known mistake, adds one 1/60 s step per drawn frame. */
function sequenceTimes(graph: ArmOf<'hologram'>['graph']): number[] {
  const times = handoverSequenceTimes(graph.timeSeconds);
  return graph.cycleClock === 'accumulated' ? times.map((_, k) => times[0]! + k / 60) : times;
}

/**
 * Run the handover frames into a 16 x 16 probe, reading the renderer's own objects at the first
 * and the last frame: memory counts, the materials and geometries of the render objects drawn,
 * and the world matrix of every drawn shape.
 */
function runSequence(
  renderer: THREE.WebGPURenderer,
  graph: ArmOf<'hologram'>['graph'],
  scene: THREE.Scene,
  drive: (elapsed: number) => HandoverState,
  facts: Record<string, number>,
): HandoverState {
  const probe = hdrTarget(16, 16, 'hologram-sequence');
  const camera = new THREE.PerspectiveCamera(FOV, 1, 0.05, 100);
  camera.position.set(0, 0.3, 6);
  camera.lookAt(0, 0.3, 0);
  const times = sequenceTimes(graph);
  const seen: { materials: Set<unknown>; geometries: Set<unknown> }[] = [];
  let state = drive(times[0]!);
  times.forEach((t, k) => {
    state = drive(t);
    const edge = k === 0 ? 'first' : k === times.length - 1 ? 'last' : null;
    const render = () => {
      renderer.setRenderTarget(probe);
      renderer.render(scene, camera);
    };
    if (!edge) return render();
    const drawn = recordDraws(renderer, render).map((d) => d.object as THREE.Mesh);
    seen.push({ materials: new Set(drawn.map((o) => o.material)), geometries: new Set(drawn.map((o) => o.geometry)) });
    const p = `drawn.hologram-sequence.${edge}`;
    facts[`${p}.draws`] = drawn.length;
    facts[`${p}.geometries`] = renderer.info.memory.geometries;
    facts[`${p}.textures`] = renderer.info.memory.textures;
    for (const o of drawn) o.matrixWorld.elements.forEach((v, i) => (facts[`${p}.${o.name}.matrix-${i}`] = v));
  });
  const [first, last] = seen as [(typeof seen)[0], (typeof seen)[0]];
  facts['drawn.hologram-sequence.frames'] = times.length;
  facts['drawn.hologram-sequence.new-materials'] = [...last.materials].filter((m) => !first.materials.has(m)).length;
  facts['drawn.hologram-sequence.new-geometries'] = [...last.geometries].filter((g) => !first.geometries.has(g)).length;
  probe.dispose();
  return state;
}

/** Slots per row of the glitch audit: vertex i writes the pixel (i % W, i / W). */
const GLITCH_AUDIT_WIDTH = 128;

/**
 * Per-vertex glitch displacement of a shape (the seed's diagnostic "glitch displacement magnitude
 * per vertex"): each vertex of its geometry, placed by the shape's own world matrix, evaluates the
 * shell's glitch at graph.glitchAuditSeconds and writes world y + 8, the gate, and the X and Z
 * offsets + 8 into a float32 target. With the glitch off, gate and offsets are zero.
 */
function glitchAudit(
  renderer: THREE.WebGPURenderer,
  graph: ArmOf<'hologram'>['graph'],
  geometry: THREE.BufferGeometry,
  shape: THREE.Object3D,
  camera: THREE.Camera,
) {
  const count = geometry.attributes.position!.count;
  const rows = Math.ceil(count / GLITCH_AUDIT_WIDTH);
  const position = new THREE.InstancedBufferAttribute(geometry.attributes.position!.array as Float32Array, 3);
  const base = uniform(shape.matrixWorld).mul(vec4(instancedBufferAttribute(position) as unknown as THREE.Node<'vec3'>, 1)).xyz;
  const g = glitched(base, uniform(graph.glitchAuditSeconds));
  const [gate, dx, dz] = graph.glitch ? [g.gate, g.world.x.sub(base.x), g.world.z.sub(base.z)] : [float(0), float(0), float(0)];
  const slot = float(instanceIndex);
  const px = slot.mod(GLITCH_AUDIT_WIDTH).add(0.5).add(positionGeometry.x);
  const py = slot.div(GLITCH_AUDIT_WIDTH).floor().add(0.5).add(positionGeometry.y);
  const material = new THREE.NodeMaterial();
  material.side = THREE.DoubleSide;
  material.vertexNode = vec4(px.div(GLITCH_AUDIT_WIDTH).mul(2).sub(1), float(1).sub(py.div(rows).mul(2)), 0, 1);
  material.fragmentNode = vec4(base.y.add(GLITCH_AUDIT_OFFSET), gate, dx.add(GLITCH_AUDIT_OFFSET), dz.add(GLITCH_AUDIT_OFFSET));
  const quad = new THREE.PlaneGeometry(1, 1);
  const mesh = new THREE.InstancedMesh(quad, material, count);
  mesh.frustumCulled = false;
  const scene = new THREE.Scene();
  scene.add(mesh);
  const target = new THREE.RenderTarget(GLITCH_AUDIT_WIDTH, rows, { type: THREE.FloatType, depthBuffer: false });
  target.texture.name = 'hologram-glitch-audit';
  const view: ReadbackView = {
    name: 'glitch-audit',
    role: 'diagnostic.per-vertex-world-y-plus-8-gate-offset-x-z-plus-8',
    target,
    texelType: 'float32',
    draw: () => {
      shape.updateMatrixWorld();
      const colour = renderer.getClearColor(new THREE.Color());
      const alpha = renderer.getClearAlpha();
      renderer.setRenderTarget(target);
      renderer.setClearColor(0x000000, 0);
      renderer.render(scene, camera);
      renderer.setClearColor(colour, alpha);
    },
  };
  return { view, dispose: () => [quad, material].forEach((d) => d.dispose()) };
}
