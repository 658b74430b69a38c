import { z } from 'zod';
import { real } from '../../schemas/param-ranges.js';

/** Fresnel, clearcoat, conductor and white-furnace probes under uniform radiance. */
export const MaterialProbeGraph = z.strictObject({
  kind: z.literal('material-probe'),
  /** The dielectric probe (seed: 1.5 -> F0 0.04) ... */
  ior: real(1, 3),
  /** ... and the water probe (seed: 1.333 -> F0 0.0204). */
  waterIor: real(1, 3).default(1.333),
  /** Add a clearcoat probe (r185 fixes the clearcoat lobe at F0 0.04). */
  clearcoat: z.boolean().default(true),
  /** Roughness of the Fresnel, clearcoat and conductor probes. */
  probeRoughness: real(0, 1).default(0),
  /** Roughness of each white-furnace sphere pair (a dielectric and a conductor, albedo 1). */
  furnaceRoughness: z.array(real(0, 1)).min(1).max(4),
  /** Probe plate tilt away from the camera; N.V = cos(angle). */
  viewAngleDeg: real(0, 89).default(0),
  /** View angle of the clearcoat-versus-water grazing comparison. */
  grazingViewDeg: real(0, 89).default(80),
  /** Known mistake when below 1: fractional metalness for the gold conductor bundle. */
  goldMetalness: real(0, 1).default(1),
  /** Known mistake `multiplied`: (1 + F_schlick) multiplied into colorNode. */
  colorFresnel: z.enum(['none', 'multiplied']).default('none'),
});
