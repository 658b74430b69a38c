import { bloom } from 'three/addons/tsl/display/BloomNode.js';
import { color, emissive, metalness, mrt, normalView, output, pass } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { BUILT_FACTS } from '../../shared/facts.js';
import { type PlateGraph, plateSlots } from '../../shared/page/material-causes.js';
import {
  type ChannelSpec,
  channelViews,
  deviceLimitFacts,
  drawCovered,
  packed,
  plateCamera,
  renderObjectOf,
  rgbView,
} from '../../shared/page/material-views.js';
import { readsBeyond } from '../../shared/page/read-views.js';
import { describeTarget, describeTexture, hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder, PassDescription, ReadbackView } from '../../shared/page/types.js';
import { derivativeSites } from '../../shared/wgsl-ledger.js';
import { BLOOM_JITTER_OFFSETS, MATERIAL_PLATE_FACTS } from '../facts.js';
import { noiseEvaluations } from '../noise-sites.js';
import { normalMipViews } from './normal-mips.js';

/**
 * A flat plate carrying one or two identities of the shared cause graph (walnut, antique gold,
 * ebony, lava) in a MeshPhysicalNodeMaterial, plus:
 * - channel views of that same lit material (metalness with roughness before/after AA packed in
 *   one view, normal, raw emission, molten mask) written through the renderer's MRT, so they read
 *   the slots lighting actually used;
 * - an AA control: the same graph with zero material height on a sphere, whose geometric normal
 *   varies, so a specular AA that re-adds r185's geometric term shows up;
 * - three mirror probe plates under uniform radiance that measure dielectric F0.
 * With the `bloom` and `emissive-mrt` features, the HDR frame is a RenderPipeline: scene pass with
 * an emissive MRT attachment -> BloomNode on the emission -> added to the linear output.
 */
