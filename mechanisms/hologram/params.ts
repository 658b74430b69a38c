import { z } from 'zod';
import { real } from '../../schemas/param-ranges.js';

/** Additive holographic rim shells: a two-shape handover, a far band probe and a squashed rim instance. */
export const HologramGraph = z.strictObject({
  kind: z.literal('hologram'),
  /** Absolute elapsed time: the cycle index and sweep progress are read from it. */
  timeSeconds: real(0, 1e4),
  cameraDistance: real(2, 5000).default(5),
  /** Camera elevation about the live sweep line (0: the eye on the line's plane). */
  cameraElevationDeg: real(-85, 85).default(0),
  /** Distance of the far shell whose scanlines must fade to the band mean. */
  farDistance: real(10, 1e5).default(150),
  /** Non-uniform scale of the rim-check instance. */
  rimScaleX: real(0.001, 10).default(1.6),
  rimScaleY: real(0.001, 10).default(0.6),
  rimScaleZ: real(0.001, 10).default(1),
  glitch: z.boolean().default(true),
  /** The time the per-vertex glitch audit evaluates the glitch at: 19.8 s puts a displaced band across the unit shape. */
  glitchAuditSeconds: real(0, 1e4).default(19.8),
  /** `absolute`: each frame reads its own elapsed time (the seed); `accumulated`, the known mistake: one fixed step per drawn frame, desynchronised by dropped frames. */
  cycleClock: z.enum(['absolute', 'accumulated']).default('absolute'),
  /** `band-mean` (the seed: 0.25 for pow(fract(x), 3)) or `zero`, the known mistake that dims with distance. */
  scanlineFade: z.enum(['band-mean', 'zero']).default('band-mean'),
  /** `footprint`: the band keep fades by periods per pixel (the seed); `none`, the known mistake: an unfiltered band that aliases as the shell recedes. */
  scanlineFilter: z.enum(['footprint', 'none']).default('footprint'),
  /** `shared` union range (the seed) or `per-shape`, the known mistake that makes the sweep line jump. */
  sweepRange: z.enum(['shared', 'per-shape']).default('shared'),
  /** `inverse-transpose` normal matrix (the seed) or `model-basis`, the known mistake on squashed instances. */
  rimNormal: z.enum(['inverse-transpose', 'model-basis']).default('inverse-transpose'),
  /** `abs` incidence |N.V| (the seed) or `signed` N.V, the known mistake that blanks the facing-away side of a silhouette. */
  fresnelIncidence: z.enum(['abs', 'signed']).default('abs'),
});
