import { z } from 'zod';

/**
 * Graph kinds of the procedural-materials skill beyond the identity plate, and the plate's own
 * optional parameters. Every deliberately broken variant is an explicit parameter whose non-default
 * value is documented as a known mistake, so negative tests can build it and see its gate fail.
 */

const int = (min: number, max: number) => z.number().int().min(min).max(max);
const real = (min: number, max: number) => z.number().min(min).max(max);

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

/** Colour management: data and colour textures, output transforms, HDR intermediate precision. */
export const MaterialColorGraph = z.strictObject({
  kind: z.literal('material-color'),
  /** Authored linear radiances of unlit patches; values above 1 are HDR and must survive until output. */
  patches: z.array(real(0, 64)).min(1).max(8),
  /** Byte value of the data texture (NoColorSpace): it must read back as byte/255. */
  dataTextureByte: int(0, 255).default(128),
  /** Byte value of the sRGB-encoded colour texture: it must read back as the sRGB EOTF of byte/255. */
  colorTextureByte: int(0, 255).default(188),
  /** Known mistake `none`: the colour texture sampled as NoColorSpace. */
  colorTextureColorSpace: z.enum(['srgb', 'none']).default('srgb'),
  /** Known mistake `material-and-pipeline`: the material encodes display sRGB and the pipeline encodes again. */
  outputTransform: z.enum(['pipeline', 'material-and-pipeline']).default('pipeline'),
  /** Known mistake `unorm8`: an 8-bit scene-pass target before tone mapping (clips HDR). */
  intermediateType: z.enum(['half-float', 'unorm8']).default('half-float'),
});

/** A UV-less body with triplanar colour/data(/normal) textures: the sample and binding ledger. */
export const MaterialLedgerGraph = z.strictObject({
  kind: z.literal('material-ledger'),
  normalTexture: z.boolean(),
  /** Triplanar blend sharpness k in w_i = |n_i|^k / sum |n_j|^k (Authored). */
  sharpness: real(1, 16).default(4),
  textureScaleMeters: real(1e-3, 100),
  metersPerWorldUnit: real(1e-3, 1e3),
  /** Known mistake `per-channel`: roughness samples its own unrelated texture instead of the shared data texture. */
  channelTextures: z.enum(['shared', 'per-channel']).default('shared'),
});

/** N instances with per-instance dissolve on one instanced material, casting masked shadows. */
export const MaterialInstancesGraph = z.strictObject({
  kind: z.literal('material-instances'),
  instances: int(1, 64),
  /** Base dissolve threshold: 0 keeps every fragment, 1 dissolves every fragment. */
  dissolveThreshold: real(0, 1),
  /** Per-instance offsets spread around the base threshold (instance attribute values). */
  dissolveSpread: real(0, 1).default(0.5),
  /** Known mistake `cloned-material`: one cloned material per instance instead of an instance attribute. */
  perInstanceState: z.enum(['instance-attribute', 'cloned-material']).default('instance-attribute'),
  /** Known mistake `ignores-dissolve`: a maskShadowNode that keeps dissolved fragments in the shadow. */
  shadowMask: z.enum(['shared', 'ignores-dissolve']).default('shared'),
});

/** The coupled terrain/coast identities driven by one versioned field contract. */
export const MaterialTerrainGraph = z.strictObject({
  kind: z.literal('material-terrain'),
  /** Version of the field contract the identities are keyed to (reported in the bundle). */
  fieldVersion: int(1, 1_000_000),
  metersPerWorldUnit: real(1e-3, 1e3),
  /** Plate width in metres. */
  extentMeters: real(1, 1e4),
  waterRestElevationMeters: real(-100, 100),
  /** Elevation above the water line that is wet sand (run-up envelope). */
  wetBandMeters: real(0, 100),
  /** Elevation above the wet band that is dry sand. */
  beachBandMeters: real(0, 100),
  /** Slope (rise over run) above which land is cliff rock. */
  cliffSlope: real(0, 10),
  /** Water-column depth beyond which submerged sand becomes reef. */
  reefDepthMeters: real(0, 100),
  /** Known mistake `material-noise`: wetness and water depth from material-local noise (a second coastline). */
  coastSource: z.enum(['field', 'material-noise']).default('field'),
  /** Known mistake `white-stripe`: foam painted into the shore albedo along the waterline. */
  shoreAlbedo: z.enum(['substrate', 'white-stripe']).default('substrate'),
  /** Known mistake `cyan-emission`: shallow water faked with cyan emission from the seabed. */
  seabed: z.enum(['substrate', 'cyan-emission']).default('substrate'),
  /**
   * Roughness from the identity weights (`identity`), or a known mistake: `scalar` (an afterthought),
   * `own-noise` (its own unrelated noise), `own-thresholds` (weights of its own whose transitions detach).
   */
  roughnessSource: z.enum(['identity', 'scalar', 'own-noise', 'own-thresholds']).default('identity'),
  /** Identity roughness blends as alpha = roughness^2 then sqrt; `linear` is the known mistake of blending roughness scalars. */
  roughnessBlend: z.enum(['alpha', 'linear']).default('alpha'),
});

/** A texture atlas of solid tiles with mip gutters, minified on a plate (one tile per 1/n of it). */
export const MaterialAtlasGraph = z.strictObject({
  kind: z.literal('material-atlas'),
  tilesPerSide: int(2, 3),
  tileTexels: int(4, 256),
  /** Texels of each tile's own colour around it; mip level L needs about 2^L of them. 0 is the known mistake. */
  gutterTexels: int(0, 64),
  /** How often the tile repeats inside its part of the plate: sets the minification, hence the mip level. */
  repeatsPerTile: int(1, 512),
});
