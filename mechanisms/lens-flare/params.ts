import { z } from 'zod';
import { int, real } from '../../schemas/param-ranges.js';

/** Filmic HDR lens flare over a procedural HDR plate; the source placed by its 3D field angle. */
export const LensFlareGraph = z.strictObject({
  kind: z.literal('lens-flare'),
  /** Vertical FOV, the seed's permitted 26-105 degrees. */
  fovDeg: real(26, 105),
  /** Second FOV the isolated pupil is also rendered at, the source's field angle unchanged. */
  compareFovDeg: real(26, 105),
  /** Angle between the source direction and the camera forward; 0 is the optical axis, > 90 behind. */
  fieldAngleDeg: real(0, 180),
  /** Direction of the field offset around the axis, 0 = screen right, 90 = up. */
  rollDeg: real(-180, 180),
  cameraPitchDeg: real(-30, 60).default(6),
  /** Peak linear luminance of the plate's sun core (HDR; the extraction gate is 4-18). */
  sunLuminance: real(0, 20000),
  strength: real(0, 2),
  effectMix: int(0, 1).default(1),
  timeSeconds: real(0, 1e4).default(0),
  /** Resolution scale of the three localized bloom nodes (with the `bloom` feature); the seed's BloomNode default is 0.5. */
  bloomResolutionScale: real(0.125, 1).default(0.5),
  /** `last-finite` (the seed) or `normalize-zero`, the known mistake that normalises a zero optical-axis vector. */
  axisDirection: z.enum(['last-finite', 'normalize-zero']).default('last-finite'),
  /** `field-angle` (the seed's 3D field cosine) or `screen-radius`, the known mistake that deforms from screen radius. */
  deformation: z.enum(['field-angle', 'screen-radius']).default('field-angle'),
  /** `facing-and-frame` (the seed) or `frame-only`, the known mistake without the 0.015-0.12 facing fade. */
  visibility: z.enum(['facing-and-frame', 'frame-only']).default('facing-and-frame'),
  /** `finite` (the seed's 12 pupil centres) or `extended`, the known mistake that adds centres beyond the family (a sprite chain). */
  ghostFamily: z.enum(['finite', 'extended']).default('finite'),
  /** `per-ghost` (the seed: 0.00042 plate offset, dispersion per ghost) or `scene`, the known mistake of a global chromatic aberration. */
  chromaticAberration: z.enum(['per-ghost', 'scene']).default('per-ghost'),
});
