import { z } from 'zod';
import { int, real, vec3Of } from '../../schemas/param-ranges.js';

/**
 * Ship-conforming reentry plasma (procedural-vfx seed, procedural-vfx-system reference): a shell
 * cloned from the ship mesh, a capsule-profile core wake, a haze wake and two side shear lobes,
 * framed at the hull's support point along the fall direction. The seed's constants are
 * parameters with the seed's values as defaults, so a drifted page constant is a manifest change
 * the gates (which read the seed's numbers from `seedValues`) must catch. Every non-default enum
 * value is a known mistake built on purpose.
 */
export const ReentryGraph = z.strictObject({
  kind: z.literal('reentry'),
  timeSeconds: real(0, 1e4),
  /** Fall direction in the ship's local frame (normalised by the page). */
  fallDirection: vec3Of(-1, 1).default([1, -0.35, 0.2]),
  /** External flow added to the shell's noise phase (seed: time * 5.4 + externalFlow * 0.08). */
  externalFlow: real(-1e4, 1e4).default(0),
  /** Shell scale about the ship's origin (seed: 1.005). */
  shellScale: real(0.5, 2).default(1.005),
  /** Core wake expansion (seed: 1.9). */
  expansion: real(0, 10).default(1.9),
  /** Core wake radial x longitudinal segments (seed: 52 x 26). */
  coreRadialSegments: int(3, 256).default(52),
  coreLongitudinalSegments: int(1, 256).default(26),
  /** Haze and lobe opacity (seed: 0.28 and 0.34). */
  hazeOpacity: real(0, 1).default(0.28),
  lobeOpacity: real(0, 1).default(0.34),
  /** Facing mask edges (seed: smoothstep(0.18, 0.96, facing)). */
  facingLow: real(0, 1).default(0.18),
  facingHigh: real(0, 1).default(0.96),
  /** `composed` shell + core + haze + two lobes (the seed), or `single-emitter`, the mistake of one emitter (the core alone). */
  composition: z.enum(['composed', 'single-emitter']).default('composed'),
  /** `ship-clone` (the seed: the ship's own mesh scaled), or `sphere`, the mistake of a generic sphere around the hull. */
  shellShape: z.enum(['ship-clone', 'sphere']).default('ship-clone'),
  /** `support-point` (the seed), or `centre`, the mistake of starting the wake at the ship's origin. */
  wakeOrigin: z.enum(['support-point', 'centre']).default('support-point'),
  /** `local-right` fallback when up is nearly parallel to the fall direction (the seed), or `none`. */
  wakeFrameFallback: z.enum(['local-right', 'none']).default('local-right'),
  /** `seed` pass state (additive, no depth write, polygon offset on the shell, no depth test on the wakes), or `default-material`. */
  passState: z.enum(['seed', 'default-material']).default('seed'),
  /** An unrelated opaque box `behind` the wake as seen from the camera (assumption holds), or `in-front` of it. */
  occluder: z.enum(['behind', 'in-front']).default('behind'),
});
export type ReentryGraph = z.infer<typeof ReentryGraph>;
