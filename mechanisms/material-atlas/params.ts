import { z } from 'zod';
import { int } from '../../schemas/param-ranges.js';

/** Device transcode formats of the static data map (the `texture-compression-bc` family). */
export const StaticMapFormat = z.enum(['bc5-rg', 'bc1-rgb']);

/** A texture atlas of solid tiles with mip gutters, minified on a plate (one tile per 1/n of it). */
export const MaterialAtlasGraph = z.strictObject({
  kind: z.literal('material-atlas'),
  tilesPerSide: int(2, 3),
  tileTexels: int(4, 256),
  /** Texels of each tile's own colour around it; mip level L needs about 2^L of them. 0 is the known mistake. */
  gutterTexels: int(0, 64),
  /** How often the tile repeats inside its part of the plate: sets the minification, hence the mip level. */
  repeatsPerTile: int(1, 512),
  /**
   * A static two-channel data map (roughness, height) beside the atlas, stored in a block-compressed
   * device format and sampled next to its uncompressed 8-bit source; `none` builds none. `bc1-rgb` is
   * the known mistake of a cheaper format chosen without per-channel error gates.
   */
  staticMapFormat: z.union([z.literal('none'), StaticMapFormat]).default('none'),
  /** Texels per side of the static map: whole 4 x 4 blocks. */
  staticMapTexels: int(16, 256)
    .refine((n) => n % 4 === 0, 'a multiple of 4: whole 4 x 4 blocks')
    .default(64),
});
