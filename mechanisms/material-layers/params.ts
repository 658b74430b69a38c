import { z } from 'zod';
import { real } from '../../schemas/param-ranges.js';

/** One response bundle: what a layer's identity answers lighting with (Authored, linear). */
const ResponseBundle = z.strictObject({
  color: z.tuple([real(0, 1), real(0, 1), real(0, 1)]),
  roughness: real(0, 1),
  metalness: z.union([z.literal(0), z.literal(1)]),
});
export type ResponseBundle = z.infer<typeof ResponseBundle>;

/**
 * A plate of a metal substrate with oxide and dirt layers, each its own procedural mask and
 * response bundle (dirt over oxide over substrate), and a clearcoat coating with its own mask.
 */
export const MaterialLayersGraph = z.strictObject({
  kind: z.literal('material-layers'),
  substrate: ResponseBundle,
  oxide: ResponseBundle,
  dirt: ResponseBundle,
  /** The coating's clearcoat where its mask is 1. */
  coatingClearcoat: real(0, 1),
  /**
   * Known mistake `fractional-metalness`: tarnish and dirt as fractional metalness and blended
   * colour on the substrate instead of separate dielectric identities.
   */
  layering: z.enum(['separate-bundles', 'fractional-metalness']).default('separate-bundles'),
});
