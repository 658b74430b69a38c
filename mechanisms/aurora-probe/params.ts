import { z } from 'zod';
import { int, real } from '../../schemas/param-ranges.js';

/** The 32x16 upper-hemisphere equirect probe of the same emitting field (4 supersamples per texel). */
export const AuroraProbeGraph = z.strictObject({
  kind: z.literal('aurora-probe'),
  steps: int(1, 1000),
  intensity: real(0, 10),
  timeSeconds: real(0, 1e4),
  /** The probe is also read back with the frame clock this much later (field time held). */
  laterSeconds: real(0.001, 1e4),
  observerHeight: real(-100, 1000).default(10),
  /** `texel` (the seed: texel + sampleIndex*3.7) or `frame-time`, the known mistake that makes the probe pulse. */
  probeJitter: z.enum(['texel', 'frame-time']).default('texel'),
  footprint: z.enum(['seed', 'widened']).default('seed'),
  /** Step counts the probe is also rendered at, to compare its 40 steps with. */
  referenceSteps: z.array(int(1, 1000)).max(2).default([]),
});