export const buildMaterialPlate: ArmBuilder<'material-plate'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const camera = plateCamera();
  const slots = plateSlots(graph, graph.heightScaleMeters);
  const material = physical(slots);

  const plate = new THREE.Mesh(new THREE.PlaneGeometry(2, 2), material);
  plate.rotation.x = -THREE.MathUtils.degToRad(graph.viewAngleDeg);
  const scene = new THREE.Scene();
  scene.add(plate);
  scene.add(new THREE.DirectionalLight(0xffffff, 2).translateX(0.5).translateZ(1));

  const hdr = hdrTarget(width, height, 'plate-hdr');
  const features = new Set(arm.features);
  const pipeline = features.has('bloom') ? bloomPipeline(renderer, scene, camera, features.has('emissive-mrt')) : null;
  const facts: Record<string, number> = {
    'built.identity-count': graph.identities.length,
    'built.detail-bands': graph.detailBands,
    ...deviceLimitFacts(renderer),
    ...(pipeline ? pipeline.facts : {}),
  };
  const drawHdr = () =>
    drawCovered(renderer, hdr, () => {
      if (pipeline) pipeline.pipeline.render();
      else {
        renderer.render(scene, camera);
        // After the first real render, where the fragment WGSL places its derivatives (normals, AA).
        if (!(MATERIAL_PLATE_FACTS.wgslFragmentDerivativeOps in facts)) {
          const code = renderObjectOf(renderer, scene, camera, hdr, plate).getNodeBuilderState().fragmentShader;
          if (code !== null) {
            const d = derivativeSites(code);
            facts[MATERIAL_PLATE_FACTS.wgslFragmentDerivativeOps] = d.total;
            facts[MATERIAL_PLATE_FACTS.wgslFragmentDerivativesInControlFlow] = d.inControlFlow;
            const noise = noiseEvaluations(code);
            facts[MATERIAL_PLATE_FACTS.wgslFragmentNoiseCalls] = noise.evaluations;
            facts[MATERIAL_PLATE_FACTS.wgslFragmentNoiseCallsUnbounded] = noise.unboundedSites;
          }
        }
      }
    });
  const views: ReadbackView[] = [{ name: 'hdr', role: 'final-hdr', target: hdr, texelType: 'float16', draw: drawHdr }];
  const disposables: { dispose(): void }[] = [material, plate.geometry];
  // A sweep's arms are read on their HDR view only (the plan's readViews): no diagnostic views to build.
  if (readsBeyond(arm, 'hdr')) {
    const ch = (name: string, role: string, value: THREE.Node<'vec4'>): ChannelSpec => ({ name, role, value });
    const channels: ChannelSpec[] = [
      // R metalness, G roughness before AA, B roughness after AA: the slots lighting used.
      ch('slots', 'channel.metalness-roughness-before-after-aa', packed(metalness, slots.roughnessBefore, slots.roughnessAfter)),
      ch('normal', 'channel.normal-view', rgbView(normalView)),
    ];
    // Base colour: read by the palette gates, and with bloom to show the glow is not baked into it.
    if (graph.stylize !== 'none' || pipeline) channels.push(ch('colour', 'channel.base-colour', rgbView(slots.color)));
    // R: cycles per pixel of the finest band (footprint), G: slope variance moved into roughness (normal variance),
    // B: the box statistic of the full-detail normal.
    channels.push(
      ch('footprint', 'diagnostic.footprint-normal-variance', packed(slots.footprint, slots.transferredVariance, slots.normalBoxVariance)),
    );
    // The one height (world units) the derivative normal is built from.
    if (arm.role !== 'extreme') channels.push(ch('height', 'diagnostic.derivative-normal-height', packed(slots.height)));
    if (graph.identities.length === 1) {
      // Four footprint taps of the full-detail normal (x, y; z >= 0 follows) and the statistic of their mean, packed three per view.
      const [t0, t1, t2, t3] = slots.footprintNormals.taps as [
        THREE.Node<'vec3'>,
        THREE.Node<'vec3'>,
        THREE.Node<'vec3'>,
        THREE.Node<'vec3'>,
      ];
      channels.push(
        ch('footprint-normals-a', 'diagnostic.footprint-normal-taps', packed(t0.x, t0.y, t1.x)),
        ch('footprint-normals-b', 'diagnostic.footprint-normal-taps', packed(t1.y, t2.x, t2.y)),
        ch('footprint-normal-variance', 'diagnostic.footprint-normal-statistic', packed(t3.x, t3.y, slots.footprintNormals.variance)),
      );
    }
    if (slots.emissive && slots.moltenMask)
      channels.push(ch('emission', 'channel.raw-emission', rgbView(emissive)), ch('molten-mask', 'mask.molten', packed(slots.moltenMask)));
    views.push(...channelViews(renderer, scene, camera, channels, width, height));
    if (arm.role !== 'extreme') {
      // The full-detail normal the box statistic reads, in a target of its own: the normal-mip views read its mip chain.
      const [detail] = channelViews(
        renderer,
        scene,
        camera,
        [ch('detail-normal', 'diagnostic.full-detail-normal', rgbView(slots.detailNormal))],
        width,
        height,
      );
      views.push(detail!);
      if (graph.normalMips) {
        const mips = normalMipViews(renderer, detail!, width, height);
        views.push(...mips.views);
        disposables.push(mips);
      }
    }
    if (pipeline) {
      // The same scene without the pipeline: the HDR frame minus this is what the BloomNode added.
      const unbloomed = hdrTarget(width, height, 'plate-unbloomed');
      views.push({
        name: 'unbloomed',
        role: 'diagnostic.unbloomed-hdr',
        target: unbloomed,
        texelType: 'float16',
        draw: () => drawCovered(renderer, unbloomed, () => renderer.render(scene, camera)),
      });
      // Both frames again under sub-pixel camera jitter: the highlights' variance before and after post.
      const frames = { hdr: () => pipeline.pipeline.render(), unbloomed: () => renderer.render(scene, camera) };
      BLOOM_JITTER_OFFSETS.forEach(([dx, dy], k) => {
        for (const [frame, render] of Object.entries(frames)) {
          const target = hdrTarget(width, height, `plate-jitter-${frame}-${k}`);
          const draw = () => {
            camera.setViewOffset(width, height, dx, dy, width, height);
            try {
              drawCovered(renderer, target, render);
            } finally {
              camera.clearViewOffset();
            }
          };
          views.push({ name: `jitter-${frame}-${k}`, role: `diagnostic.jitter-${frame}`, target, texelType: 'float16', draw });
        }
      });
    }

    const control = aaControl(renderer, graph, width, height);
    views.push(...control.views);
    disposables.push(control);

    const probes = f0Probes(graph.f0ProbeIor, plate.geometry);
    for (const p of probes) {
      const target = hdrTarget(width, height, `f0-${p.name}`);
      views.push({
        name: `f0-${p.name}`,
        role: `probe.${p.name}`,
        target,
        texelType: 'float16',
        draw: () => drawCovered(renderer, target, () => renderer.render(p.scene, camera)),
      });
      disposables.push(p.material);
    }
    facts[BUILT_FACTS.dielectricProbeIor] = probes[0]!.material.ior;
  }

  return {
    draw: drawHdr,
    views,
    passes: () => {
      if (!pipeline) return [scenePass('forward', hdr)];
      const passes: PassDescription[] = [
        {
          name: 'scene',
          kind: 'scene',
          attachments: describeTarget(pipeline.scenePass.renderTarget, (t) => (t === 'emissive' ? ['emissive-mrt', 'bloom'] : ['output'])),
        },
        {
          name: 'bloom',
          kind: 'post',
          attachments: pipeline.bloomTargets().map((t) => describeTexture(t.texture, t.width, t.height, ['bloom'])),
        },
        { name: 'output', kind: 'output', attachments: describeTarget(hdr, () => ['output']) },
      ];
      return passes;
    },
    nodeCounts: () => ({}),
    facts,
    dispose() {
      for (const v of views) v.target.dispose();
      for (const d of disposables) d.dispose();
      pipeline?.pipeline.dispose();
    },
  };
};

