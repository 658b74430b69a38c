import * as THREE from 'three/webgpu';
import { builtinAOContext, mrt, normalView, output, pass, rtt, screenUV } from 'three/tsl';
import GTAONode, { ao } from 'three/addons/tsl/display/GTAONode.js';
import { denoise } from 'three/addons/tsl/display/DenoiseNode.js';
import type { Arm } from '../../../schemas/manifest.js';
import type { BuiltArm, GraphBuilder, GraphOf, PassDescription } from './types.js';
import { describeTarget, describeTexture, hdrTarget } from './targets.js';

/**
 * The seed's production graph for stock r185 forward lighting:
 * depth(+normal MRT) scene pass -> GTAONode -> optional rtt(denoise) -> second lit pass with
 * builtinAOContext(visibility sampled with screenUV). An arm without the `ao` feature is rebuilt
 * as a single lit pass: no AO node stays in its graph.
 */
export const buildGtao: GraphBuilder<'gtao'> = (ctx, graph, arms) => {
  const { renderer, width, height } = ctx;
  if ((renderer as unknown as { reversedDepthBuffer?: boolean }).reversedDepthBuffer === true) {
    throw new Error('r185 GTAONode is not validated for reversed depth');
  }
  const { scene, camera } = wallReceiverScene(width / height);
  const built = arms.map((arm) => buildArm(renderer, scene, camera, graph, arm, width, height));
  const views = built.map((b) => ({ name: `hdr-${b.arm.name}`, arm: b.arm.name, role: 'final-hdr', target: b.target, channels: 4, texelType: 'float16' as const, draw: b.arm.draw }));
  const facts: Record<string, number> = {};
  for (const b of built) {
    if (b.aoNode) {
      facts['built.gtao-samples'] = b.aoNode.samples.value as number;
      facts['built.gtao-resolution-scale'] = b.aoNode.resolutionScale;
    }
  }
  return {
    arms: built.map((b) => b.arm),
    views,
    facts,
    dispose() {
      for (const b of built) b.arm.dispose();
      scene.traverse((o) => {
        if (o instanceof THREE.Mesh) (o.geometry as THREE.BufferGeometry).dispose();
      });
    },
  };
};

function buildArm(renderer: THREE.WebGPURenderer, scene: THREE.Scene, camera: THREE.PerspectiveCamera, graph: GraphOf<'gtao'>, arm: Arm, width: number, height: number) {
  const target = hdrTarget(width, height, `hdr-${arm.name}`);
  const pipeline = new THREE.RenderPipeline(renderer);
  pipeline.outputColorTransform = false;
  const has = (f: Arm['features'][number]) => arm.features.includes(f);

  const litPass = pass(scene, camera);
  let aoNode: GTAONode | null = null;
  let prepass: ReturnType<typeof pass> | null = null;
  // What the output graph depends on: the lit pass and, with AO, the visibility handed to the
  // material context (a closure three cannot traverse, so we keep the reference ourselves).
  const roots: THREE.Node[] = [litPass];
  if (has('ao')) {
    prepass = pass(scene, camera);
    if (has('normal-mrt')) prepass.setMRT(mrt({ output, normal: normalView }));
    const depth = prepass.getTextureNode('depth');
    // r185 accepts a null normal node (normals reconstructed from depth); @types/three does not say so.
    const normal = (has('normal-mrt') ? prepass.getTextureNode('normal') : null) as THREE.TextureNode;
    aoNode = ao(depth, normal, camera);
    aoNode.resolutionScale = graph.resolutionScale;
    aoNode.samples.value = graph.samples;
    aoNode.radius.value = graph.radius;
    aoNode.thickness.value = graph.thickness;
    // Reconstruction is materialised once with rtt(); inline it would repeat its 17 taps per shaded fragment.
    const visibility = has('denoise') ? rtt(denoise(aoNode.getTextureNode(), depth, normal, camera)) : aoNode.getTextureNode();
    // Sample with screenUV: a bare texture node would resolve each mesh's own uv().
    const visibilityAtPixel = visibility.sample(screenUV).r;
    litPass.contextNode = builtinAOContext(visibilityAtPixel);
    roots.push(visibilityAtPixel);
  }
  pipeline.outputNode = litPass;

  const passes = (): PassDescription[] => {
    const out: PassDescription[] = [];
    if (prepass) {
      out.push({ name: 'ao-prepass', kind: 'scene', attachments: describeTarget(prepass.renderTarget, (n) => (n === 'normal' ? ['normal-mrt'] : ['ao'])) });
    }
    if (aoNode) {
      const tex = aoNode.getTextureNode().value as THREE.Texture;
      const image = tex.image as { width: number; height: number };
      out.push({ name: 'gtao', kind: 'ao', attachments: [describeTexture(tex, image.width, image.height, ['ao'])] });
    }
    out.push({ name: 'lit', kind: 'scene', attachments: describeTarget(litPass.renderTarget, () => ['output']) });
    out.push({ name: 'output', kind: 'output', attachments: describeTarget(target, () => ['output']) });
    return out;
  };

  const nodeCounts = () => {
    const counts: Record<string, number> = { GTAONode: 0, DenoiseNode: 0, PassNode: 0 };
    const seen = new Set<unknown>();
    const visit = (node: THREE.Node) => {
      if (seen.has(node)) return;
      seen.add(node);
      if (node instanceof GTAONode) counts.GTAONode! += 1;
      if (node.constructor.name === 'DenoiseNode') counts.DenoiseNode! += 1;
      if ((node as unknown as { isPassNode?: boolean }).isPassNode) counts.PassNode! += 1;
      node.traverse((child: THREE.Node) => {
        if (child !== node) visit(child);
      });
    };
    roots.forEach(visit);
    return counts;
  };

  const builtArm: BuiltArm = {
    name: arm.name,
    features: arm.features,
    draw() {
      renderer.setRenderTarget(target);
      pipeline.render();
    },
    passes,
    nodeCounts,
    dispose() {
      pipeline.dispose();
      target.dispose();
      aoNode?.dispose();
    },
  };
  return { arm: builtArm, target, aoNode };
}

/** A wall with a box resting against it on a floor: open floor, a contact crease, sky above. */
function wallReceiverScene(aspect: number) {
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0.35, 0.45, 0.6);
  const grey = new THREE.MeshStandardNodeMaterial({ color: 0xb0b0b0, roughness: 0.9 });
  const floor = new THREE.Mesh(new THREE.PlaneGeometry(8, 8), grey);
  floor.rotation.x = -Math.PI / 2;
  const wall = new THREE.Mesh(new THREE.BoxGeometry(8, 3, 0.2), grey);
  wall.position.set(0, 1.5, -1.1);
  const box = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1), new THREE.MeshStandardNodeMaterial({ color: 0xc08040, roughness: 0.7 }));
  box.position.set(0.4, 0.5, -0.5);
  scene.add(floor, wall, box);
  scene.add(new THREE.HemisphereLight(0xdde8ff, 0x404040, 1.5));
  const sun = new THREE.DirectionalLight(0xffffff, 1.5);
  sun.position.set(2, 4, 3);
  scene.add(sun);
  const camera = new THREE.PerspectiveCamera(50, aspect, 0.1, 50);
  camera.position.set(2.2, 1.8, 3.2);
  camera.lookAt(0, 0.5, -0.6);
  return { scene, camera };
}
