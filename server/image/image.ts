/**
 * The in-memory image shared by the error metrics and FLIP.
 */

/** Row 0 is the top row; values are linear light, channels interleaved (RGBA readbacks have 4). */
export interface FloatImage {
  width: number;
  height: number;
  channels: number;
  data: Float32Array;
}

/** Throw a RangeError unless the dimensions are positive integers and data holds exactly width*height*channels values. */
export function assertImage(img: FloatImage, name = 'image'): void {
  const { width, height, channels } = img;
  for (const [k, v] of [
    ['width', width],
    ['height', height],
    ['channels', channels],
  ] as const) {
    if (!Number.isInteger(v) || v < 1) throw new RangeError(`${name}.${k} must be a positive integer, got ${v}`);
  }
  const expected = width * height * channels;
  if (img.data.length !== expected) {
    throw new RangeError(`${name} is ${width}x${height}x${channels} and needs ${expected} values, got ${img.data.length}`);
  }
}

/** Throw a RangeError unless both images are valid and agree in width, height and channel count. */
export function assertSameShape(a: FloatImage, b: FloatImage): void {
  assertImage(a, 'a');
  assertImage(b, 'b');
  if (a.width !== b.width || a.height !== b.height || a.channels !== b.channels) {
    throw new RangeError(`images differ in shape: ${a.width}x${a.height}x${a.channels} vs ${b.width}x${b.height}x${b.channels}`);
  }
}
