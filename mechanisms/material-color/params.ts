import { z } from 'zod';
import { int, real } from '../../schemas/param-ranges.js';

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
