import { assertImage, type FloatImage } from './image.js';

/**
 * Box-filter a supersampled image down by an integer factor, in linear light: each output pixel
 * is the mean of its k x k block. A block with a non-finite value becomes NaN, so the error
 * metrics exclude and count it instead of averaging it away.
 */
export function boxDownsample(img: FloatImage, k: number): FloatImage {
  assertImage(img);
  if (!Number.isInteger(k) || k < 1) throw new RangeError(`factor must be a positive integer, got ${k}`);
  if (img.width % k !== 0 || img.height % k !== 0) throw new RangeError(`${img.width}x${img.height} is not divisible by ${k}`);
  if (k === 1) return img;
  const width = img.width / k;
  const height = img.height / k;
  const { channels } = img;
  const data = new Float32Array(width * height * channels);
  const inv = 1 / (k * k);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      for (let c = 0; c < channels; c++) {
        let sum = 0;
        for (let dy = 0; dy < k; dy++) {
          const row = ((y * k + dy) * img.width + x * k) * channels + c;
          for (let dx = 0; dx < k; dx++) sum += img.data[row + dx * channels]!;
        }
        data[(y * width + x) * channels + c] = Number.isFinite(sum) ? sum * inv : NaN;
      }
    }
  }
  return { width, height, channels, data };
}
