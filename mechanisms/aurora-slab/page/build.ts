import { Fn, floor, mix, normalize, screenCoordinate, tan, uniform, vec2, vec3, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { BUILT_FACTS } from '../../shared/facts.js';
import { recordingPipelinesOnFirstDraw, watchPipelines } from '../../shared/page/drawn-objects.js';
import { describeTarget, floatTarget, hdrTarget } from '../../shared/page/targets.js';
import type { ArmBuilder, GraphOf, ReadbackView } from '../../shared/page/types.js';
import { AURORA, curtainTerms, densityProbePoint, hash2, type MarchOptions, march, rayOrigin, slabBounds, slabInterval } from './field.js';

/** The diagnostic material's outputs, one per view. */
const DIAGNOSTIC = {
  interval: 0,
  samples: 1,
  radiance: 2,
  ray: 3,
  densityQ: 4,
  densityTerms: 5,
  densityShape: 6,
  unitRadiance: 7,
} as const;
/** The later frame clock the jitter is read at again (one 60 Hz frame on). */
const NEXT_FRAME_SECONDS = 1 / 60;

/** The screen material's uniforms: drawing-buffer size, vertical FOV (rad), camera world basis, steps, the frame clock and the field's inputs. */
export interface ScreenUniforms {
  resolution: THREE.Node<'vec2'>;
  fov: THREE.Node<'float'>;
  basis: THREE.Node<'mat3'>;
  steps: THREE.Node<'int'>;
  time: THREE.Node<'float'>;
  intensity: THREE.Node<'float'>;
  observerHeight: THREE.Node<'float'>;
}

/**
 * The screen material's ray and march: the raster camera ray (screen = fragCoord - resolution / 2,
 * focal = resolution.y / 2 / tan(fov / 2), ray = normalize(basis (screen, -focal))) and one jitter per
 * pixel and frame, hash2(fragCoord + (13, 27) time), the frame clock also the field's time.
 */
export function screenMarch(u: ScreenUniforms, graph: Pick<GraphOf<'aurora-slab'>, 'footprint' | 'accumulation' | 'startJitter'>) {
  const viewRay = () => {
    // WebGPU fragment y grows downward; the camera's y grows upward.
    const screen = vec2(screenCoordinate.x.sub(u.resolution.x.mul(0.5)), u.resolution.y.mul(0.5).sub(screenCoordinate.y));
    const focal = u.resolution.y.mul(0.5).div(tan(u.fov.mul(0.5)));
    return normalize(u.basis.mul(vec3(screen.x, screen.y, focal.negate())));
  };
  const marchOptions = (): MarchOptions => ({
    steps: u.steps,
    jitter: hash2(screenCoordinate.xy.add(vec2(u.time.mul(13), u.time.mul(27)))),
    fieldTime: u.time,
    intensity: u.intensity,
    observerHeight: u.observerHeight,
    footprint: graph.footprint,
    accumulation: graph.accumulation,
    startJitter: graph.startJitter,
  });
  return { viewRay, marchOptions };
}

/**
 * The perspective aurora material: the raster camera ray from drawing-buffer size, vertical FOV
 * and the camera's world basis, marched through the shared emitting field. Views: the HDR
 * emission at the graph's steps and at each reference count, and the finite-box hit mask.
 */
export const buildAuroraSlab: ArmBuilder<'aurora-slab'> = (renderer, arm) => {
  watchPipelines(renderer);
  const { graph, width, height } = arm;
  const steps = uniform(graph.steps, 'int');
  const time = uniform(graph.timeSeconds);
  const intensity = uniform(graph.intensity);
  const observerHeight = uniform(graph.observerHeight);
  const resolution = uniform(new THREE.Vector2(width, height));
  // The known mistake gives the material a FOV the raster camera does not have.
  const fov = uniform(((graph.rayCamera === 'fov-mismatch' ? 0.75 : 1) * graph.fovDeg * Math.PI) / 180);
  const camera = new THREE.PerspectiveCamera(graph.fovDeg, width / height, 0.1, 5000);
  camera.position.set(0, graph.observerHeight, 0);
  camera.rotation.set((graph.pitchDeg * Math.PI) / 180, 0, 0, 'YXZ');
  camera.updateMatrixWorld();
  const basisMatrix = new THREE.Matrix3().setFromMatrix4(camera.matrixWorld);
  const basis = uniform(basisMatrix);

  const { viewRay, marchOptions } = screenMarch({ resolution, fov, basis, steps, time, intensity, observerHeight }, graph);
  const emission = Fn(() => vec4(march(viewRay(), marchOptions()).emission, 1));
  // Diagnostics of the same march and field, one output per view, chosen by a uniform. The outputs
  // are split by what they evaluate (the march, the density's terms at fixed world points
  // (densityProbePoint), the unit-density march) so a view's draw runs only the pass it reads.
  const diagnosticMode = uniform(0, 'int');
  const byMode = (first: number, outputs: THREE.Node<'vec4'>[]) =>
    outputs.slice(1).reduce((acc, v, i) => diagnosticMode.equal(first + i + 1).select(v, acc), outputs[0]!);
  const marchDiagnostic = Fn(() => {
    const dir = viewRay();
    const o = marchOptions();
    const m = march(dir, o);
    return byMode(DIAGNOSTIC.interval, [
      vec4(m.entry, m.exit, m.stepLength, m.accepted),
      vec4(m.first, m.last, o.jitter, m.count),
      vec4(m.radiance, 1),
      vec4(dir, 1),
    ]);
  });
  const fieldDiagnostic = Fn(() => {
    const c = curtainTerms(densityProbePoint(floor(screenCoordinate.xy), resolution), time.mul(AURORA.animationSpeed));
    return byMode(DIAGNOSTIC.densityQ, [
      vec4(c.q, c.warpNoise),
      vec4(c.octaves[0], c.octaves[1], c.octaves[2], c.base),
      vec4(c.shapeNoise, c.density, 0, 1),
    ]);
  });
  const unitDensityDiagnostic = Fn(() => vec4(march(viewRay(), { ...marchOptions(), unitDensity: true }).radiance, 1));
  // Diagnostic: 1 where the ray's slab interval is accepted, 0 elsewhere (same ray, same box test).
  const hitMask = Fn(() => {
    const dir = viewRay();
    const hit = slabInterval(rayOrigin(observerHeight, dir), dir, graph.footprint).z;
    return vec4(hit, hit, hit, 1);
  });

  const quadOf = (node: THREE.Node) => {
    const material = new THREE.NodeMaterial();
    material.fragmentNode = node;
    material.depthTest = false;
    material.depthWrite = false;
    return { material, quad: new THREE.QuadMesh(material) };
  };
  const main = quadOf(emission());
  // The curtain is emission added over whatever is behind it (seed: additive, depth test and write off).
  main.material.transparent = true;
  main.material.blending = THREE.AdditiveBlending;
  const mask = quadOf(hitMask());
  // The scene without the aurora: a non-black backdrop the emission is composited over.
  const backdrop = quadOf(Fn(() => vec4(backdropColour(screenCoordinate.y.div(resolution.y)), 1))());
  const diagnosticQuads = [quadOf(marchDiagnostic()), quadOf(fieldDiagnostic()), quadOf(unitDensityDiagnostic())];
  const diagnosticQuadOf = (mode: number) => diagnosticQuads[mode < DIAGNOSTIC.densityQ ? 0 : mode < DIAGNOSTIC.unitRadiance ? 1 : 2]!;
  const hdr = hdrTarget(width, height, 'aurora-hdr');
  const maskTarget = hdrTarget(width, height, 'aurora-hit-mask');
  const drawAt = (target: THREE.RenderTarget, n: number) => () => {
    steps.value = n;
    renderer.setRenderTarget(target);
    main.quad.render(renderer);
  };
  const pipelineState: Record<string, number> = {};
  const drawFirst = recordingPipelinesOnFirstDraw(renderer, drawAt(hdr, graph.steps), 'drawn.aurora', pipelineState);

  const stepViews: ReadbackView[] = graph.referenceSteps.map((n) => {
    const target = hdrTarget(width, height, `aurora-hdr-steps-${n}`);
    return { name: `hdr-steps-${n}`, role: `steps.${n}`, target, texelType: 'float16', draw: drawAt(target, n) };
  });
  const backdropTarget = hdrTarget(width, height, 'aurora-backdrop');
  const compositeTarget = hdrTarget(width, height, 'aurora-composite');
  const drawBackdrop = (target: THREE.RenderTarget) => () => {
    renderer.setRenderTarget(target);
    backdrop.quad.render(renderer);
  };
  // The aurora's own pass added over the backdrop already in the target (no clear in between).
  const drawComposite = () => {
    drawBackdrop(compositeTarget)();
    const autoClear = renderer.autoClear;
    renderer.autoClear = false;
    drawAt(compositeTarget, graph.steps)();
    renderer.autoClear = autoClear;
  };
  const drawMask = () => {
    renderer.setRenderTarget(maskTarget);
    mask.quad.render(renderer);
  };
  const diagnosticView = (name: string, role: string, mode: number, clockOffset = 0): ReadbackView => {
    const target = floatTarget(width, height, `aurora-${name}`);
    const draw = () => {
      steps.value = graph.steps;
      diagnosticMode.value = mode;
      time.value = graph.timeSeconds + clockOffset;
      renderer.setRenderTarget(target);
      diagnosticQuadOf(mode).quad.render(renderer);
      time.value = graph.timeSeconds;
    };
    return { name, role, target, texelType: 'float32', draw };
  };
  const views: ReadbackView[] = [
    { name: 'hdr', role: 'final-hdr', target: hdr, texelType: 'float16', draw: drawFirst },
    ...stepViews,
    { name: 'hit-mask', role: 'diagnostic.finite-box-hit-mask', target: maskTarget, texelType: 'float16', draw: drawMask },
    diagnosticView('ray-interval', 'diagnostic.ray-entry-exit-step-length', DIAGNOSTIC.interval),
    diagnosticView('ray-samples', 'diagnostic.first-last-sample-jitter-count', DIAGNOSTIC.samples),
    diagnosticView(
      'ray-samples-next-frame',
      'diagnostic.first-last-sample-jitter-count-next-frame',
      DIAGNOSTIC.samples,
      NEXT_FRAME_SECONDS,
    ),
    diagnosticView('radiance-raw', 'diagnostic.radiance-before-multiplier', DIAGNOSTIC.radiance),
    diagnosticView('ray-direction', 'diagnostic.material-ray-direction', DIAGNOSTIC.ray),
    diagnosticView('density-q', 'diagnostic.density-warped-coordinate', DIAGNOSTIC.densityQ),
    diagnosticView('density-octaves', 'diagnostic.density-octaves-base', DIAGNOSTIC.densityTerms),
    diagnosticView('density-raw', 'diagnostic.raw-density-before-colour', DIAGNOSTIC.densityShape),
    diagnosticView('unit-density-radiance', 'diagnostic.radiance-of-unit-density', DIAGNOSTIC.unitRadiance),
    {
      name: 'backdrop',
      role: 'diagnostic.scene-with-aurora-disabled',
      target: backdropTarget,
      texelType: 'float16',
      draw: drawBackdrop(backdropTarget),
    },
    { name: 'composite', role: 'diagnostic.aurora-over-scene', target: compositeTarget, texelType: 'float16', draw: drawComposite },
  ];

  const { lower, upper } = slabBounds(graph.footprint);
  return {
    draw: drawFirst,
    views,
    passes: () => [
      { name: 'aurora-raymarch', kind: 'fullscreen', attachments: describeTarget(hdr, () => ['output']) },
      { name: 'aurora-hit-mask', kind: 'diagnostic', attachments: describeTarget(maskTarget, () => ['output']) },
      {
        name: 'aurora-diagnostics',
        kind: 'diagnostic',
        attachments: views.slice(2 + stepViews.length).flatMap((v) => describeTarget(v.target, () => ['output'])),
      },
    ],
    nodeCounts: () => ({}),
    facts: Object.assign(pipelineState, {
      'built.aurora-steps': steps.value as number,
      ...cameraFacts(basisMatrix, camera.position, (camera.fov * Math.PI) / 180),
      'built.aurora-next-frame-seconds': NEXT_FRAME_SECONDS,
      ...boundsFacts(lower, upper),
      'built.aurora-observer-y': observerHeight.value as number,
      'built.aurora-origin-advance': AURORA.originAdvance,
    }),
    dispose() {
      for (const v of views) v.target.dispose();
      main.material.dispose();
      mask.material.dispose();
      backdrop.material.dispose();
      for (const d of diagnosticQuads) d.material.dispose();
    },
  };
};

/** The camera the material actually used, so Node can rebuild each pixel's ray. */
export function cameraFacts(basis: THREE.Matrix3, position: THREE.Vector3, fovRad: number): Record<string, number> {
  const out: Record<string, number> = {
    [BUILT_FACTS.cameraFovRad]: fovRad,
    'built.camera-x': position.x,
    'built.camera-y': position.y,
    'built.camera-z': position.z,
  };
  // Matrix3.elements is column-major: element [c*3 + r] is row r, column c.
  basis.elements.forEach((v, i) => (out[`built.camera-basis-${i % 3}${Math.floor(i / 3)}`] = v));
  return out;
}

export function boundsFacts(lower: readonly number[], upper: readonly number[]): Record<string, number> {
  const out: Record<string, number> = {};
  ['x', 'y', 'z'].forEach((axis, i) => {
    out[`built.slab-lower-${axis}`] = lower[i]!;
    out[`built.slab-upper-${axis}`] = upper[i]!;
  });
  return out;
}

/** A dusk sky by screen height (0 top, 1 bottom): bright enough that any attenuation of it shows. */
const backdropColour = (v: THREE.Node<'float'>) => mix(vec3(0.08, 0.12, 0.3), vec3(0.9, 0.6, 0.4), v);
