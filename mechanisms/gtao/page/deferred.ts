import { ao } from 'three/addons/tsl/display/GTAONode.js';
import {
  cameraWorldMatrix,
  float,
  materialColor,
  max,
  mix,
  mrt,
  normalize,
  normalView,
  output,
  pass,
  screenUV,
  uniform,
  vec3,
  vec4,
} from 'three/tsl';
import * as THREE from 'three/webgpu';
import { describeTarget, describeTexture, hdrTarget } from '../../shared/page/targets.js';
import type { ArmBuilder, PassDescription } from '../../shared/page/types.js';
import { AO_VIEW } from '../probe-views.js';
import { countNodes } from './chain.js';
import { presentScene, renderDistance } from './physics.js';
import { buildAoScene } from './scenes.js';
import { countTraversals } from './traversals.js';
import { armFrame, geometryView, type OwnedView, sameFrameScalarView } from './views.js';

type Vec3 = THREE.Node<'vec3'>;

/** The scene's lights as uniforms of the lighting pass: hemisphere sky/ground radiance and the sun's direction and radiance (zero where absent). */
function sceneLights(scene: THREE.Scene) {
  let hemi: THREE.HemisphereLight | undefined;
  let sun: THREE.DirectionalLight | undefined;
  scene.traverse((o) => {
    if ((o as THREE.HemisphereLight).isHemisphereLight) hemi = o as THREE.HemisphereLight;
    if ((o as THREE.DirectionalLight).isDirectionalLight) sun = o as THREE.DirectionalLight;
  });
  const radiance = (l: THREE.Light | undefined, c: THREE.Color | undefined) =>
    l && c ? c.clone().multiplyScalar(l.intensity) : new THREE.Color(0, 0, 0);
  const toSun = sun ? sun.position.clone().sub(sun.target.position).normalize() : new THREE.Vector3(0, 1, 0);
  return {
    sky: uniform(radiance(hemi, hemi?.color)),
    ground: uniform(radiance(hemi, hemi?.groundColor)),
    sun: uniform(radiance(sun, sun?.color)),
    toSun: uniform(toSun),
  };
}

/**
 * The seed's second decision row: a renderer whose lighting is deferred, so the indirect term is
 * exposed. One geometry pass writes albedo, view normal and depth (unlit G-buffer materials); GTAO
 * reads its depth and normal; a fullscreen pass lights the G-buffer with Lambert direct (sun) and
 * indirect (hemisphere) terms and applies the visibility to the indirect term only, or (the
 * `final-multiply` mistake) to their sum.
 */
export const buildDeferredAo: ArmBuilder<'gtao'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  const s = buildAoScene(graph, width / height);
  presentScene(s, graph);
  const { scene, camera } = s;
  const withAo = arm.features.includes('ao');
  // Unlit G-buffer materials: albedo only, no lighting in the geometry pass.
  const lit = s.meshes.map(({ mesh }) => mesh.material as THREE.MeshStandardNodeMaterial);
  const gbufferMaterials = lit.map((m) => {
    const g = new THREE.MeshBasicNodeMaterial({ color: m.color });
    g.colorNode = materialColor;
    return g;
  });
  s.meshes.forEach(({ mesh }, i) => (mesh.material = gbufferMaterials[i]!));

  const gbuffer = pass(scene, camera);
  gbuffer.setMRT(mrt({ output, normal: normalView }));
  const albedo = gbuffer.getTextureNode('output');
  const depth = gbuffer.getTextureNode('depth');
  const normal = gbuffer.getTextureNode('normal');
  const aoNode = withAo ? ao(depth, normal, camera) : null;
  if (aoNode) {
    aoNode.resolutionScale = graph.resolutionScale;
    aoNode.samples.value = graph.samples;
    aoNode.radius.value = renderDistance(graph, graph.radius);
    aoNode.thickness.value = renderDistance(graph, graph.thickness);
  }
  const visibility: THREE.Node<'float'> = aoNode ? aoNode.getTextureNode().sample(screenUV).r : float(1);

  const L = sceneLights(scene);
  const nWorld = normalize(cameraWorldMatrix.mul(vec4(normal.sample(screenUV).xyz, 0)).xyz) as Vec3;
  const a = albedo.sample(screenUV).rgb as Vec3;
  const direct = a.mul(L.sun).mul(max(nWorld.dot(L.toSun), 0)) as Vec3;
  const indirect = a.mul(mix(L.ground, L.sky, nWorld.y.mul(0.5).add(0.5))) as Vec3;
  const shaded = graph.aoComposition === 'final-multiply' ? direct.add(indirect).mul(visibility) : direct.add(indirect.mul(visibility));
  const background = scene.background instanceof THREE.Color ? scene.background : new THREE.Color(0, 0, 0);
  const sky = depth.sample(screenUV).r.greaterThanEqual(1);
  const pipeline = new THREE.RenderPipeline(renderer);
  pipeline.outputColorTransform = false;
  pipeline.outputNode = vec4(sky.select(vec3(background.r, background.g, background.b), shaded), 1);

  const target = hdrTarget(width, height, `hdr-${arm.name}`);
  const facts: Record<string, number> = {};
  const own = armFrame(renderer, target, pipeline);
  const draw = countTraversals(s.meshes[0]!.mesh, own.draw, facts);
  // The visibility of the arm's own frame is read right after its draw (sameFrameDraw), before the geometry view's frame.
  const views: OwnedView[] = aoNode
    ? [sameFrameScalarView(renderer, own, AO_VIEW.visibility, 'ao-visibility', visibility, width, height)]
    : [];
  views.push(geometryView(renderer, s, width, height));
  const passes = (): PassDescription[] => {
    const out: PassDescription[] = [
      { name: 'gbuffer', kind: 'scene', attachments: describeTarget(gbuffer.renderTarget, () => ['output']) },
    ];
    if (aoNode) {
      const tex = aoNode.getTextureNode().value as THREE.Texture;
      const image = tex.image as { width: number; height: number };
      out.push({ name: 'gtao', kind: 'ao', attachments: [describeTexture(tex, image.width, image.height, ['ao'])] });
    }
    out.push({ name: 'output', kind: 'output', attachments: describeTarget(target, () => ['output']) });
    return out;
  };
  return {
    draw,
    views: [{ name: AO_VIEW.hdr, role: 'final-hdr', target, texelType: 'float16', draw }, ...views],
    passes,
    nodeCounts: () => countNodes([pipeline.outputNode as THREE.Node]),
    facts,
    dispose() {
      views.forEach((v) => v.dispose());
      pipeline.dispose();
      gbuffer.dispose();
      aoNode?.dispose();
      target.dispose();
      gbufferMaterials.forEach((m) => m.dispose());
      s.meshes.forEach(({ mesh }, i) => (mesh.material = lit[i]!));
      s.dispose();
    },
  };
};
