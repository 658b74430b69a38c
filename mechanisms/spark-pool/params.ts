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
  /** The spark contract (defaults: the seed's): lifetime, velocity decay rate, peak sprite scale, sprite radius, X/Z spawn speed bound. */
  lifetimeSeconds: real(0.05, 20).default(1.3),
  velocityDecay: real(0.001, 100).default(16),
  maxScale: real(0, 10).default(0.4),
  spriteRadius: real(0.01, 0.5).default(0.4),
  spawnSpeedXZ: real(0, 50).default(2),
  /** The spark's core colour (the seed: (1, 0.5, 0), times sparkMultiplier). */
  sparkCoreColour: z.tuple([real(0, 1), real(0, 1), real(0, 1)]).default([1, 0.5, 0]),
  /** The dark red the spark colour ends at: the seed names the colour, not its value. */
  sparkEndColour: z.tuple([real(0, 1), real(0, 1), real(0, 1)]).default([0.3, 0.02, 0]),
  /** Debris lifetime range in seconds (the seed: random 2 -> 4) and sphere radius (the seed: 0.45). */
  debrisLifetimeSeconds: z.tuple([real(0.05, 60), real(0.05, 60)]).default([2, 4]),
  debrisRadius: real(0.01, 5).default(0.45),
  /** Debris shading (the seed: a Fresnel-shaped colour response, a directional fake-AO tint, environment term 0.05). */
  debrisEnvironment: real(0, 1).default(0.05),
  projectileMultiplier: real(0, 1000).default(30),
  laserMultiplier: real(0, 1000).default(10),
});
