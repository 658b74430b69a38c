import { uniform } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { BUILT_FACTS } from '../../shared/facts.js';
import { recordingPipelinesOnFirstDraw, watchPipelines } from '../../shared/page/drawn-objects.js';
import { describeTarget, hdrTarget } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';
import { HOLOGRAM_FACTS } from '../facts.js';
import { type HandoverUniforms, type ShellOptions, shellMaterial } from './material.js';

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

  // Absolute-time cycle: index = floor(elapsed * speed) % count, progress = min((elapsed - start) / 1.5, 1).
  const cycle = Math.floor(graph.timeSeconds * HANDOVER.cycleSpeed);
  const current = cycle % SHAPES.length;
  const next = (current + 1) % SHAPES.length;
  const progress = Math.min((graph.timeSeconds - cycle / HANDOVER.cycleSpeed) / HANDOVER.sweepSeconds, 1);
  u.current.value = current;
  u.next.value = next;
  u.progress.value = progress;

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
    rimNormal: graph.rimNormal,
    fresnelIncidence: graph.fresnelIncidence,
  };
  const materials: THREE.NodeMaterial[] = [];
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
    if (SHAPES[i]!.spins) mesh.rotation.set(graph.timeSeconds * HANDOVER.spin, graph.timeSeconds * HANDOVER.spin, 0);
    return mesh;
  };
  const sceneOf = (...meshes: THREE.Object3D[]) => {
    const s = new THREE.Scene();
    s.add(...meshes);
    return s;
  };
  const handover = sceneOf(shapeMesh(0, { output: 'additive', gated: true }), shapeMesh(1, { output: 'additive', gated: true }));
  const alone = SHAPES.map((_, i) => sceneOf(shapeMesh(i, { output: 'additive', gated: false })));
  const heights = [current, next].map((i) => sceneOf(shapeMesh(i, { output: 'height', gated: true })));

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

  const targets: THREE.RenderTarget[] = [];
  const facts: Record<string, number> = {};
  const view = (name: string, role: string, scene: THREE.Scene): ReadbackView => {
    const target = hdrTarget(width, height, `hologram-${name}`);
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
    return { name, role, target, texelType: 'float16', draw };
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
      coarseGeometry.dispose();
      (farMesh.geometry as THREE.BufferGeometry).dispose();
    },
  };
};
