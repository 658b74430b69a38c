import { float, floor, mod, renderOutput, screenCoordinate, select, vec3, vec4 } from 'three/tsl';
import * as THREE from 'three/webgpu';
import type { GraphOf } from '../../shared/page/types.js';
import { AO_UI } from '../probe-views.js';
import type { AoChain } from './chain.js';

type GtaoGraph = GraphOf<'gtao'>;

/**
 * The display half of the production graph: one output owner tone-maps the lit HDR frame
 * (Reinhard, the renderer's exposure) and encodes sRGB, then the UI rows are composited over the
 * display-referred frame. The mistakes: a second output transform over the first, and the finished
 * frame, UI included, multiplied by the visibility.
 */
export function displayOutput(lit: THREE.Node, graph: GtaoGraph, chain: AoChain | null): THREE.Node {
  let displayed = renderOutput(lit, THREE.ReinhardToneMapping, THREE.SRGBColorSpace) as THREE.Node<'vec4'>;
  if (graph.outputTransform === 'twice')
    displayed = renderOutput(displayed, THREE.ReinhardToneMapping, THREE.SRGBColorSpace) as THREE.Node<'vec4'>;
  const uiRow = mod(floor(screenCoordinate.y), float(AO_UI.period)).lessThan(float(AO_UI.rows));
  let frame = select(uiRow, vec4(vec3(...AO_UI.color), 1), displayed) as THREE.Node<'vec4'>;
  if (graph.aoComposition === 'display-multiply' && chain) frame = frame.mul(vec4(vec3(chain.screenVisibility), 1));
  return frame;
}

/** Output transforms the drawn frame passes through: RenderOutputNodes in its graph plus the pipeline's own. */
export function outputTransforms(pipeline: THREE.RenderPipeline): number {
  const seen = new Set<number>();
  let found = 0;
  const visit = (node: THREE.Node) => {
    if (seen.has(node.id)) return;
    seen.add(node.id);
    if ((node as unknown as { isRenderOutputNode?: boolean }).isRenderOutputNode) found++;
    for (const child of node.getChildren()) visit(child);
  };
  if (pipeline.outputNode) visit(pipeline.outputNode);
  return found + (pipeline.outputColorTransform ? 1 : 0);
}
