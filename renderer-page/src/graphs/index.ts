import type { Arm, Graph } from '../../../schemas/manifest.js';
import { buildAuroraSlab } from './aurora-slab.js';
import { buildGtao } from './gtao.js';
import { buildMaterialPlate } from './material-plate.js';
import type { BuiltGraph, GraphContext } from './types.js';

/** One builder per mechanism; the manifest's graph kind picks it. */
export function buildGraph(ctx: GraphContext, graph: Graph, arms: Arm[]): BuiltGraph {
  switch (graph.kind) {
    case 'material-plate':
      return buildMaterialPlate(ctx, graph, arms);
    case 'gtao':
      return buildGtao(ctx, graph, arms);
    case 'aurora-slab':
      return buildAuroraSlab(ctx, graph, arms);
  }
}
