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
  /** Known mistake `per-channel`: roughness samples its own unrelated texture instead of the shared data texture. */
  channelTextures: z.enum(['shared', 'per-channel']).default('shared'),
});
