import sharp from 'sharp';
import type { FloatImage } from './image.js';

export const HEATMAP_METHOD =
  'per-pixel error / max finite error over the map, ramp black -> red -> yellow -> white; excluded (non-finite) pixels magenta';

/** One channel 0..t of an error map as a heat-ramp PNG, scaled to its largest finite value (returned). */
export async function heatmapPng(map: FloatImage): Promise<{ png: Buffer; max: number }> {
  let max = 0;
  for (let i = 0; i < map.width * map.height; i++) {
    const v = map.data[i * map.channels]!;
    if (Number.isFinite(v)) max = Math.max(max, v);
  }
  const rgb = Buffer.alloc(map.width * map.height * 3);
  for (let i = 0; i < map.width * map.height; i++) {
    const v = map.data[i * map.channels]!;
    if (!Number.isFinite(v)) {
      rgb.set([255, 0, 255], i * 3);
      continue;
    }
    const t = max > 0 ? v / max : 0;
    rgb.set(
      [
        Math.round(255 * Math.min(1, t * 3)),
        Math.round(255 * Math.min(1, Math.max(0, t * 3 - 1))),
        Math.round(255 * Math.max(0, t * 3 - 2)),
      ],
      i * 3,
    );
  }
  return {
    png: await sharp(rgb, { raw: { width: map.width, height: map.height, channels: 3 } })
      .png({ compressionLevel: 9 })
      .toBuffer(),
    max,
  };
}
