import type { MetricSet } from '../../mechanisms/shared/metric-set.js';
import type { Measurement } from '../measurement.js';

const slugOf = (node: string) =>
  node
    .replace(/Node$/, '')
    .replace(/([a-z])([A-Z])/g, '$1-$2')
    .toLowerCase();

/**
 * Model only what a scene requires: node counts per arm, and attachments that exist although no
 * feature the arm declares (nor its output) needs them.
 */
export function pipelineMetrics(m: Measurement, set: MetricSet): void {
  let unneededTotal = 0;
  for (const arm of m.build.arms) {
    for (const [node, count] of Object.entries(arm.nodeCounts)) {
      set.put(
        `graph.${arm.name}.${slugOf(node)}-nodes`,
        count,
        'nodes',
        'Measured',
        `${node} instances reachable from arm ${arm.name}'s output graph as built in the page`,
      );
    }
    const needed = new Set(['output', ...arm.features]);
    const unneeded = arm.passes.flatMap((p) =>
      p.attachments.filter((a) => !a.neededBy.some((f) => needed.has(f))).map((a) => `${p.name}/${a.name}`),
    );
    unneededTotal += unneeded.length;
    set.put(
      `graph.${arm.name}.unneeded-attachments`,
      unneeded.length,
      'attachments',
      'Measured',
      `attachments built for arm ${arm.name} that none of its features [${arm.features.join(', ')}] needs${unneeded.length ? `: ${unneeded.join(', ')}` : ''}`,
    );
  }
  set.put(
    'graph.unneeded-attachments',
    unneededTotal,
    'attachments',
    'Measured',
    `attachments built that no declared feature of their arm needs, over ${m.build.arms.length} arms`,
  );
}
