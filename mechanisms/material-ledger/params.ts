import { z } from 'zod';
import { int, real } from '../../schemas/param-ranges.js';

/** A UV-less body with triplanar colour/data(/normal) textures: the sample and binding ledger. */
export const MaterialLedgerGraph = z.strictObject({
  kind: z.literal('material-ledger'),
  normalTexture: z.boolean(),
  /** Triplanar blend sharpness k in w_i = |n_i|^k / sum |n_j|^k (Authored). */
  sharpness: real(1, 16).default(4),
  textureScaleMeters: real(1e-3, 100),
  metersPerWorldUnit: real(1e-3, 1e3),
  /**
   * An Authored trial ceiling on the material's fragment sample operations (seed: teams may record
   * one in the manifest; it has no portable acceptance status, so its gate speaks for this adapter only).
   */
  sampleCeiling: int(1, 256).optional(),
  /**
   * `array`: the data and normal maps (both NoColorSpace, same coordinates and filter) as two layers
   * of one array texture; the sRGB colour map stays its own binding (an array has one colour space).
   */
  textureLayout: z.enum(['separate', 'array']).default('separate'),
  /**
   * The lanes of the `array` layout: the data and normal maps (the seed: pack lanes only when colour
   * space, coordinates and filter agree), or `with-colour`, the known mistake of packing the sRGB colour
   * map into the same NoColorSpace array as a third layer.
   */
  arrayLanes: z.enum(['data-normal', 'with-colour']).default('data-normal'),
  /**
   * `kept`: the known mistake of a body that has UVs (its seams the reason) textured triplanar anyway,
   * spending three samples per lookup everywhere to hide them.
   */
  uvAttribute: z.enum(['removed', 'kept']).default('removed'),
  /** Known mistake `per-channel`: roughness samples its own unrelated texture instead of the shared data texture. */
  channelTextures: z.enum(['shared', 'per-channel']).default('shared'),
  /**
   * `hex`: every lookup hex-tiled (Mikkelsen 2022, "Practical Real-Time Hex-Tiling", JCGT 11(2)):
   * three filtered samples at randomly offset hexagon-cell coordinates blended by their barycentric
   * weights, each sampled with the derivatives of the untiled coordinates.
   */
  tiling: z.enum(['plain', 'hex']).default('plain'),
  /**
   * Manual anisotropic taps per lookup: samples spread along the footprint's major axis, each with
   * the minor axis's derivatives (1: the hardware trilinear sample alone).
   */
  anisoTaps: int(1, 16).default(1),
  /**
   * A grading step after the scene: `post-pass`, a sibling pass with its own pipeline (a full-view
   * quad sampling the scene colour and a 16-texel grading curve); `in-material`, the known mistake
   * of the curve sampled inside the material, spending from the material pipeline's limits.
   */
  grading: z.enum(['none', 'post-pass', 'in-material']).default('none'),
  /** The body's radius in world units (the plate camera sees [-1, 1]^2): the Derived covered-fragment count reads it. */
  bodyRadius: real(0.1, 0.95).default(0.85),
});