function physical(slots: ReturnType<typeof plateSlots>): THREE.MeshPhysicalNodeMaterial {
  const material = new THREE.MeshPhysicalNodeMaterial();
  material.colorNode = slots.color;
  material.metalnessNode = slots.metalness;
  material.roughnessNode = slots.roughnessAfter;
  material.normalNode = slots.normal;
  if (slots.emissive) material.emissiveNode = slots.emissive;
  if (slots.occlusion) material.aoNode = slots.occlusion;
  material.envNode = UNIFORM_RADIANCE;
  return material;
}

/** The same cause graph with zero material height on a sphere: its AA term must change nothing. */
function aaControl(renderer: THREE.WebGPURenderer, graph: PlateGraph, width: number, height: number) {
  const slots = plateSlots({ ...graph, roughnessOverride: undefined }, 0);
  const material = physical(slots);
  const sphere = new THREE.Mesh(new THREE.SphereGeometry(0.9, 64, 32), material);
  const scene = new THREE.Scene();
  scene.add(sphere);
  const camera = plateCamera();
  // R roughness before AA, G after.
  const views = channelViews(
    renderer,
    scene,
    camera,
    [{ name: 'aa-control', role: 'control.roughness-before-after-aa', value: packed(slots.roughnessBefore, slots.roughnessAfter) }],
    width,
    height,
  );
  return {
    views,
    dispose() {
      material.dispose();
      sphere.geometry.dispose();
    },
  };
}

/** Scene pass (+ emissive MRT) -> bloom of the emission -> added in linear HDR; no output transform here. */
function bloomPipeline(renderer: THREE.WebGPURenderer, scene: THREE.Scene, camera: THREE.Camera, emissiveMrt: boolean) {
  const scenePass = pass(scene, camera);
  if (emissiveMrt) scenePass.setMRT(mrt({ output, emissive }));
  const source = emissiveMrt ? scenePass.getTextureNode('emissive') : scenePass.getTextureNode('output');
  const glow = bloom(source, 0.6, 0.2, 0) as ReturnType<typeof bloom> & { _resolutionScale: number };
  const pipeline = new THREE.RenderPipeline(renderer, scenePass.getTextureNode('output').add(glow));
  pipeline.outputColorTransform = false;
  const internals = glow as unknown as {
    _renderTargetBright: THREE.RenderTarget;
    _renderTargetsHorizontal: THREE.RenderTarget[];
    _renderTargetsVertical: THREE.RenderTarget[];
  };
  return {
    pipeline,
    scenePass,
    facts: {
      [MATERIAL_PLATE_FACTS.bloomStrength]: glow.strength.value,
      [MATERIAL_PLATE_FACTS.bloomRadius]: glow.radius.value,
      [MATERIAL_PLATE_FACTS.bloomThreshold]: glow.threshold.value,
      [MATERIAL_PLATE_FACTS.bloomSmoothWidth]: glow.smoothWidth.value,
      [MATERIAL_PLATE_FACTS.bloomResolutionScale]: glow._resolutionScale,
    },
    bloomTargets: () => [internals._renderTargetBright, ...internals._renderTargetsHorizontal, ...internals._renderTargetsVertical],
  };
}

/** Radiance 1 from every direction: a non-texture envNode is used as the radiance itself, no PMREM. */
export const UNIFORM_RADIANCE = color(1, 1, 1);

/**
 * Mirror plates at normal incidence: a black dielectric of the probe ior and black / white
 * conductors. Reflected radiance is F0*A + B for the same A, B at equal roughness and N.V, so
 * F0 = (L_dielectric - L_black) / (L_white - L_black) is measured without knowing A or B.
 */
function f0Probes(ior: number, geometry: THREE.BufferGeometry) {
  const specs = [
    { name: 'dielectric', colour: 0, metalness: 0 },
    { name: 'conductor-black', colour: 0, metalness: 1 },
    { name: 'conductor-white', colour: 1, metalness: 1 },
  ];
  return specs.map((s) => {
    const material = new THREE.MeshPhysicalNodeMaterial({
      color: new THREE.Color(s.colour, s.colour, s.colour),
      metalness: s.metalness,
      roughness: 0,
      ior,
    });
    material.envNode = UNIFORM_RADIANCE;
    const scene = new THREE.Scene();
    scene.add(new THREE.Mesh(geometry, material));
    return { name: s.name, material, scene };
  });
}
