import { z } from 'zod';
import { int, real } from '../../schemas/param-ranges.js';

/** The preallocated instanced spark pool: seeded bursts, analytic age, dense-swap removal. */
export const SparkPoolGraph = z.strictObject({
  kind: z.literal('spark-pool'),
  /** Preallocated instances (the seed's full tier: 12000). */
  capacity: int(1, 20000),
  bursts: int(1, 200),
  burstSize: int(1, 20000),
  burstIntervalSeconds: real(0.01, 10),
  /** `sparks`: additive HDR points; `debris`: opaque pieces that dissolve per instance over their life, removed at its end. */
  particles: z.enum(['sparks', 'debris']).default('sparks'),
  /** `dense` swap (matrix, every attribute slice, entity map), or the known mistake `count-only` (only mesh.count). */
  swap: z.enum(['dense', 'count-only']).default('dense'),
  /** `seeded` per-entity generators from the manifest seed, or the known mistake `math-random`. */
  random: z.enum(['seeded', 'math-random']).default('seeded'),
  /** HDR multipliers of the seed's hierarchy (spark core > projectile > laser > ordinary surface). */
  sparkMultiplier: real(0, 1000).default(80),
  projectileMultiplier: real(0, 1000).default(30),
  laserMultiplier: real(0, 1000).default(10),
});
