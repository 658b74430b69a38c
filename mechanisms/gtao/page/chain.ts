import { denoise } from 'three/addons/tsl/display/DenoiseNode.js';
import GTAONode, { ao } from 'three/addons/tsl/display/GTAONode.js';
import { builtinAOContext, float, mrt, normalView, output, pass, rtt, screenUV, uniform, vec3, vec4, velocity } from 'three/tsl';
import type * as THREE from 'three/webgpu';
import { describeTarget, describeTexture } from '../../shared/page/targets.js';
import type { GraphOf, PassDescription } from '../../shared/page/types.js';
import { renderDistance } from './physics.js';
import { depthWeightedUpsample } from './upsample.js';

type GtaoGraph = GraphOf<'gtao'>;
type PassNode = ReturnType<typeof pass>;
type Float = THREE.Node<'float'>;

/** The AO half of the production graph: depth(+normal) scene pass -> GTAONode -> optional reconstruction. */
export interface AoChain {
  prepass: PassNode;
  aoNode: GTAONode;
  /** GTAONode.resolutionScale as three constructed it, before the graph assigned its own. */
  defaultResolutionScale: number;
  /** A materialised reconstruction (rtt(denoise)) when there is one. */
  rttNode: THREE.RTTNode | null;
  /** What builtinAOContext (or the final multiply) receives. */
  materialVisibility: Float;
  /** The same visibility evaluated at each screen pixel, for the visibility view. */
  screenVisibility: Float;
  /** GTAO's target at each screen pixel, before reconstruction. */
  rawScreenVisibility: Float;
  /** GTAO's target as a texture node (reduced scale) and the scene pass's depth. */
  aoTexture: THREE.TextureNode;
  depth: THREE.TextureNode;
  /** 1 = AO applied; the 'zero-strength' mistake sets 0 and keeps every pass. */
  strength: THREE.UniformNode<'float', number>;
  passes(): PassDescription[];
  dispose(): void;
}

export interface ChainOptions {
  normalMrt: boolean;
  /** A velocity attachment on the scene pass (deltaVelocity's candidate); nothing of AO reads it. */
  velocityMrt?: boolean;
  denoise: boolean;
  /** World size of one pixel at the nearest occluder: what `radiusPixels` multiplies. */
  pixelWorldSize: number;
}

/** World size of one pixel at distance d through a perspective camera: 2 d tan(fov / 2) / height (pinhole projection). */
export function pixelWorldSize(camera: THREE.PerspectiveCamera, distance: number, heightPx: number): number {
  return (2 * distance * Math.tan((camera.fov * Math.PI) / 360)) / (camera.zoom * heightPx);
}

