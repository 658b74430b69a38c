import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { GTAO_FACTS } from './facts.js';

/** Scene traversals per frame of each arm: the draws of one receiver mesh the renderer made in the arm's latest frame. */
export function gtaoTraversalMetrics(inputs: MetricInputs, out: MetricSet): void {
  for (const arm of inputs.build.arms) {
    const n = arm.facts[GTAO_FACTS.sceneTraversals];
    if (n === undefined) continue;
    const src = `draws of the scene's first receiver mesh in one frame of arm ${arm.name} (onBeforeRender calls counted in the page), ${inputs.adapter}`;
    out.put(`graph.${arm.name}.scene-traversals`, n, 'traversals / frame', 'Measured', src);
    if (arm.name === inputs.primary) out.put('graph.scene-traversals', n, 'traversals / frame', 'Measured', src);
  }
}
