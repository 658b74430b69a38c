import { textureBytes } from '../../mechanisms/shared/formulas.js';
import type { ArmGraph, Attachment, PipelineGraph } from '../../schemas/bundle-files.js';
import type { Measurement } from '../measurement.js';
import { measured as M, num } from './labels.js';

/** pipeline-graph.json: every pass, attachment, format and byte count each arm built. */
export function pipelineGraph(header: { schemaVersion: 2; bundleId: string }, m: Measurement, graphKind: string): PipelineGraph {
  return {
    ...header,
    graphKind,
    arms: m.build.arms.map((arm, i): ArmGraph => {
      const passes = arm.passes.map((p) => ({
        name: p.name,
        kind: p.kind,
        attachments: p.attachments.map((a) => {
          const src = `${a.name} as built in the page, arm ${arm.name}`;
          return {
            ...a,
            neededBy: a.neededBy as Attachment['neededBy'],
            width: M(a.width, 'px', src),
            height: M(a.height, 'px', src),
            bytes: num(
              textureBytes(a.width, a.height, a.format, a.type),
              'bytes',
              'Derived',
              `bytesPerTexel(${a.format}, ${a.type}) * ${a.width} * ${a.height}`,
            ),
          };
        }),
      }));
      const total = passes.flatMap((p) => p.attachments).reduce((s, a) => s + a.bytes.value, 0);
      return {
        name: arm.name,
        role: m.plan.arms[i]!.role,
        features: arm.features as ArmGraph['features'],
        passes,
        nodeCounts: Object.fromEntries(
          Object.entries(arm.nodeCounts).map(([k, v]) => [k, M(v, 'nodes', `traversal of arm ${arm.name}'s output graph`)]),
        ),
        attachmentBytes: num(total, 'bytes', 'Derived', 'sum of the attachment bytes of every pass of this arm'),
      };
    }),
  };
}
