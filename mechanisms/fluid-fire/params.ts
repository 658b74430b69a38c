import { z } from 'zod';
import { int, real, vec3Of } from '../../schemas/param-ranges.js';

/** Bounded volumetric fluid fire: the seed's 3D textures, fixed compute schedule and raymarch, sized by tier. */
export const FluidFireGraph = z.strictObject({
  kind: z.literal('fluid-fire'),
  /**
   * `fire`: mesh-vertex emission under buoyancy; `translation`: a uniform velocity carrying a dye blob
   * (advection check); `forces`: uniform dye at rest, so one step's velocity is the forces alone.
   */
  scenario: z.enum(['fire', 'translation', 'forces']).default('fire'),
  /** World box in metres (seed: 7.6200376 x 5.9751163 x 3.7697034). */
  worldSize: vec3Of(0.1, 100).default([7.6200376, 5.9751163, 3.7697034]),
  /** Voxels along the longest world axis (seed full tier: physics 80, render 100). */
  physicsVoxels: int(4, 128),
  renderVoxels: int(4, 160),
  /** Side of the periodic curl-noise texture (seed: 64). */
  curlSize: int(4, 64).default(64),
  /** Accumulator steps run from a reset before each frame's raymarch. */
  steps: int(1, 120),
  /** Shader step (seed: 1/30 s x simulation speed 1.5 = 0.05 s). */
  stepSeconds: real(1e-4, 10).default(0.05),
  /** Simulation time at the first step (the ambient turbulence band drifts with it). */
  startSeconds: real(0, 1000).default(0),
  /** Alternating Jacobi iterations (seed: 4; an odd count projects with stale pressure). */
  jacobiIterations: int(1, 400).default(4),
  /** `world-size` (velocity / worldSize into UVW, the seed) or the known mistake `none`. */
  velocityConversion: z.enum(['world-size', 'none']).default('world-size'),
  /** `seed`: unnormalised central differences x 5.82; the mistake `divided` divides them by 2 x the offset. */
  curlDifferences: z.enum(['seed', 'divided']).default('seed'),
  /** `seed`: the strength 0.2 on each band and again on their sum; the mistake `strength-once` drops the second. */
  turbulenceCombination: z.enum(['seed', 'strength-once']).default('seed'),
  translationVelocity: vec3Of(-20, 20).default([1, 0, 0.5]),
  collider: z.enum(['box', 'ellipsoid', 'none']).default('box'),
  /** Collider centre and half extents (the ellipsoid's radii), volume-local metres (origin at the box centre). */
  colliderCenter: vec3Of(-100, 100).default([1.2, 0.4, 0]),
  colliderHalfExtents: vec3Of(0.01, 100).default([0.5, 0.5, 0.5]),
  /** Collider linear (m/s) and angular (rad/s) velocity: the baked surface velocity is v + w x (p - centre). */
  colliderVelocity: vec3Of(-100, 100).default([0, 0, 0]),
  colliderAngularVelocity: vec3Of(-100, 100).default([0, 0, 0]),
  /** Emitter: an icosphere's vertices at this centre (volume-local metres) and radius. */
  emitterCenter: vec3Of(-100, 100).default([0, -2, 0]),
  emitterRadius: real(0.01, 10).default(0.6),
  /** Emitter multiplier (seed: 13 for the broad mesh). */
  emitMultiplier: real(0, 100).default(13),
  /** Special-colour mass added per unit of added density (seed: 1 for the teapot). */
  emitTintFactor: real(0, 10).default(0),
  /** Also read back the curl, vorticity and SDF-velocity fields, for the CPU step reference. */
  cpuReference: z.boolean().default(false),
  /** An opaque box in front of the fire: the raymarch must end at the scene depth it writes. */
  occluder: z.boolean().default(false),
  occluderCenter: vec3Of(-100, 100).default([0, -1.8, 2.3]),
  occluderHalfExtents: vec3Of(0.01, 100).default([0.7, 0.6, 0.3]),
  /** Raymarch steps (seed: 22) and volume pass scale (seed: 0.75). */
  raymarchSteps: int(1, 512).default(22),
  volumeScale: real(0.25, 1).default(0.75),
});
