import { z } from 'zod';
import { int, real } from '../../schemas/param-ranges.js';

export const MaterialIdentity = z.enum(['antique-gold', 'walnut', 'ebony', 'lava']);

/** Extra parameters of `material-plate` (spread into its schema); all have defaults. */
export const MATERIAL_PLATE_OPTIONS = {
  /** Height bands of the filtered microstructure (Full 4, Budgeted 2, Minimum 1: Authored tiers). */
  detailBands: int(1, 4).default(2),
  /** Fade structural and height bands to their mean before they pass Nyquist of their projected footprint. */
  bandLimit: z.boolean().default(true),
  /**
   * `material`: move the slope variance removed by band-limiting into alpha (the seed). `none`: no AA.
   * `geometric-again`: the known mistake that also adds r185's geometric-normal roughness term,
   * which getRoughness() already adds. `band-and-box`: the known mistake that also adds the box
   * statistic (|dNdx|^2 + |dNdy|^2) / 12 of the derivative normal for the same unresolved energy.
   */
  specularAA: z.enum(['material', 'none', 'geometric-again', 'band-and-box']).default('material'),
  /**
   * The footprint normal statistic: the mean m of four unit full-detail normals over the pixel's
   * footprint (the box a mip level averages) and var = max(1 - dot(m, m), 0) (`mean-length`, the
   * seed). `normalized-mean`: the known mistake of normalizing m first, discarding its length.
   */
  normalStatistic: z.enum(['mean-length', 'normalized-mean']).default('mean-length'),
  /**
   * Store the full-detail normal (unnormalized, xyz) in a half-float texture with a mip chain and read
   * the seed's footprint statistic var = max(1 - dot(m, m), 0) from the mean m of a coarser level.
   */
  normalMips: z.boolean().default(false),
  /** Authored calibration from removed slope variance to GGX alpha (seed: no universal multiplier). */
  aaCalibration: real(0, 8).default(1),
  /** Metalness of exposed gold. 1 is the seed's endpoint; anything else (e.g. 0.78) is the known fractional-metalness mistake. */
  goldMetalness: real(0, 1).default(1),
  /** `multiplied`: the known mistake of multiplying a second Fresnel lobe (1 + F_schlick) into colorNode. */
  colorFresnel: z.enum(['none', 'multiplied']).default('none'),
  /** Replace every identity's roughness (extremes 0 and 1). */
  roughnessOverride: real(0, 1).optional(),
  /** Peak lava emission in scene-linear HDR units at the hot end of its blackbody ramp (Authored). */
  lavaEmission: real(0, 1000).default(8),
  /**
   * Projected environmental occlusion of crust cavities: `ambient` feeds the aoNode (ambient response
   * only); `emission-too` is the known mistake that also darkens the emission.
   */
  environmentOcclusion: z.enum(['none', 'ambient', 'emission-too']).default('none'),
  /** Where lava emission goes: the emissive slot, or `colour`, the known mistake of emission owning lighting and bloom through the colour slot. */
  emissionSlot: z.enum(['emissive', 'colour']).default('emissive'),
  /** Plate tilt away from the camera; N.V = cos(angle) (grazing extremes). */
  viewAngleDeg: real(0, 89).default(0),
  /** Stylized palette policy: `palette` quantizes base colour to `paletteLevels` per channel, on top of the identity, touching no other slot. */
  stylize: z.enum(['none', 'palette']).default('none'),
  paletteLevels: int(2, 16).default(4),
};

export const MaterialPlateGraph = z.strictObject({
  kind: z.literal('material-plate'),
  identities: z.array(MaterialIdentity).min(1).max(2),
  projection: z.enum(['uv', 'object', 'world']),
  metersPerWorldUnit: real(1e-3, 1e3),
  textureScaleMeters: real(1e-3, 100),
  heightScaleMeters: real(0, 0.1),
  f0ProbeIor: real(1, 3),
  ...MATERIAL_PLATE_OPTIONS,
});
