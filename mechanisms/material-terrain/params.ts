import { z } from 'zod';
import { int, real } from '../../schemas/param-ranges.js';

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
  /** Authored exclusion mask: no reef for plate x (metres from the centre) in [from, to]; held apart from the filtered weights. */
  reefExclusionMeters: z.tuple([real(-1e4, 1e4), real(-1e4, 1e4)]).optional(),
  /** Plate segments per side: the vertex displacement samples the elevation field at these vertices. */
  displacementSegments: int(1, 512).default(64),
  /**
   * The shading normal's gradient: the field's own (`field-gradient`, differentiated at a fixed 0.2 m per
   * fragment), or the known mistake `displaced-geometry`: the gradient of the displaced vertices as
   * rasterized (screen derivatives of the surface), its facets in place of the field's analytic slope.
   */
  normalSource: z.enum(['field-gradient', 'displaced-geometry']).default('field-gradient'),
  /** Cliff rock shades with the displaced geometry's facets (`facets`); `smoothed` is the known mistake of the field gradient smoothing them away. */
  cliffNormals: z.enum(['facets', 'smoothed']).default('facets'),
  /** castShadowPositionNode is the visible displacement (`shared`); `undisplaced` is the known mistake of a flat caster. */
  casterPosition: z.enum(['shared', 'undisplaced']).default('shared'),
});
