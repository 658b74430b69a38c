import { uniform, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { type DrawnObject, pipelineFacts, recordDraws, watchPipelines } from '../../shared/page/drawn-objects.js';
import { describeTarget } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';
import { sampledVertices, WAKE_LAYERS } from '../samples.js';
import { depthMaterial, type ShellOutput, type ShellUniforms, shellMaterial, type WakeOutput, wakeMaterial } from './materials.js';
import { type WakeShape, wakeGeometry } from './wake-geometry.js';

/** The ship: an ellipsoid hull 1.5 long along x (radii 0.75, 0.16, 0.32), at the origin. */
const HULL: [number, number, number] = [0.75, 0.16, 0.32];
/** Wake profile relative to ship length (seed): profile length 0.74, radius 0.068, trail 1.55. */
const PROFILE = { length: 0.74, radius: 0.068, trail: 1.55 } as const;
/** Haze 40 x 20, radius 1.2x, length 1.05x; lobes 28 x 14, half profile, length 0.88x (seed). */
const HAZE = { radial: 40, longitudinal: 20, radius: 1.2, trail: 1.05 } as const;
const LOBE = { radial: 28, longitudinal: 14, profile: 0.5, trail: 0.88 } as const;
/** The two side lobes' asymmetry (this graph's: the seed gives none): offset along the profile and yaw. */
const LOBE_SIDES = { 'lobe-left': { offset: -0.6, yaw: 0.22 }, 'lobe-right': { offset: 0.5, yaw: -0.14 } } as const;
const FOV = 45;
const NEARLY_PARALLEL = 1e-3;
/** The wake noise views are drawn again this much later: their change over it is the noise's speed. */
const NOISE_DT = 0.05;

/**
 * Ship-conforming reentry plasma. The shell is the ship mesh cloned and scaled; the wake frame is
 * built at the hull's support point along the fall direction. Views: the composite, the same
 * without wakes, occluder and wake depth (depth-test-off validation), the shell's world position,
 * normal, masks and each colour term, the haze and lobes with and without their opacity, and the
 * core's and haze's longitudinal noise (now and NOISE_DT later), the core's front gate and tail fade,
 * profile term, Fresnel and each colour term, world position and normal; the ship's depth and the composite's overdraw
 * (fragments per pixel of the shell and of the wakes, each with its built depth state, behind the
 * ship's depth and an opaque probe quad over the left half of the view).
 * Facts are read from what the renderer drew in the composite: its render objects' meshes and
 * the GPU pipeline descriptors they were drawn with.
 */
export const buildReentry: ArmBuilder<'reentry'> = (renderer, arm) => {
  watchPipelines(renderer);
  const { graph: g, width, height } = arm;
  const shipGeometry = new THREE.SphereGeometry(1, 128, 64).scale(...HULL);
  shipGeometry.computeBoundingBox();
  const shipLength = shipGeometry.boundingBox!.max.x - shipGeometry.boundingBox!.min.x;
  const shipMaterial = new THREE.MeshBasicNodeMaterial({ color: 0x15171c });

  const fall = new THREE.Vector3(...g.fallDirection).normalize();
  const origin = new THREE.Vector3();
  if (g.wakeOrigin === 'support-point') {
    const v = new THREE.Vector3();
    let best = -Infinity;
    const pos = shipGeometry.attributes.position!;
    for (let k = 0; k < pos.count; k++) {
      const d = v.fromBufferAttribute(pos, k).dot(fall);
      if (d > best) {
        best = d;
        origin.copy(v);
      }
    }
  }
  // Wake frame: forward = fall, up = local up projected off it (local right when nearly parallel), right = up x forward.
  const up = new THREE.Vector3(0, 1, 0).addScaledVector(fall, -fall.y);
  if (g.wakeFrameFallback === 'local-right' && up.length() < NEARLY_PARALLEL) up.set(1, 0, 0).addScaledVector(fall, -fall.x);
  up.normalize();
  const right = new THREE.Vector3().crossVectors(up, fall);
  const frame = new THREE.Matrix4().makeBasis(right, up, fall).setPosition(origin);

  const S = shipLength;
  const lobeShape: WakeShape = {
    radialSegments: LOBE.radial,
    longitudinalSegments: LOBE.longitudinal,
    profileLength: PROFILE.length * LOBE.profile * S,
    profileRadius: PROFILE.radius * LOBE.profile * S,
    trailLength: PROFILE.trail * LOBE.trail * S,
    expansion: g.expansion,
  };
  const shapes: Record<(typeof WAKE_LAYERS)[number], WakeShape> = {
    core: {
      radialSegments: g.coreRadialSegments,
      longitudinalSegments: g.coreLongitudinalSegments,
      profileLength: PROFILE.length * S,
      profileRadius: PROFILE.radius * S,
      trailLength: PROFILE.trail * S,
      expansion: g.expansion,
    },
    haze: {
      radialSegments: HAZE.radial,
      longitudinalSegments: HAZE.longitudinal,
      profileLength: PROFILE.length * S,
      profileRadius: PROFILE.radius * HAZE.radius * S,
      trailLength: PROFILE.trail * HAZE.trail * S,
      expansion: g.expansion,
    },
    // The two lobes share one shape; their placement differs (LOBE_SIDES).
    'lobe-left': lobeShape,
    'lobe-right': lobeShape,
  };
  const geometries = Object.fromEntries(WAKE_LAYERS.map((l) => [l, wakeGeometry(shapes[l])])) as Record<
    (typeof WAKE_LAYERS)[number],
    THREE.BufferGeometry
  >;
  const placement = (layer: (typeof WAKE_LAYERS)[number]) => {
    if (layer === 'core' || layer === 'haze') return frame.clone();
    const side = LOBE_SIDES[layer];
    return frame.clone().multiply(new THREE.Matrix4().makeRotationY(side.yaw).setPosition(side.offset * (PROFILE.length / 2) * S, 0, 0));
  };

  const time = uniform(g.timeSeconds);
  const later = uniform(g.timeSeconds + NOISE_DT);
  const u: ShellUniforms = { fall: uniform(fall.clone()), time, externalFlow: uniform(g.externalFlow) };
  const materials: THREE.Material[] = [shipMaterial];
  const keep = <M extends THREE.Material>(m: M) => {
    materials.push(m);
    return m;
  };
  const shellGeometry = g.shellShape === 'sphere' ? new THREE.SphereGeometry(S / 2, 64, 32) : null;
  const ship = () => Object.assign(new THREE.Mesh(shipGeometry, shipMaterial), { name: 'ship' });
  const shell = (output: ShellOutput) => {
    const m = keep(shellMaterial(u, { output, facingLow: g.facingLow, facingHigh: g.facingHigh, pass: g.passState }));
    // The seed's clone of the actual ship mesh (its geometry shared), scaled about the ship's origin.
    const mesh = shellGeometry ? new THREE.Mesh(shellGeometry, m) : (ship().clone() as THREE.Mesh);
    mesh.material = m;
    mesh.name = 'shell';
    mesh.scale.setScalar(g.shellScale);
    return mesh;
  };
  const wakeStyle = {
    core: { opacity: 1, speed: 1.0, scale: 1.0 },
    haze: { opacity: g.hazeOpacity, speed: 0.6, scale: 0.55 },
    'lobe-left': { opacity: g.lobeOpacity, speed: 1.3, scale: 1.6 },
    'lobe-right': { opacity: g.lobeOpacity, speed: 1.3, scale: 1.6 },
  };
  const wake = (layer: (typeof WAKE_LAYERS)[number], output: WakeOutput | 'depth' | 'geometry' | 'normal', clock = time) => {
    const m = keep(
      output === 'depth'
        ? depthMaterial()
        : output === 'geometry' || output === 'normal'
          ? shellMaterial(u, { output, facingLow: g.facingLow, facingHigh: g.facingHigh, pass: g.passState })
          : wakeMaterial(clock, { output, pass: g.passState, ...wakeStyle[layer] }),
    );
    const mesh = new THREE.Mesh(geometries[layer], m);
    mesh.name = layer;
    mesh.matrixAutoUpdate = false;
    mesh.matrix.copy(placement(layer));
    return mesh;
  };
  const center = origin.clone().addScaledVector(fall, -PROFILE.trail * S * 0.5);
  const occluderGeometry = new THREE.BoxGeometry(0.7, 0.7, 0.7);
  const occluderMaterial = keep(new THREE.MeshBasicNodeMaterial({ color: 0x303840 }));
  const occluderAt = center.clone().add(new THREE.Vector3(0, 0, g.occluder === 'in-front' ? 1.5 : -1.6));
  const occluder = (material: THREE.Material = occluderMaterial) =>
    Object.assign(new THREE.Mesh(occluderGeometry, material), { name: 'occluder' })
      .translateX(occluderAt.x)
      .translateY(occluderAt.y)
      .translateZ(occluderAt.z);

  const composed = g.composition === 'composed';
  const wakes = (
    output: 'additive' | 'unit' | 'depth',
    layers: readonly (typeof WAKE_LAYERS)[number][] = composed ? WAKE_LAYERS : ['core'],
  ) => layers.map((l) => wake(l, output));
  const sceneOf = (...meshes: THREE.Object3D[]) => {
    const s = new THREE.Scene();
    s.add(...meshes);
    return s;
  };
  const depth = keep(depthMaterial());
  // Overdraw: each composite layer adds 1 per fragment (R shell, G wakes) with the depth state it was built with, over the ship's depth.
  const counted = (mesh: THREE.Mesh, channel: 0 | 1) => {
    const built = mesh.material as THREE.Material;
    const m = keep(new THREE.NodeMaterial());
    m.fragmentNode = vec4(channel === 0 ? 1 : 0, channel, 0, 1);
    m.transparent = true;
    m.blending = THREE.AdditiveBlending;
    for (const k of ['depthTest', 'depthWrite', 'side', 'polygonOffset', 'polygonOffsetFactor', 'polygonOffsetUnits'] as const)
      (m as unknown as Record<string, unknown>)[k] = built[k];
    mesh.material = m;
    return mesh;
  };
  const shipDepthOnly = keep(new THREE.MeshBasicNodeMaterial({ colorWrite: false }));
  // A depth probe: an opaque quad just in front of the camera over the left half of the view, B = 1 where it covers.
  const probeGeometry = new THREE.PlaneGeometry(0.25, 0.5);
  const probeMaterial = keep(new THREE.NodeMaterial());
  probeMaterial.fragmentNode = vec4(0, 0, 1, 1);
  const depthProbe = () => {
    const q = new THREE.Mesh(probeGeometry, probeMaterial);
    q.position.copy(camera.position);
    q.quaternion.copy(camera.quaternion);
    return q.translateZ(-0.2).translateX(-0.125);
  };

  const camera = new THREE.PerspectiveCamera(FOV, width / height, 0.05, 50);
  camera.position.copy(center).add(new THREE.Vector3(0, 0.9, 3.6));
  camera.lookAt(center);
  camera.updateMatrixWorld();

  const facts: Record<string, number> = {};
  // The eye the views are drawn from: the shell's Fresnel terms are read against it.
  (['x', 'y', 'z'] as const).forEach((a, c) => (facts[`drawn.camera.world-${a}`] = camera.matrixWorld.elements[12 + c]!));

  const targets: THREE.RenderTarget[] = [];
  const view = (
    name: string,
    role: string,
    scene: THREE.Scene,
    texelType: 'float16' | 'float32' = 'float16',
    record = false,
  ): ReadbackView => {
    const target = new THREE.RenderTarget(width, height, {
      type: texelType === 'float32' ? THREE.FloatType : THREE.HalfFloatType,
      depthBuffer: true,
    });
    target.texture.name = `reentry-${name}`;
    targets.push(target);
    let first = record;
    const render = () => {
      const colour = renderer.getClearColor(new THREE.Color());
      const alpha = renderer.getClearAlpha();
      renderer.setRenderTarget(target);
      renderer.setClearColor(0x000000, 0);
      renderer.render(scene, camera);
      renderer.setClearColor(colour, alpha);
    };
    const draw = () => {
      if (!first) return render();
      first = false;
      drawnFacts(recordDraws(renderer, render), facts);
    };
    return { name, role, target, texelType, draw };
  };
  const views: ReadbackView[] = [
    view('hdr', 'final-hdr', sceneOf(ship(), occluder(), ...(composed ? [shell('additive')] : []), ...wakes('additive')), 'float16', true),
    view('no-wake', 'diagnostic.composite-without-wakes', sceneOf(ship(), occluder(), ...(composed ? [shell('additive')] : []))),
    view('occluder-depth', 'diagnostic.unrelated-occluder-view-depth', sceneOf(occluder(depth)), 'float32'),
    view('wake-depth', 'diagnostic.wake-view-depth', sceneOf(...wakes('depth')), 'float32'),
    view('ship-depth', 'diagnostic.ship-view-depth', sceneOf(new THREE.Mesh(shipGeometry, depth)), 'float32'),
    view(
      'overdraw',
      'diagnostic.overdraw-fragments-shell-r-wakes-g-depth-probe-b',
      sceneOf(
        new THREE.Mesh(shipGeometry, shipDepthOnly),
        depthProbe(),
        ...(composed ? [counted(shell('additive'), 0)] : []),
        ...wakes('additive').map((w) => counted(w, 1)),
      ),
      'float32',
    ),
    view('shell-geometry', 'diagnostic.shell-world-position', sceneOf(shell('geometry')), 'float32'),
    view('shell-normal', 'diagnostic.shell-world-normal', sceneOf(shell('normal')), 'float32'),
    view('shell-masks', 'diagnostic.shell-facing-mask-coarse-fine-noise', sceneOf(shell('masks')), 'float32'),
    ...(['core', 'envelope', 'sheath', 'shock'] as const).map((t) =>
      view(`shell-${t}`, `diagnostic.shell-${t}-emission`, sceneOf(shell(t))),
    ),
    view('haze', 'diagnostic.haze-emission', sceneOf(wake('haze', 'additive'))),
    view('haze-unit', 'diagnostic.haze-emission-unit-opacity', sceneOf(wake('haze', 'unit'))),
    view('lobes', 'diagnostic.lobe-emission', sceneOf(wake('lobe-left', 'additive'), wake('lobe-right', 'additive'))),
    view('lobes-unit', 'diagnostic.lobe-emission-unit-opacity', sceneOf(wake('lobe-left', 'unit'), wake('lobe-right', 'unit'))),
    ...(['core', 'haze'] as const).flatMap((l) => [
      view(`${l}-noise`, `diagnostic.${l}-wake-t-coarse-fine-noise`, sceneOf(wake(l, 'noise')), 'float32'),
      view(`${l}-noise-later`, `diagnostic.${l}-wake-t-coarse-fine-noise-${NOISE_DT}-s-later`, sceneOf(wake(l, 'noise', later)), 'float32'),
    ]),
    view('core-fades', 'diagnostic.core-wake-t-front-gate-tail-fade', sceneOf(wake('core', 'fades')), 'float32'),
    view('core-profile', 'diagnostic.core-wake-t-profile-term-fresnel', sceneOf(wake('core', 'profile')), 'float32'),
    ...(['core-colour', 'envelope-colour', 'filament-colour'] as const).map((c) =>
      view(`core-${c}`, `diagnostic.core-wake-${c}-term`, sceneOf(wake('core', c)), 'float32'),
    ),
    view('core-geometry', 'diagnostic.core-wake-world-position', sceneOf(wake('core', 'geometry')), 'float32'),
    view('core-normal', 'diagnostic.core-wake-world-normal', sceneOf(wake('core', 'normal')), 'float32'),
  ];

  return {
    draw: views[0]!.draw,
    views,
    passes: () => [
      { name: 'reentry-layers', kind: 'forward-additive', attachments: targets.flatMap((t) => describeTarget(t, () => ['output'])) },
    ],
    nodeCounts: () => ({}),
    facts,
    dispose() {
      for (const t of targets) t.dispose();
      for (const m of materials) m.dispose();
      for (const geometry of [
        shipGeometry,
        occluderGeometry,
        probeGeometry,
        ...Object.values(geometries),
        ...(shellGeometry ? [shellGeometry] : []),
      ])
        geometry.dispose();
    },
  };
};

/** What the composite drew, from its render objects: layer counts, pipeline state, matrices, buffers. */
function drawnFacts(drawn: DrawnObject[], facts: Record<string, number>): void {
  const byName = new Map<string, THREE.Mesh>();
  for (const { object, pipeline } of drawn) {
    const n = object.name;
    if (!n) continue;
    const k = facts[`drawn.layers.${n}`] ?? 0;
    facts[`drawn.layers.${n}`] = k + 1;
    // Every render object of a mesh keeps its own pipeline state (three may draw one mesh in two passes).
    if (pipeline) pipelineFacts(`drawn.${n}.pass-${k}`, pipeline, facts);
    if (byName.has(n)) continue;
    const mesh = object as THREE.Mesh;
    byName.set(n, mesh);
    const geometry = mesh.geometry;
    facts[`drawn.${n}.vertex-count`] = geometry.attributes.position!.count;
    facts[`drawn.${n}.index-count`] = geometry.index?.count ?? 0;
    mesh.matrixWorld.elements.forEach((v, i) => (facts[`drawn.${n}.matrix-${i}`] = v));
  }
  const ship = byName.get('ship');
  if (ship) {
    const box = new THREE.Box3().setFromBufferAttribute(ship.geometry.attributes.position as THREE.BufferAttribute);
    (['x', 'y', 'z'] as const).forEach((a) => {
      facts[`drawn.ship.min-${a}`] = box.min[a];
      facts[`drawn.ship.max-${a}`] = box.max[a];
    });
  }
  const shell = byName.get('shell');
  if (ship && shell) {
    const a = ship.geometry.attributes.position!.array;
    const b = shell.geometry.attributes.position!.array;
    facts['drawn.shell.shares-ship-vertices'] = a.length === b.length && a.every((v, i) => v === b[i]) ? 1 : 0;
  }
  for (const layer of WAKE_LAYERS) {
    const mesh = byName.get(layer);
    if (!mesh) continue;
    const shape = mesh.geometry.attributes.uv!;
    // R and L of the drawn tube from its own uv rows: the first ring ends where u returns to 1.
    let R = 0;
    while (R < shape.count && shape.getX(R) < 1) R++;
    const L = Math.round(shape.count / (R + 1)) - 1;
    const pos = mesh.geometry.attributes.position!;
    for (const [i, j] of sampledVertices(R, L)) {
      const k = j * (R + 1) + i;
      (['x', 'y', 'z'] as const).forEach((a, c) => (facts[`drawn.${layer}.vertex-${i}-${j}-${a}`] = pos.getComponent(k, c)));
    }
  }
}