export function aoChain(scene: THREE.Scene, camera: THREE.Camera, graph: GtaoGraph, opts: ChainOptions): AoChain {
  const prepass = pass(scene, camera);
  const outputs: Record<string, THREE.Node> = { output };
  if (opts.normalMrt) outputs.normal = normalView;
  if (opts.velocityMrt) outputs.velocity = velocity;
  if (Object.keys(outputs).length > 1) prepass.setMRT(mrt(outputs));
  // PassNode attaches an MRT output only once its texture is asked for, as a consumer (TRAA) would.
  if (opts.velocityMrt) prepass.getTexture('velocity');
  const depth = prepass.getTextureNode('depth');
  // r185 accepts a null normal node (normals reconstructed from depth); @types/three does not say so.
  const normal = (opts.normalMrt ? prepass.getTextureNode('normal') : null) as THREE.TextureNode;
  const aoNode = ao(depth, normal, camera);
  const defaultResolutionScale = aoNode.resolutionScale;
  aoNode.resolutionScale = graph.resolutionScale;
  aoNode.samples.value = graph.samples;
  // radiusPixels is already in render units: the pixel's world size is measured in the rendered scene.
  aoNode.radius.value = graph.radiusPixels !== undefined ? graph.radiusPixels * opts.pixelWorldSize : renderDistance(graph, graph.radius);
  aoNode.thickness.value = renderDistance(graph, graph.thickness);
  aoNode.useTemporalFiltering = graph.temporal !== 'off';
  const aoTexture = aoNode.getTextureNode();
  const strength = uniform(1) as THREE.UniformNode<'float', number>;
  const withStrength = (v: Float): Float => float(1).sub(strength).add(v.mul(strength));

  let rttNode: THREE.RTTNode | null = null;
  let materialRaw: Float;
  let screenRaw: Float;
  // The texture-filtering mistake keeps the raw target where the reconstruction should be.
  const reconstruct = opts.denoise && graph.upsampling === 'bilateral';
  if (reconstruct && graph.denoisePlacement === 'inline') {
    // The mistake: an inline DenoiseNode runs its 17 taps (at the material's own uv()) per shaded fragment.
    const inline = denoise(aoTexture, depth, normal, camera) as unknown as THREE.Node<'vec4'>;
    materialRaw = inline.r;
    screenRaw = inline.r;
  } else {
    // Reconstruction materialised once with rtt(); a bare texture is sampled at screenUV, since
    // a texture node without coordinates resolves each mesh's own uv() in a material.
    if (reconstruct) {
      rttNode = rtt(denoise(aoTexture, depth, normal, camera));
      rttNode.renderTarget!.texture.name = 'denoise';
    } else if (opts.denoise && graph.upsampling === 'depth-weighted') {
      const sigmaZ = renderDistance(graph, graph.sigmaZ);
      rttNode = rtt(depthWeightedUpsample(aoTexture, depth, camera as THREE.PerspectiveCamera, sigmaZ));
      rttNode.renderTarget!.texture.name = 'depth-weighted-upsample';
    }
    const texture = rttNode ?? aoTexture;
    screenRaw = texture.sample(screenUV).r;
    materialRaw = graph.aoSampling === 'mesh-uv' ? texture.r : screenRaw;
  }

  const passes = (): PassDescription[] => {
    const out: PassDescription[] = [
      {
        name: 'ao-prepass',
        kind: 'scene',
        attachments: describeTarget(prepass.renderTarget, (n) =>
          n === 'normal' ? ['normal-mrt'] : n === 'velocity' ? ['velocity-mrt'] : ['ao'],
        ),
      },
    ];
    const tex = aoTexture.value as THREE.Texture;
    const image = tex.image as { width: number; height: number };
    out.push({ name: 'gtao', kind: 'ao', attachments: [describeTexture(tex, image.width, image.height, ['ao'])] });
    if (rttNode)
      out.push({ name: 'denoise', kind: 'reconstruction', attachments: describeTarget(rttNode.renderTarget!, () => ['denoise']) });
    return out;
  };

  return {
    prepass,
    aoNode,
    defaultResolutionScale,
    rttNode,
    materialVisibility: withStrength(materialRaw),
    screenVisibility: withStrength(screenRaw),
    rawScreenVisibility: aoTexture.sample(screenUV).r,
    aoTexture,
    depth,
    strength,
    passes,
    dispose() {
      aoNode.dispose();
      prepass.dispose();
      rttNode?.dispose();
    },
  };
}

/**
 * The lit half: a forward pass whose materials get the visibility through builtinAOContext (the
 * seed's placement), or the mistake of multiplying the finished colour by it.
 */
export function litOutput(
  scene: THREE.Scene,
  camera: THREE.Camera,
  graph: GtaoGraph,
  chain: AoChain | null,
): { litPass: PassNode; outputNode: THREE.Node } {
  const litPass = pass(scene, camera);
  if (!chain) return { litPass, outputNode: litPass };
  if (graph.aoComposition === 'final-multiply') return { litPass, outputNode: litPass.mul(vec4(vec3(chain.screenVisibility), 1)) };
  // The display-multiply mistake applies AO to the finished display frame instead (gtao-display.ts).
  if (graph.aoComposition === 'display-multiply') return { litPass, outputNode: litPass };
  litPass.contextNode = builtinAOContext(chain.materialVisibility);
  return { litPass, outputNode: litPass };
}

/**
 * Node instances reachable from the roots (direct children, so the path is known). A DenoiseNode
 * reached on a path that does not pass through an RTTNode is inline: it executes in whatever
 * shader samples it.
 */
export function countNodes(roots: THREE.Node[]): Record<string, number> {
  const kinds = ['GTAONode', 'DenoiseNode', 'InlineDenoiseNode', 'RTTNode', 'PassNode', 'TRAANode'] as const;
  const found = Object.fromEntries(kinds.map((k) => [k, new Set<number>()])) as Record<(typeof kinds)[number], Set<number>>;
  const seen = new Set<string>();
  const visit = (node: THREE.Node, underRtt: boolean) => {
    const key = `${node.id}:${underRtt}`;
    if (seen.has(key)) return;
    seen.add(key);
    const flags = node as unknown as { isPassNode?: boolean; isRTTNode?: boolean; isTRAANode?: boolean };
    if (node instanceof GTAONode) found.GTAONode.add(node.id);
    if (node.constructor.name === 'DenoiseNode') {
      found.DenoiseNode.add(node.id);
      if (!underRtt) found.InlineDenoiseNode.add(node.id);
    }
    if (flags.isRTTNode) found.RTTNode.add(node.id);
    if (flags.isPassNode) found.PassNode.add(node.id);
    if (flags.isTRAANode) found.TRAANode.add(node.id);
    for (const child of node.getChildren()) visit(child, underRtt || flags.isRTTNode === true);
  };
  roots.forEach((r) => visit(r, false));
  return Object.fromEntries(kinds.map((k) => [k, found[k].size]));
}
