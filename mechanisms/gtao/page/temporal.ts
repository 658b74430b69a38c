import type TRAANode from 'three/addons/tsl/display/TRAANode.js';
import { traa } from 'three/addons/tsl/display/TRAANode.js';
import { builtinAOContext, mrt, output, pass, velocity } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { nextFrame, nodeFrameOf } from '../../shared/page/node-frame.js';
import { describeTarget, hdrTarget, scenePass } from '../../shared/page/targets.js';
import type { ArmBuilder, PassDescription } from '../../shared/page/types.js';
import { GTAO_FACTS } from '../facts.js';
import { AO_VIEW, historyKeys } from '../probe-views.js';
import { aoChain, countNodes, pixelWorldSize } from './chain.js';
import { applyHistoryEvent } from './history.js';
import { presentScene } from './physics.js';
import { buildAoScene } from './scenes.js';
import { geometryView, imageView, type OwnedView, scalarView } from './views.js';

/** Frames of history accumulated at the first pose before the cut. */
const HISTORY_FRAMES = 4;

/**
 * Temporal GTAO: useTemporalFiltering only rotates the pattern; a TRAANode over the final HDR
 * beauty (with velocity) supplies history. `rotation-only` is the mistake of rotating without it.
 * Each history event (a camera cut, changed geometry, parameters, quality, scale or radiance) either
 * replaces and disposes the TRAA node and the output graph (the seed's rule: TRAANode has no public
 * reset and no radiance-reactive mask) or keeps its history (the mistake).
 */
