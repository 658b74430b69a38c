import { Fn, normalize, screenCoordinate, tan, uniform, vec2, vec3, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { BUILT_FACTS } from '../../shared/facts.js';
import { recordingPipelinesOnFirstDraw, watchPipelines } from '../../shared/page/drawn-objects.js';
import { describeTarget, hdrTarget } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';
import { AURORA, hash2, marchEmission, rayOrigin, slabBounds, slabInterval } from './field.js';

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
  const fov = uniform((graph.fovDeg * Math.PI) / 180);
  const camera = new THREE.PerspectiveCamera(graph.fovDeg, width / height, 0.1, 5000);
  camera.position.set(0, graph.observerHeight, 0);
  camera.rotation.set((graph.pitchDeg * Math.PI) / 180, 0, 0, 'YXZ');
  camera.updateMatrixWorld();
  const basisMatrix = new THREE.Matrix3().setFromMatrix4(camera.matrixWorld);
  const basis = uniform(basisMatrix);

  const viewRay = () => {
    // WebGPU fragment y grows downward; the camera's y grows upward.
    const screen = vec2(screenCoordinate.x.sub(resolution.x.mul(0.5)), resolution.y.mul(0.5).sub(screenCoordinate.y));
    const focal = resolution.y.mul(0.5).div(tan(fov.mul(0.5)));
    return normalize(basis.mul(vec3(screen.x, screen.y, focal.negate())));
  };

  const emission = Fn(() => {
    const jitter = hash2(screenCoordinate.xy.add(vec2(time.mul(13), time.mul(27))));
    const e = marchEmission(viewRay(), {
      steps,
      jitter,
      fieldTime: time,
      intensity,
      observerHeight,
      footprint: graph.footprint,
      accumulation: graph.accumulation,
    });
    return vec4(e, 1);
  });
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
  const drawMask = () => {
    renderer.setRenderTarget(maskTarget);
    mask.quad.render(renderer);
  };
  const views: ReadbackView[] = [
    { name: 'hdr', role: 'final-hdr', target: hdr, texelType: 'float16', draw: drawFirst },
    ...stepViews,
    { name: 'hit-mask', role: 'diagnostic.finite-box-hit-mask', target: maskTarget, texelType: 'float16', draw: drawMask },
  ];

  const { lower, upper } = slabBounds(graph.footprint);
  return {
    draw: drawFirst,
    views,
    passes: () => [
      { name: 'aurora-raymarch', kind: 'fullscreen', attachments: describeTarget(hdr, () => ['output']) },
      { name: 'aurora-hit-mask', kind: 'diagnostic', attachments: describeTarget(maskTarget, () => ['output']) },
    ],
    nodeCounts: () => ({}),
    facts: Object.assign(pipelineState, {
      'built.aurora-steps': steps.value as number,
      ...cameraFacts(basisMatrix, camera.position, fov.value as number),
      ...boundsFacts(lower, upper),
      'built.aurora-observer-y': observerHeight.value as number,
      'built.aurora-origin-advance': AURORA.originAdvance,
    }),
    dispose() {
      for (const v of views) v.target.dispose();
      main.material.dispose();
      mask.material.dispose();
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
