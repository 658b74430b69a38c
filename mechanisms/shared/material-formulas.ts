/**
 * Derived quantities of the procedural-materials contract: Schlick Fresnel, the sRGB transfer
 * functions, how many output transforms explain an observed value, colour-attachment bytes per
 * sample (WebGPU's render-target byte cost and alignment), water-column depth, half-float spacing.
 */

/** Schlick: F(cos) = F0 + (F90 - F0) (1 - cos)^5. */
export function schlick(f0: number, cosTheta: number, f90 = 1): number {
  if (!(cosTheta >= 0 && cosTheta <= 1)) throw new RangeError(`cos(theta) must lie in [0, 1], got ${cosTheta}`);
  return f0 + (f90 - f0) * (1 - cosTheta) ** 5;
}

/** IEC 61966-2-1 sRGB encoding (linear -> display), extended as identity-shaped above 1 by the same power law. */
export function srgbEncode(x: number): number {
  if (!Number.isFinite(x)) throw new RangeError(`value must be finite, got ${x}`);
  if (x <= 0.0031308) return 12.92 * x;
  return 1.055 * x ** (1 / 2.4) - 0.055;
}

/** IEC 61966-2-1 sRGB decoding (display -> linear). */
export function srgbDecode(x: number): number {
  if (!Number.isFinite(x)) throw new RangeError(`value must be finite, got ${x}`);
  if (x <= 0.04045) return x / 12.92;
  return ((x + 0.055) / 1.055) ** 2.4;
}

/**
 * The number n in 0..maxN of sRGB encodings that takes `linear` closest to `observed`, with the
 * residual and the margin to the next-best count (a small margin means the value cannot tell).
 */
export function transformCount(linear: number, observed: number, maxN = 3): { n: number; residual: number; margin: number } {
  const errors: number[] = [];
  let v = linear;
  for (let n = 0; n <= maxN; n++) {
    errors.push(Math.abs(v - observed));
    v = srgbEncode(v);
  }
  const order = errors.map((e, n) => ({ e, n })).sort((a, b) => a.e - b.e);
  return { n: order[0]!.n, residual: order[0]!.e, margin: order[1] ? order[1].e - order[0]!.e : Infinity };
}

/** WebGPU render-target pixel byte cost and component alignment per format (spec table). */
const TARGET_FORMATS: Record<string, { format: string; cost: number; alignment: number }> = {
  'RGBAFormat/HalfFloatType': { format: 'rgba16float', cost: 8, alignment: 2 },
  'RGBAFormat/FloatType': { format: 'rgba32float', cost: 16, alignment: 4 },
  'RGBAFormat/UnsignedByteType': { format: 'rgba8unorm', cost: 8, alignment: 1 },
  'RGFormat/HalfFloatType': { format: 'rg16float', cost: 4, alignment: 2 },
  'RGFormat/FloatType': { format: 'rg32float', cost: 8, alignment: 4 },
  'RedFormat/HalfFloatType': { format: 'r16float', cost: 2, alignment: 2 },
  'RedFormat/FloatType': { format: 'r32float', cost: 4, alignment: 4 },
  'RedFormat/UnsignedByteType': { format: 'r8unorm', cost: 1, alignment: 1 },
};

/**
 * Colour-attachment bytes per sample of one pass: attachments in order, each placed at the next
 * multiple of its alignment and adding its byte cost (WebGPU "calculating color attachment bytes
 * per sample"); compared against maxColorAttachmentBytesPerSample (default limit 32).
 */
export function colorAttachmentBytesPerSample(attachments: { format: string; type: string }[]): number {
  let total = 0;
  for (const a of attachments) {
    const f = TARGET_FORMATS[`${a.format}/${a.type}`];
    if (!f) throw new RangeError(`no render-target byte cost known for ${a.format} + ${a.type}`);
    total = Math.ceil(total / f.alignment) * f.alignment + f.cost;
  }
  return total;
}

/** Water-column depth from the field contract: max(waterRest - elevation, 0). */
export function waterColumnDepth(waterRestElevation: number, elevation: number): number {
  if (!Number.isFinite(waterRestElevation) || !Number.isFinite(elevation)) throw new RangeError('elevations must be finite');
  return Math.max(waterRestElevation - elevation, 0);
}

/** Spacing of half-float values at |x| (2^(e - 10) for normal numbers, 2^-24 subnormal). */
export function halfSpacing(x: number): number {
  const a = Math.abs(x);
  if (!Number.isFinite(a)) throw new RangeError(`value must be finite, got ${x}`);
  if (a < 2 ** -14) return 2 ** -24;
  return 2 ** (Math.floor(Math.log2(a)) - 10);
}
