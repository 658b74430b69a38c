import { z } from 'zod';
import { real } from '../../schemas/param-ranges.js';

/**
 * One body lit by a shadow-casting directional light and a uniform environment, over a receiver
 * plane: the stock MeshPhysicalMaterial / MeshStandardMaterial against node materials whose slots
 * carry the same Authored causes, so any difference is lighting the slots did not preserve.
 */
export const MaterialSlotsGraph = z.strictObject({
  kind: z.literal('material-slots'),
  baseColor: z.tuple([real(0, 1), real(0, 1), real(0, 1)]),
  roughness: real(0.05, 1),
  metalness: real(0, 1),
  clearcoat: real(0, 1),
  clearcoatRoughness: real(0, 1),
  sheen: real(0, 1),
  sheenRoughness: real(0, 1),
  anisotropy: real(0, 1),
  /** Radiance of the uniform environment (scene.environmentNode), linear. */
  environment: real(0, 4),
  /**
   * Known mistake `standard`: the node-slot body built on MeshStandardNodeMaterial to set its
   * slots, silently dropping the physical clearcoat, sheen and anisotropy lobes.
   */
  slotMaterial: z.enum(['physical', 'standard']).default('physical'),
});
