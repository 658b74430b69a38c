import { floor, ivec2, screenCoordinate, vec3, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { reads } from '../../shared/page/read-views.js';
import { describeTarget, hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder, ArmOf, GraphOf, PassDescription } from '../../shared/page/types.js';
import { GTAO_FACTS } from '../facts.js';
import { AO_REGION, AO_VIEW } from '../probe-views.js';
import { buildAuthoredAo } from './authored.js';
import { type AoChain, aoChain, countNodes, litOutput, pixelWorldSize } from './chain.js';
import { buildDeferredAo } from './deferred.js';
import { displayOutput, outputTransforms } from './display.js';
import { boxOf } from './history.js';
import { velocityProbePoses } from './motion.js';
import { presentScene } from './physics.js';
import { type AoScene, buildAoScene, scrambleUvs, setEdgeWindow } from './scenes.js';
import { countShaderReadsOnFirstDraw } from './shaders.js';
import { buildGtaoTemporal } from './temporal.js';
import { countTraversals } from './traversals.js';
import { viewDistanceAt } from './upsample.js';
import { armFrame, geometryView, imageView, type OwnedView, sameFrameScalarView, sameFrameView, scalarView } from './views.js';

/** The seed's hard gate: stock r185 GTAONode has no reversed-depth branch. */
export function refuseReversedDepth(renderer: THREE.WebGPURenderer): void {
  if ((renderer as unknown as { reversedDepthBuffer?: boolean }).reversedDepthBuffer === true) {
    throw new Error('r185 GTAONode is not validated for reversed depth');
  }
}

/**
 * How an arm stands with AO: `on`; `never` built (the no-AO graph, or AO off by rebuilding);
 * `zero-strength` (the mistake: every pass kept, strength 0); `toggled` (built on, drawn, then
 * switched off at run time by the manifest's aoBypass).
 */
function aoState(arm: ArmOf<'gtao'>): 'on' | 'never' | 'zero-strength' | 'toggled' {
  const g = arm.graph;
  if (arm.features.includes('ao')) return 'on';
  if (g.toggleOff === 'candidate') return arm.role === 'candidate' ? 'toggled' : 'never';
  return g.aoBypass === 'zero-strength' ? 'zero-strength' : 'never';
}

/** The node an arm's pipeline outputs for `drawUntil`; the partial draws need the AO chain built. */
function drawnOutput(drawUntil: ArmOf<'gtao'>['graph']['drawUntil'], litNode: THREE.Node, chain: AoChain | null): THREE.Node {
  if (drawUntil === 'lit') return litNode;
  if (!chain) throw new Error(`drawUntil '${drawUntil}' draws part of the AO chain: the arm needs the 'ao' feature`);
  return drawUntil === 'visibility' ? vec4(vec3(chain.screenVisibility), 1) : chain.prepass.getTextureNode('output');
}

/** Arms whose claims the mechanism reads get the extra probe views; sweep variants do not. */
const isProbeArm = (arm: ArmOf<'gtao'>) => arm.role === 'primary' || arm.role === 'candidate';

/**
 * The seed's production graph for stock r185 forward lighting:
 * depth(+normal MRT) scene pass -> GTAONode -> optional rtt(denoise) -> second lit pass with
 * builtinAOContext(visibility sampled with screenUV). AO off is a rebuilt single lit pass.
 */
export const buildGtao: ArmBuilder<'gtao'> = (renderer, arm) => {
  refuseReversedDepth(renderer);
  if (arm.graph.occlusion === 'authored-map') return buildAuthoredAo(renderer, arm);
  if (arm.graph.occlusion === 'deferred-indirect') return buildDeferredAo(renderer, arm);
  if (arm.graph.temporal !== 'off' || arm.graph.cameraCut !== 'none') return buildGtaoTemporal(renderer, arm);
  const { graph, width, height } = arm;
  const s = buildAoScene(graph, width / height);
  presentScene(s, graph);
  const { scene, camera } = s;
  const target = hdrTarget(width, height, `hdr-${arm.name}`);
  const pipeline = new THREE.RenderPipeline(renderer);
  pipeline.outputColorTransform = false;
  const has = (f: (typeof arm.features)[number]) => arm.features.includes(f);
  const state = aoState(arm);

  let chain: AoChain | null =
    state === 'never'
      ? null
      : aoChain(scene, camera, graph, {
          normalMrt: has('normal-mrt'),
          velocityMrt: has('velocity-mrt'),
          denoise: has('denoise'),
          pixelWorldSize: pixelWorldSize(camera, s.nearest, height),
        });
  if (chain && state === 'zero-strength') chain.strength.value = 0;
  if (chain && graph.transparentPolicy === 'screen-ao-node') {
    // builtinAOContext() returns a transparent material's own AO unchanged: the policy authors it.
    for (const { mesh } of s.meshes) {
      const m = mesh.material as THREE.MeshStandardNodeMaterial;
      if (m.transparent) m.aoNode = chain.materialVisibility;
    }
  }
  let lit = litOutput(scene, camera, graph, chain);
  // A display output puts one output owner and the UI after the lit frame.
  const present = (n: THREE.Node) => (graph.output === 'display' ? displayOutput(n, graph, chain) : n);
  pipeline.outputNode = drawnOutput(graph.drawUntil, present(lit.outputNode), chain);
  const facts: Record<string, number> = {
    [GTAO_FACTS.transparentMaterials]: s.meshes.filter((m) => (m.mesh.material as THREE.Material).transparent).length,
    'built.camera-aspect': camera.aspect,
  };
  const own = armFrame(renderer, target, pipeline);
  const draw = countTraversals(s.meshes[0]!.mesh, countShaderReadsOnFirstDraw(renderer, own.draw, facts), facts);

  if (state === 'toggled' && chain) {
    draw();
    if (graph.aoBypass === 'rebuild') {
      // The seed's rule: replace the output graph and mark the pipeline dirty; nothing of AO stays.
      chain.dispose();
      lit.litPass.dispose();
      chain = null;
      lit = litOutput(scene, camera, graph, null);
      pipeline.outputNode = present(lit.outputNode);
      pipeline.needsUpdate = true;
    } else chain.strength.value = 0;
  }

  const views: OwnedView[] = [];
  if (graph.output === 'display') {
    facts[GTAO_FACTS.outputTransforms] = outputTransforms(pipeline);
    const hdrPipeline = new THREE.RenderPipeline(renderer);
    hdrPipeline.outputColorTransform = false;
    hdrPipeline.outputNode = lit.outputNode;
    views.push(sameFrameView(renderer, own, AO_VIEW.litHdr, 'lit-hdr', hdrPipeline, hdrTarget(width, height, AO_VIEW.litHdr), 'float16'));
  }
  // Views of the arm's own frame come first, each read right after the arm's draw (sameFrameDraw).
  if (chain) {
    const c = chain;
    views.push(sameFrameScalarView(renderer, own, AO_VIEW.visibility, 'ao-visibility', c.screenVisibility, width, height));
    if (isProbeArm(arm) && has('denoise')) {
      views.push(sameFrameScalarView(renderer, own, AO_VIEW.rawVisibility, 'ao-raw-visibility', c.rawScreenVisibility, width, height));
      if (graph.upsampling === 'depth-weighted') {
        // GTAONode sizes its target round(scale * size) (GTAONode.setSize).
        const [rw, rh] = [Math.round(graph.resolutionScale * width), Math.round(graph.resolutionScale * height)];
        const texel = floor(screenCoordinate.xy);
        const reduced = c.aoTexture.load(ivec2(texel)).r;
        views.push(sameFrameScalarView(renderer, own, AO_VIEW.reducedVisibility, 'ao-reduced-visibility', reduced, rw, rh, 'float32'));
        views.push(
          sameFrameScalarView(
            renderer,
            own,
            AO_VIEW.viewDistance,
            'view-distance',
            viewDistanceAt(c.depth, camera, texel),
            width,
            height,
            'float32',
          ),
        );
      }
    }
    if (reads(arm, AO_VIEW.geometry)) views.push(geometryView(renderer, s, width, height));
    if (isProbeArm(arm)) {
      views.push(
        imageView(renderer, AO_VIEW.hdrScrambledUv, 'final-hdr-scrambled-uv', pipeline, width, height, (d) => {
          const restore = scrambleUvs(s);
          d();
          restore();
        }),
      );
      if (graph.camera === 'screen-edge') {
        views.push(
          scalarView(renderer, AO_VIEW.visibilityEdge, 'ao-visibility-edge', c.screenVisibility, width, height, (d) => {
            setEdgeWindow(camera, width / height, 'edge');
            d();
            setEdgeWindow(camera, width / height, 'centre');
          }),
        );
        // Dynamic contact: the same frame with the box lifted 2 m off the floor.
        const box = boxOf(s);
        views.push(
          scalarView(renderer, AO_VIEW.visibilityLifted, 'ao-visibility-occluder-lifted', c.screenVisibility, width, height, (d) => {
            box.position.y += 2;
            box.updateMatrixWorld(true);
            d();
            box.position.y -= 2;
            box.updateMatrixWorld(true);
          }),
        );
      }
      const fg = s.meshes.filter((m) => m.region === AO_REGION.foreground).map((m) => m.mesh);
      const withoutForeground = (d: () => void) => {
        fg.forEach((m) => (m.visible = false));
        d();
        fg.forEach((m) => (m.visible = true));
      };
      if (fg.length > 0) {
        views.push(
          scalarView(
            renderer,
            AO_VIEW.visibilityNoForeground,
            'ao-visibility-no-foreground',
            c.screenVisibility,
            width,
            height,
            withoutForeground,
          ),
        );
        if (has('denoise'))
          views.push(
            scalarView(
              renderer,
              AO_VIEW.rawVisibilityNoForeground,
              'ao-raw-visibility-no-foreground',
              c.rawScreenVisibility,
              width,
              height,
              withoutForeground,
            ),
          );
      }
    }
  }

  if (chain && isProbeArm(arm) && has('velocity-mrt') && graph.boxSpeed > 0)
    views.push(...velocityViews(renderer, s, chain, graph, width, height));

  // Only what this arm draws: the prepass alone, the AO chain without the lit pass, or all of it.
  const passes = (): PassDescription[] => [
    ...(chain?.passes() ?? []).slice(0, graph.drawUntil === 'prepass' ? 1 : undefined),
    ...(graph.drawUntil === 'lit' ? [scenePass('lit', lit.litPass.renderTarget)] : []),
    { name: 'output', kind: 'output', attachments: describeTarget(target, () => ['output']) },
  ];
  const roots = (): THREE.Node[] =>
    graph.drawUntil === 'lit' ? [lit.outputNode, lit.litPass, ...(chain ? [chain.materialVisibility] : [])] : [pipeline.outputNode];

  if (chain) {
    facts[GTAO_FACTS.gtaoSamples] = chain.aoNode.samples.value as number;
    facts['built.gtao-radius'] = chain.aoNode.radius.value as number;
    facts[GTAO_FACTS.gtaoResolutionScale] = chain.aoNode.resolutionScale;
    facts[GTAO_FACTS.gtaoDefaultResolutionScale] = chain.defaultResolutionScale;
    facts[GTAO_FACTS.gtaoNormalFromMrt] = chain.aoNode.normalNode !== null ? 1 : 0;
    facts[GTAO_FACTS.gtaoTemporalFiltering] = chain.aoNode.useTemporalFiltering ? 1 : 0;
    facts['built.ao-strength'] = chain.strength.value;
    facts['built.gtao-radius'] = chain.aoNode.radius.value as number;
    facts['built.gtao-thickness'] = chain.aoNode.thickness.value as number;
    facts[GTAO_FACTS.renderUnitsPerMeter] = new THREE.Vector3().setFromMatrixScale(s.scene.matrixWorld).x;
  }
  return {
    draw,
    views: [{ name: AO_VIEW.hdr, role: 'final-hdr', target, texelType: 'float16', draw }, ...views],
    passes,
    nodeCounts: () => countNodes(roots()),
    facts,
    dispose() {
      views.forEach((v) => v.dispose());
      pipeline.dispose();
      target.dispose();
      chain?.dispose();
      s.dispose();
    },
  };
};

/**
 * Presented motion: the scene pass's velocity attachment of the second of two frames drawn at the
 * probe's poses (three's velocity reads each object's world matrix from its previous draw), and the
 * geometry at the previous presented pose beside the `geometry` view at the current one.
 */
function velocityViews(
  renderer: THREE.WebGPURenderer,
  s: AoScene,
  chain: AoChain,
  graph: GraphOf<'gtao'>,
  width: number,
  height: number,
): OwnedView[] {
  const box = boxOf(s);
  const x0 = box.position.x;
  const at = (offset: number) => {
    box.position.x = x0 + offset;
    box.updateMatrixWorld(true);
  };
  const poses = velocityProbePoses(graph);
  const pipeline = new THREE.RenderPipeline(renderer);
  pipeline.outputColorTransform = false;
  const v = chain.prepass.getTextureNode('velocity');
  pipeline.outputNode = vec4(v.x, v.y, 0, 1);
  const velocity = imageView(renderer, AO_VIEW.velocity, 'probe-velocity', pipeline, width, height, (d) => {
    at(poses.previous);
    d();
    at(poses.current);
    d();
    at(0);
  });
  const previous = geometryView(renderer, s, width, height);
  return [
    {
      ...velocity,
      dispose() {
        velocity.dispose();
        pipeline.dispose();
      },
    },
    {
      ...previous,
      name: AO_VIEW.geometryPrevious,
      draw: () => {
        at(poses.presentedPrevious);
        previous.draw();
        at(0);
      },
    },
  ];
}
