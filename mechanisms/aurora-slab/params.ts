import { z } from 'zod';
import { int, real } from '../../schemas/param-ranges.js';

export const AuroraGraph = z.strictObject({
  kind: z.literal('aurora-slab'),
  steps: int(1, 1000),
  referenceSteps: z.array(int(1, 1000)).min(1).max(4),
  intensity: real(0, 10),
  timeSeconds: real(0, 1e4),
  fovDeg: real(10, 120),
  pitchDeg: real(-10, 89),
  /** Observer anchor height (seed: 10); the ray is advanced 10 units before intersection. 50..125 starts inside the slab. */
  observerHeight: real(-100, 1000).default(10),
  /** `step-length` (the seed) or `unweighted`, the known mistake that drops stepLength from accumulation. */
  accumulation: z.enum(['step-length', 'unweighted']).default('step-length'),
  /**
   * `seed` 500 x 1000 footprint; `widened` (x40), the known mistake that stuffs a horizon band; or
   * `misoriented` (X and Z extents swapped), the known mistake that clips the main lobes.
   */
  footprint: z.enum(['seed', 'widened', 'misoriented']).default('seed'),
  /** `quarter-step` (the seed) or `none`, the known mistake behind horizontal slice flicker. */
  startJitter: z.enum(['quarter-step', 'none']).default('quarter-step'),
  /** `raster` (the seed: the raster camera's FOV) or `fov-mismatch`, the known mistake whose material FOV disagrees (curtains vanish overhead). */
  rayCamera: z.enum(['raster', 'fov-mismatch']).default('raster'),
});
