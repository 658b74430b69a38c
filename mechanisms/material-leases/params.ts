import { z } from 'zod';
import { real } from '../../schemas/param-ranges.js';

/**
 * A cause-map producer advancing one generation while the material holds a lease on the current
 * one: the field f(u, g) = base + step g + amplitude sin(2 pi frequency u) of generation g over the
 * map's horizontal coordinate u.
 */
export const MaterialLeasesGraph = z.strictObject({
  kind: z.literal('material-leases'),
  base: real(0, 1),
  step: real(0, 1),
  amplitude: real(0, 0.5),
  frequency: real(0, 8),
  /**
   * `ping-pong`: the new generation goes to the other of two targets; the known mistake `in-place`
   * renders it into the leased target itself.
   */
  generations: z.enum(['ping-pong', 'in-place']).default('ping-pong'),
});