export const buildGtaoTemporal: ArmBuilder<'gtao'> = (renderer, arm) => {
  const { graph, width, height } = arm;
  if (graph.drawUntil !== 'lit')
    throw new Error(`drawUntil '${graph.drawUntil}' is for the non-temporal graph: temporal AO always draws the lit image`);
  const s = buildAoScene(graph, width / height);
  presentScene(s, graph);
  const { scene, camera } = s;
  const target = hdrTarget(width, height, `hdr-${arm.name}`);
  const has = (f: (typeof arm.features)[number]) => arm.features.includes(f);
  const chain = has('ao')
    ? aoChain(scene, camera, graph, {
        normalMrt: has('normal-mrt'),
        denoise: has('denoise'),
        pixelWorldSize: pixelWorldSize(camera, s.nearest, height),
      })
    : null;

  const litPass = pass(scene, camera);
  if (chain) litPass.contextNode = builtinAOContext(chain.materialVisibility);
  const withTraa = graph.temporal === 'traa';
  if (withTraa) litPass.setMRT(mrt({ output, velocity }));
  const makeTraa = () =>
    traa(litPass.getTextureNode('output'), litPass.getTextureNode('depth'), litPass.getTextureNode('velocity'), camera);
  let traaNode: TRAANode | null = withTraa ? makeTraa() : null;
  let traaCreated = traaNode ? 1 : 0;
  const pipeline = new THREE.RenderPipeline(renderer);
  pipeline.outputColorTransform = false;
  pipeline.outputNode = traaNode ?? litPass;

  const facts: Record<string, number> = { 'built.camera-aspect': camera.aspect };
  const draw = () => {
    nextFrame(renderer);
    renderer.setRenderTarget(target);
    pipeline.render();
    // A live resolve has sized its private resolve target to the beauty pass (read from the object).
    const resolve = (traaNode as unknown as { _resolveRenderTarget?: THREE.RenderTarget } | null)?._resolveRenderTarget;
    facts[GTAO_FACTS.traaResolved] = resolve && resolve.width === width && resolve.height === height ? 1 : 0;
  };

  const replaceTraa = () => {
    traaNode?.dispose();
    traaNode = makeTraa();
    traaCreated += 1;
    pipeline.outputNode = traaNode;
    pipeline.needsUpdate = true;
  };
  const frameId = () => nodeFrameOf(renderer).frameId;
  /** GTAO rotates its pattern with frameId % 6: the phase the `visibility` view was drawn at. */
  let visibilityPhase = 0;
  const ROTATIONS = 6;
  /** Advance node frames so the next draw renders at this rotation phase. */
  const atPhase = (phase: number) => {
    while ((frameId() + 1) % ROTATIONS !== phase) nextFrame(renderer);
  };
  const views: OwnedView[] = [];
  if (chain) {
    views.push(
      scalarView(renderer, AO_VIEW.visibility, 'ao-visibility', chain.screenVisibility, width, height, (d) => {
        d();
        visibilityPhase = frameId() % ROTATIONS;
      }),
    );
    views.push(geometryView(renderer, s, width, height));
  }
  if (traaNode) views.push(resizeProbe());
  let reference: THREE.RenderPipeline | null = null;
  let freshTraa: TRAANode | null = null;
  const events = withTraa && graph.cameraCut !== 'none' ? graph.historyEvents : [];
  if (events.length > 0) {
    const ref = new THREE.RenderPipeline(renderer);
    ref.outputColorTransform = false;
    reference = ref;
    const jitterOf = (t: TRAANode) => t as unknown as { _jitterIndex: number };
    for (const e of events) {
      const keys = historyKeys(e);
      // The first frame after the event, against a TRAANode that has never drawn (no history) in
      // the same state and the same jitter phase: any difference is history carried across it.
      let jitterAtEvent = 0;
      let phaseAtEvent = 0;
      views.push(
        imageView(renderer, keys.after, `final-hdr-after-${e}`, pipeline, width, height, (d) => {
          for (let i = 0; i < HISTORY_FRAMES; i++) draw();
          // Read from the pipeline itself: which output node drew the history, which the first frame after the event.
          const historyNode = (pipeline.outputNode as THREE.Node).id;
          const undo = applyHistoryEvent(e, s, chain);
          if (graph.cameraCut === 'rebuild') replaceTraa();
          jitterAtEvent = jitterOf(traaNode!)._jitterIndex;
          d();
          phaseAtEvent = frameId() % ROTATIONS;
          facts[keys.historyNode] = historyNode;
          facts[keys.afterNode] = (pipeline.outputNode as THREE.Node).id;
          undo();
          if (graph.cameraCut === 'rebuild') replaceTraa();
        }),
      );
      views.push(
        imageView(renderer, keys.fresh, `final-hdr-fresh-${e}`, ref, width, height, (d) => {
          freshTraa?.dispose();
          freshTraa = makeTraa();
          jitterOf(freshTraa)._jitterIndex = jitterAtEvent;
          ref.outputNode = freshTraa;
          ref.needsUpdate = true;
          atPhase(phaseAtEvent);
          const undo = applyHistoryEvent(e, s, chain);
          d();
          undo();
        }),
      );
      if (chain) {
        views.push(
          scalarView(renderer, keys.visibilityAfter, `ao-visibility-after-${e}`, chain.screenVisibility, width, height, (d) => {
            atPhase(visibilityPhase);
            const undo = applyHistoryEvent(e, s, chain);
            d();
            undo();
          }),
        );
      }
    }
  }

  /**
   * TRAANode's restart on resize, read from the renderer's own calls: how often one frame copies
   * the beauty texture into the TRAANode's history (its restart seeds history from the current
   * frame), for the last frame at the arm's size and the first two at a half-size drawing buffer
   * (passes size themselves to it), all by the node that drew the history. Its readback is the
   * second frame at the new size.
   */
  function resizeProbe(): OwnedView {
    const seedsIn = (frame: () => void) => {
      const history = (traaNode as unknown as { _historyRenderTarget: THREE.RenderTarget })._historyRenderTarget;
      const copy = renderer.copyTextureToTexture.bind(renderer);
      let seeds = 0;
      renderer.copyTextureToTexture = (src, dst, ...rest) => {
        if (src === litPass.renderTarget.texture && dst === history.texture) seeds++;
        return copy(src, dst, ...rest);
      };
      try {
        frame();
      } finally {
        renderer.copyTextureToTexture = copy;
      }
      return seeds;
    };
    const [hw, hh] = [Math.max(1, Math.floor(width / 2)), Math.max(1, Math.floor(height / 2))];
    return imageView(renderer, AO_VIEW.afterResize, 'final-hdr-after-resize', pipeline, hw, hh, (d) => {
      for (let i = 0; i < HISTORY_FRAMES - 1; i++) draw();
      facts[GTAO_FACTS.traaSameSizeHistorySeeds] = seedsIn(draw);
      renderer.setSize(hw, hh, false);
      try {
        // Two frames: TRAANode compares its history with the beauty target before the beauty pass resizes it, so it restarts on the second.
        facts[GTAO_FACTS.traaResizeHistorySeeds] = seedsIn(() => {
          d();
          d();
        });
      } finally {
        renderer.setSize(width, height, false);
      }
    });
  }

  const passes = (): PassDescription[] => {
    const out = [...(chain?.passes() ?? []), scenePass('lit', litPass.renderTarget)];
    out.push({ name: 'output', kind: 'output', attachments: describeTarget(target, () => ['output']) });
    return out;
  };
  Object.assign(
    facts,
    chain
      ? {
          [GTAO_FACTS.gtaoSamples]: chain.aoNode.samples.value as number,
          [GTAO_FACTS.gtaoResolutionScale]: chain.aoNode.resolutionScale,
          [GTAO_FACTS.gtaoNormalFromMrt]: chain.aoNode.normalNode !== null ? 1 : 0,
          [GTAO_FACTS.gtaoTemporalFiltering]: chain.aoNode.useTemporalFiltering ? 1 : 0,
        }
      : {},
  );
  return {
    draw,
    views: [{ name: AO_VIEW.hdr, role: 'final-hdr', target, texelType: 'float16', draw }, ...views],
    passes,
    nodeCounts: () => countNodes([pipeline.outputNode as THREE.Node, litPass, ...(chain ? [chain.materialVisibility] : [])]),
    get facts() {
      return { ...facts, [GTAO_FACTS.traaNodesCreated]: traaCreated };
    },
    dispose() {
      views.forEach((v) => v.dispose());
      reference?.dispose();
      freshTraa?.dispose();
      pipeline.dispose();
      traaNode?.dispose();
      target.dispose();
      chain?.dispose();
      s.dispose();
    },
  };
};
