import { z } from 'zod';
import { int, real } from '../../schemas/param-ranges.js';

/** N instances with per-instance dissolve on one instanced material, casting masked shadows. */
export const MaterialInstancesGraph = z.strictObject({
  kind: z.literal('material-instances'),
  instances: int(1, 64),
  /** Base dissolve threshold: 0 keeps every fragment, 1 dissolves every fragment. */
  dissolveThreshold: real(0, 1),
  /** Per-instance offsets spread around the base threshold (instance attribute values). */
  dissolveSpread: real(0, 1).default(0.5),
  /** Known mistake `cloned-material`: one cloned material per instance instead of an instance attribute. */
  perInstanceState: z.enum(['instance-attribute', 'cloned-material']).default('instance-attribute'),
  /** Known mistake `ignores-dissolve`: a maskShadowNode that keeps dissolved fragments in the shadow. */
  shadowMask: z.enum(['shared', 'ignores-dissolve']).default('shared'),
});
