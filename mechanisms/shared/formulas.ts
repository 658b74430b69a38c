/**
 * Derived quantities from the graphics contracts (three.js GTAONode, Fresnel, texture memory),
 * so evidence can state expected values next to measured ones.
 */

function assertSamples(samples: number): void {
  if (!Number.isInteger(samples) || samples < 1) throw new RangeError(`GTAO samples must be an integer >= 1, got ${samples}`);
}

function assertSize(name: string, v: number): void {
  if (!Number.isInteger(v) || v < 1) throw new RangeError(`${name} must be a positive integer, got ${v}`);
}

/** GTAO slice directions: D = samples < 30 ? 3 : 5. */
export function gtaoDirections(samples: number): number {
  assertSamples(samples);
  return samples < 30 ? 3 : 5;
}

/** GTAO steps per direction: S = floor((samples + D - 1) / D), i.e. ceil(samples / D). */
export function gtaoSteps(samples: number): number {
  const d = gtaoDirections(samples);
  return Math.floor((samples + d - 1) / d);
}

/** GTAO depth taps per pixel: 2 * D * S (each step samples both sides of the slice). */
export function gtaoTapsPerPixel(samples: number): number {
  return 2 * gtaoDirections(samples) * gtaoSteps(samples);
}

/** Normal-incidence Fresnel reflectance: F0 = ((n2 - n1) / (n2 + n1))^2. */
export function fresnelF0(n2: number, n1 = 1): number {
  if (!(n1 > 0 && n2 > 0 && Number.isFinite(n1) && Number.isFinite(n2))) {
    throw new RangeError(`refractive indices must be positive and finite, got n1=${n1}, n2=${n2}`);
  }
  return ((n2 - n1) / (n2 + n1)) ** 2;
}

const CHANNELS: Record<string, number> = { RGBAFormat: 4, RGFormat: 2, RedFormat: 1 };
const TYPE_BYTES: Record<string, number> = { HalfFloatType: 2, FloatType: 4, UnsignedByteType: 1, UnsignedIntType: 4 };
// three's WebGPU backend maps these to depth32float and depth24plus; we count depth24plus as 4 bytes.
const DEPTH_BYTES: Record<string, number> = { FloatType: 4, UnsignedIntType: 4 };

/** Bytes per texel = channels(format) * bytes(type); DepthFormat with FloatType or UnsignedIntType = 4. */
export function bytesPerTexel(format: string, type: string): number {
  const channels = CHANNELS[format];
  const size = TYPE_BYTES[type];
  const bytes = format === 'DepthFormat' ? DEPTH_BYTES[type] : channels !== undefined && size !== undefined ? channels * size : undefined;
  if (bytes === undefined) throw new RangeError(`unknown texture format/type: ${format} + ${type}`);
  return bytes;
}

/** Texture bytes = width * height * depth * bytesPerTexel(format, type). */
export function textureBytes(width: number, height: number, format: string, type: string, depth = 1): number {
  assertSize('width', width);
  assertSize('height', height);
  assertSize('depth', depth);
  return width * height * depth * bytesPerTexel(format, type);
}

/** GTAO AO target bytes = round(scale * width) * round(scale * height) * 1 (R8; three rounds each side). */
export function gtaoTargetBytes(scale: number, width: number, height: number): number {
  if (!(scale > 0 && Number.isFinite(scale))) throw new RangeError(`resolution scale must be positive, got ${scale}`);
  assertSize('width', width);
  assertSize('height', height);
  return Math.round(scale * width) * Math.round(scale * height) * bytesPerTexel('RedFormat', 'UnsignedByteType');
}

/** Extra bytes for one RGBA16F MRT attachment = 8 * width * height. */
export function extraHalfFloatMrtBytes(width: number, height: number): number {
  assertSize('width', width);
  assertSize('height', height);
  return width * height * bytesPerTexel('RGBAFormat', 'HalfFloatType');
}
