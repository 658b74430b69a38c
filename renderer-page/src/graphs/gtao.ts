import * as THREE from 'three/webgpu';
import { builtinAOContext, mrt, normalView, output, pass, rtt, screenUV } from 'three/tsl';
import GTAONode, { ao } from 'three/addons/tsl/display/GTAONode.js';
import { denoise } from 'three/addons/tsl/display/DenoiseNode.js';
import type { ArmBuilder, PassDescription } from './types.js';
import { describeTarget, describeTexture, hdrTarget } from './targets.js';

/**
 * The seed's production graph for stock r185 forward lighting:
 * depth(+normal MRT) scene pass -> GTAONode -> optional rtt(denoise) -> second lit pass with
 * builtinAOContext(visibility sampled with screenUV). An arm without the `ao` feature is rebuilt
 * as a single lit pass: no AO node stays in its graph.
 */
export const buildGtao: ArmBuilder<'gtao'> = (renderer, arm) => {
  if ((renderer as unknown as { reversedDepthBuffer?: boolean }).reversedDepthBuffer === true) {
    throw new Error('r185 GTAONode is not validated for reversed depth');
  }
  const { graph, width, height } = arm;
  const { scene, camera } = wallReceiverScene(width / height);
  const target = hdrTarget(width, height, `hdr-${arm.name}`);
  const pipeline = new THREE.RenderPipeline(renderer);
  pipeline.outputColorTransform = false;
  const has = (f: (typeof arm.features)[number]) => arm.features.includes(f);

  const litPass = pass(scene, camera);
  // What the output graph depends on: the lit pass and, with AO, the visibility handed to the
  // material context (a closure three cannot traverse, so we keep the reference ourselves).
  const roots: THREE.Node[] = [litPass];
  let aoNode: GTAONode | null = null;
  let prepass: ReturnType<typeof pass> | null = null;
  // 'zero-strength' is the seed's wrong way to disable AO: its passes stay and still execute.
  const aoOn = has('ao');
  if (aoOn || graph.aoBypass === 'zero-strength') {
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
    const sampled = visibility.sample(screenUV).r;
    const visibilityAtPixel = aoOn ? sampled : sampled.mul(0).add(1);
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

  const draw = () => {
    renderer.setRenderTarget(target);
    pipeline.render();
  };
  const facts: Record<string, number> = aoNode ? { 'built.gtao-samples': aoNode.samples.value as number, 'built.gtao-resolution-scale': aoNode.resolutionScale } : {};
  return {
    draw,
    views: [{ name: 'hdr', role: 'final-hdr', target, texelType: 'float16', draw }],
    passes,
    nodeCounts,
    facts,
    dispose() {
      pipeline.dispose();
      target.dispose();
      aoNode?.dispose();
      scene.traverse((o) => {
        if (o instanceof THREE.Mesh) (o.geometry as THREE.BufferGeometry).dispose();
      });
    },
  };
};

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
