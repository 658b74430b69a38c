import { cos, Fn, float, floor, max, screenCoordinate, sin, uniform, vec2, vec3, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { boundsFacts, screenMarch } from '../../aurora-slab/page/build.js';
import { AURORA, hash2, march, slabBounds } from '../../aurora-slab/page/field.js';
import { recordingPipelinesOnFirstDraw, watchPipelines } from '../../shared/page/drawn-objects.js';
import { describeTarget, floatTarget, hdrTarget } from '../../shared/page/targets.js';
import type { ArmBuilder, ReadbackView } from '../../shared/page/types.js';
import { AURORA_PROBE_FACTS } from '../facts.js';

/** Seed probe contract: four supersample offsets (texels) and the elevation span in radians. */
export const PROBE_OFFSETS = [
  [-0.25, -0.25],
  [0.25, -0.25],
  [-0.25, 0.25],
  [0.25, 0.25],
] as const;
export const PROBE_ELEVATION_SPAN = 1.5407;
/**
 * The probe texel whose first supersample the screen material reproduces exactly: its jitter key,
 * texel + 0 x 3.7 = (7, 14), is the screen's at fragment (0.5, 0.5) and frame time 0.5 s,
 * (0.5, 0.5) + 0.5 (13, 27); no other texel of the 32 x 16 probe has a frame time that matches.
 */
export const SCREEN_MATCH = { texel: [7, 14], seconds: 0.5 } as const;

/**
 * The upper-hemisphere equirect radiance probe of the same emitting field: every texel averages
 * four rays, each jittered by a hash of its texel plus sampleIndex*3.7, so it is static in time.
 * Rows: v = 1 at the top (readback row 0), v = 0 at the horizon.
 */
export const buildAuroraProbe: ArmBuilder<'aurora-probe'> = (renderer, arm) => {
  watchPipelines(renderer);
  const { graph, width, height } = arm;
  const steps = uniform(graph.steps, 'int');
  const fieldTime = uniform(graph.timeSeconds);
  // The clock a frame is drawn at; only the known mistake lets it reach the probe's jitter.
  const frameTime = uniform(graph.timeSeconds);
  const intensity = uniform(graph.intensity);
  const observerHeight = uniform(graph.observerHeight);
  const size = uniform(new THREE.Vector2(width, height));

  // Sample s of a texel: its direction and jitter, shared by the probe and its diagnostics.
  const sampleOf = (texel: THREE.Node<'vec2'>, s: number) => {
    const [ox, oy] = PROBE_OFFSETS[s]!;
    const u = texel.x.add(0.5 + ox).div(size.x);
    const v = float(1).sub(texel.y.add(0.5 + oy).div(size.y));
    const azimuth = u.mul(2 * Math.PI);
    const elevation = max(v, 0).mul(PROBE_ELEVATION_SPAN);
    const dir = vec3(cos(elevation).mul(cos(azimuth)), sin(elevation), cos(elevation).mul(sin(azimuth)));
    const key = texel.add(s * 3.7);
    const jitter = hash2(graph.probeJitter === 'frame-time' ? key.add(vec2(frameTime.mul(13), frameTime.mul(27))) : key);
    return { dir, jitter };
  };
  const marchOf = (sample: { dir: THREE.Node<'vec3'>; jitter: THREE.Node<'float'> }) =>
    march(sample.dir, {
      steps,
      jitter: sample.jitter,
      fieldTime,
      intensity,
      observerHeight,
      footprint: graph.footprint,
      accumulation: 'step-length',
    });
  const probe = Fn(() => {
    const texel = floor(screenCoordinate.xy);
    const sum = vec3(0).toVar();
    PROBE_OFFSETS.forEach((_, s) => sum.addAssign(marchOf(sampleOf(texel, s)).emission));
    return vec4(sum.div(PROBE_OFFSETS.length), 1);
  });
  // Diagnostic: sample s alone, its direction and jitter (mode 0) or its emission and step count (mode 1).
  const sampleIndex = uniform(0, 'int');
  const sampleMode = uniform(0, 'int');
  const sampleView = Fn(() => {
    const texel = floor(screenCoordinate.xy);
    const picked = PROBE_OFFSETS.map((_, s) => {
      const sample = sampleOf(texel, s);
      const geometry: THREE.Node<'vec4'> = vec4(sample.dir, sample.jitter);
      const m = marchOf(sample);
      const radiance: THREE.Node<'vec4'> = vec4(m.emission, m.count);
      return { geometry, radiance };
    });
    const pick = (k: 'geometry' | 'radiance') =>
      picked.slice(1).reduce((acc, p, s) => sampleIndex.equal(s + 1).select(p[k], acc), picked[0]![k]);
    return sampleMode.equal(0).select(pick('geometry'), pick('radiance'));
  });

  // The screen material with its one-pixel ray (fragment (0.5, 0.5), resolution 1 x 1: the camera's forward)
  // along the matched texel's first sample, at the frame time that gives it the same jitter.
  const matchDir = probeSampleDirection(SCREEN_MATCH.texel, 0, width, height);
  const matchCamera = new THREE.PerspectiveCamera();
  matchCamera.lookAt(new THREE.Vector3(...matchDir));
  matchCamera.updateMatrixWorld();
  const screen = screenMarch(
    {
      resolution: uniform(new THREE.Vector2(1, 1)),
      fov: uniform(1),
      basis: uniform(new THREE.Matrix3().setFromMatrix4(matchCamera.matrixWorld)),
      steps,
      time: uniform(SCREEN_MATCH.seconds),
      intensity,
      observerHeight,
    },
    { footprint: graph.footprint, accumulation: 'step-length', startJitter: 'quarter-step' },
  );
  const screenMaterial = new THREE.NodeMaterial();
  screenMaterial.fragmentNode = Fn(() => {
    const m = march(screen.viewRay(), screen.marchOptions());
    return vec4(m.emission, m.count);
  })();
  screenMaterial.depthTest = false;
  screenMaterial.depthWrite = false;
  const screenQuad = new THREE.QuadMesh(screenMaterial);

  const material = new THREE.NodeMaterial();
  material.fragmentNode = probe();
  material.depthTest = false;
  material.depthWrite = false;
  // Emission added over whatever the probe holds (seed: additive, depth test and write off).
  material.transparent = true;
  material.blending = THREE.AdditiveBlending;
  const quad = new THREE.QuadMesh(material);
  const sampleMaterial = new THREE.NodeMaterial();
  sampleMaterial.fragmentNode = sampleView();
  sampleMaterial.depthTest = false;
  sampleMaterial.depthWrite = false;
  const sampleQuad = new THREE.QuadMesh(sampleMaterial);
  const now = hdrTarget(width, height, 'aurora-probe');
  const later = hdrTarget(width, height, 'aurora-probe-later');
  const drawAt =
    (target: THREE.RenderTarget, clock: number, n = graph.steps) =>
    () => {
      frameTime.value = clock;
      steps.value = n;
      renderer.setRenderTarget(target);
      quad.render(renderer);
      steps.value = graph.steps;
    };
  const sampleViews: ReadbackView[] = PROBE_OFFSETS.flatMap((_, s) =>
    (['geometry', 'radiance'] as const).map((kind, mode) => {
      const target = floatTarget(width, height, `aurora-probe-sample-${s}-${kind}`);
      const draw = () => {
        frameTime.value = graph.timeSeconds;
        sampleIndex.value = s;
        sampleMode.value = mode;
        renderer.setRenderTarget(target);
        sampleQuad.render(renderer);
      };
      return { name: `sample-${s}-${kind}`, role: `diagnostic.probe-sample-${s}-${kind}`, target, texelType: 'float32' as const, draw };
    }),
  );
  const screenTarget = floatTarget(width, height, 'aurora-probe-screen-match');
  const matchTarget = floatTarget(width, height, 'aurora-probe-sample-0-match');
  const matchViews: ReadbackView[] = [
    {
      name: 'screen-match',
      role: 'diagnostic.screen-material-along-probe-sample',
      target: screenTarget,
      texelType: 'float32',
      draw: () => {
        renderer.setRenderTarget(screenTarget);
        screenQuad.render(renderer);
      },
    },
    {
      name: 'sample-0-match',
      role: 'diagnostic.probe-sample-0-radiance-at-screen-match-time',
      target: matchTarget,
      texelType: 'float32',
      draw: () => {
        fieldTime.value = SCREEN_MATCH.seconds;
        frameTime.value = SCREEN_MATCH.seconds;
        sampleIndex.value = 0;
        sampleMode.value = 1;
        renderer.setRenderTarget(matchTarget);
        sampleQuad.render(renderer);
        fieldTime.value = graph.timeSeconds;
      },
    },
  ];
  const stepViews: ReadbackView[] = graph.referenceSteps.map((n) => {
    const target = hdrTarget(width, height, `aurora-probe-steps-${n}`);
    return { name: `probe-steps-${n}`, role: `steps.${n}`, target, texelType: 'float16', draw: drawAt(target, graph.timeSeconds, n) };
  });
  const pipelineState: Record<string, number> = {};
  const drawNow = recordingPipelinesOnFirstDraw(renderer, drawAt(now, graph.timeSeconds), 'drawn.aurora', pipelineState);
  const views: ReadbackView[] = [
    { name: 'probe', role: 'final-hdr', target: now, texelType: 'float16', draw: drawNow },
    {
      name: 'probe-later',
      role: 'probe.later-frame-clock',
      target: later,
      texelType: 'float16',
      draw: drawAt(later, graph.timeSeconds + graph.laterSeconds),
    },
    ...stepViews,
    ...sampleViews,
    ...matchViews,
  ];
  const { lower, upper } = slabBounds(graph.footprint);
  return {
    draw: drawNow,
    views,
    passes: () => [
      {
        name: 'aurora-probe',
        kind: 'fullscreen',
        attachments: views.flatMap((v) => describeTarget(v.target, () => ['output'])),
      },
    ],
    nodeCounts: () => ({}),
    facts: Object.assign(pipelineState, {
      'built.aurora-steps': steps.value as number,
      [AURORA_PROBE_FACTS.probeSupersamples]: PROBE_OFFSETS.length,
      [AURORA_PROBE_FACTS.probeElevationSpanRad]: PROBE_ELEVATION_SPAN,
      'built.aurora-observer-y': observerHeight.value as number,
      'built.aurora-origin-advance': AURORA.originAdvance,
      'built.screen-match-texel-x': SCREEN_MATCH.texel[0],
      'built.screen-match-texel-y': SCREEN_MATCH.texel[1],
      ...boundsFacts(lower, upper),
    }),
    dispose() {
      for (const v of views) v.target.dispose();
      material.dispose();
      sampleMaterial.dispose();
      screenMaterial.dispose();
    },
  };
};

/** The direction of supersample s of texel (x, y), as the probe material computes it (float64 here). */
function probeSampleDirection(texel: readonly number[], s: number, width: number, height: number): [number, number, number] {
  const [ox, oy] = PROBE_OFFSETS[s]!;
  const azimuth = ((texel[0]! + 0.5 + ox) / width) * 2 * Math.PI;
  const elevation = Math.max(1 - (texel[1]! + 0.5 + oy) / height, 0) * PROBE_ELEVATION_SPAN;
  return [Math.cos(elevation) * Math.cos(azimuth), Math.sin(elevation), Math.cos(elevation) * Math.sin(azimuth)];
}
