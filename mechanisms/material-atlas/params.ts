import { z } from 'zod';
import { int } from '../../schemas/param-ranges.js';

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
