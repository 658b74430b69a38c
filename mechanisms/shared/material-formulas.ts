/**
 * Derived quantities of the procedural-materials contract: Schlick Fresnel, the sRGB transfer
 * functions, how many output transforms explain an observed value, colour-attachment bytes per
 * sample (WebGPU's render-target byte cost and alignment), water-column depth, half-float spacing.
 */

import { smoothstep } from './shader-math.js';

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

/**
 * The filtered microstructure of the identity plates (Authored spectrum): band j has frequency
 * `baseFrequency * 2^j` cycles per texture period and amplitude `heightScale * 0.5^j`; a band fades
 * to its mean between `fadeStart` and `fadeEnd` cycles per pixel (gone at Nyquist); the slope
 * variance moved into alpha is capped at `maxTransferredVariance` (Authored clamp).
 */
export const DETAIL_BANDS = { baseFrequency: 2, fadeStart: 0.25, fadeEnd: 0.5, maxTransferredVariance: 0.18 } as const;

/** Height-band weight of each identity's microstructure (Authored response bundles). */
export const IDENTITY_HEIGHT_WEIGHT = { walnut: 1, ebony: 0.4, 'antique-gold': 0.6, lava: 1.5 } as const;

/** Weight of a band whose projected footprint is `cyclesPerPixel`: 1 well below Nyquist, 0 at it. */
export function bandFadeWeight(cyclesPerPixel: number): number {
  return 1 - smoothstep(DETAIL_BANDS.fadeStart, DETAIL_BANDS.fadeEnd, cyclesPerPixel);
}

/** The bands of a plate: amplitude in metres, frequency in cycles per texture period and per metre. */
export function detailBands(
  count: number,
  heightScaleMeters: number,
  textureScaleMeters: number,
): { amplitudeMeters: number; cyclesPerPeriod: number; cyclesPerMeter: number }[] {
  return Array.from({ length: count }, (_, j) => {
    const cyclesPerPeriod = DETAIL_BANDS.baseFrequency * 2 ** j;
    return { amplitudeMeters: heightScaleMeters * 0.5 ** j, cyclesPerPeriod, cyclesPerMeter: cyclesPerPeriod / textureScaleMeters };
  });
}

/**
 * Slope variance removed by band-limiting a random-phase sinusoid of amplitude A and frequency f
 * faded to weight w: v = (2 pi A f)^2 / 2 * (1 - w^2) (the seed); independent bands add.
 */
export function removedSlopeVariance(amplitudeMeters: number, cyclesPerMeter: number, weight: number): number {
  if (!(weight >= 0 && weight <= 1)) throw new RangeError(`band weight must lie in [0, 1], got ${weight}`);
  const slope = 2 * Math.PI * amplitudeMeters * cyclesPerMeter;
  return ((slope * slope) / 2) * (1 - weight * weight);
}

/**
 * The variance a plate moves into alpha at a pixel whose finest band spans `finestCyclesPerPixel`:
 * every band's footprint scales with its frequency (fwidth of one coordinate), each band's removed
 * variance is summed, scaled by the identity's height weight squared and the calibration, clamped.
 */
export function transferredVariance(
  bands: ReturnType<typeof detailBands>,
  finestCyclesPerPixel: number,
  heightWeight: number,
  calibration: number,
): number {
  const finest = bands[bands.length - 1]!.cyclesPerPeriod;
  const sum = bands.reduce(
    (s, b) =>
      s + removedSlopeVariance(b.amplitudeMeters, b.cyclesPerMeter, bandFadeWeight((finestCyclesPerPixel * b.cyclesPerPeriod) / finest)),
    0,
  );
  return Math.min(sum * heightWeight * heightWeight * calibration, DETAIL_BANDS.maxTransferredVariance);
}

/** The lava identity's temperature ramp: cool crust to hot melt (Authored), and the wavelengths of its RGB (nm). */
export const LAVA_RAMP = { coolK: 900, hotK: 2200, wavelengthsNm: [610, 550, 465] } as const;
/** Second radiation constant c2 = hc/k in nm K (CODATA 2018: 1.438777e-2 m K). */
export const PLANCK_C2_NM_K = 1.4388e7;

/**
 * Planck spectral radiance at `lambdaNm` relative to 550 nm at `hotK`:
 * B(lambda, T) / B(550, hotK) = (550/lambda)^5 (exp(c2/(550 hotK)) - 1) / (exp(c2/(lambda T)) - 1).
 */
export function planckRelative(lambdaNm: number, temperatureK: number, hotK: number): number {
  if (!(temperatureK > 0 && hotK > 0 && lambdaNm > 0)) throw new RangeError('wavelength and temperatures must be positive');
  return ((550 / lambdaNm) ** 5 * Math.expm1(PLANCK_C2_NM_K / (550 * hotK))) / Math.expm1(PLANCK_C2_NM_K / (lambdaNm * temperatureK));
}

/** Lava emission at molten fraction m: scale * m * Planck RGB at T = mix(coolK, hotK, m). */
export function lavaEmission(molten: number, scale: number): [number, number, number] {
  const t = LAVA_RAMP.coolK + (LAVA_RAMP.hotK - LAVA_RAMP.coolK) * molten;
  return LAVA_RAMP.wavelengthsNm.map((l) => scale * molten * planckRelative(l, t, LAVA_RAMP.hotK)) as [number, number, number];
}

/** A unit tangent-space normal from its x and y (z >= 0: a height field's normal faces out of the surface). */
export function unitNormalFromXY(x: number, y: number): [number, number, number] {
  if (!Number.isFinite(x) || !Number.isFinite(y)) throw new RangeError(`normal components must be finite, got ${x}, ${y}`);
  return [x, y, Math.sqrt(Math.max(1 - x * x - y * y, 0))];
}

/**
 * Unresolved vector variance of unit normals over a footprint (the seed): their unnormalized
 * mean m is what a mip level stores, and var = max(1 - dot(m, m), 0). Normalizing m first makes
 * it 0 whatever the normals, the sharpening the seed names.
 */
export function meanNormalVariance(normals: readonly (readonly [number, number, number])[]): number {
  if (normals.length === 0) throw new RangeError('a footprint needs at least one normal');
  const m = [0, 1, 2].map((c) => normals.reduce((s, n) => s + n[c]!, 0) / normals.length);
  return Math.max(1 - (m[0]! ** 2 + m[1]! ** 2 + m[2]! ** 2), 0);
}
