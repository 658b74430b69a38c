/**
 * The glow three r185's BloomNode adds for a given input frame, recomputed on the CPU from the same
 * steps (examples/jsm/tsl/display/BloomNode.js): luminosity high pass at resolutionScale, five mips
 * each blurred by a separable Gaussian (kernel radius 6, 10, 14, 18, 22 texels, sigma = radius / 3,
 * coefficients 0.39894 exp(-i^2 / 2 sigma^2) / sigma, unnormalized as there), composited with
 * mix(factor, 1.2 - factor, radius) for factors 1, 0.8, 0.6, 0.4, 0.2 times strength, and sampled back
 * at the frame's size. Every texture read is a bilinear, clamp-to-edge sample at the pass's uv, as the
 * GPU does; only the half-float storage of the intermediate targets is left out.
 */

import { smoothstep } from '../shared/shader-math.js';
export interface BloomSettings {
  strength: number;
  radius: number;
  threshold: number;
  /** Width of the high pass's smoothstep above the threshold (BloomNode's smoothWidth). */
  smoothWidth: number;
  /** Size of the bright target relative to the frame (BloomNode's resolutionScale). */
  resolutionScale: number;
}

/** An RGB image, row 0 at the top, 3 floats per pixel. */
export interface Rgb {
  width: number;
  height: number;
  data: Float32Array;
}

const KERNEL_RADII = [6, 10, 14, 18, 22];
const BLOOM_FACTORS = [1, 0.8, 0.6, 0.4, 0.2];

export function gaussianCoefficients(kernelRadius: number): number[] {
  const sigma = kernelRadius / 3;
  return Array.from({ length: kernelRadius }, (_, i) => (0.39894 * Math.exp((-0.5 * i * i) / (sigma * sigma))) / sigma);
}

/** Bilinear sample at (u, v) in [0, 1] (v down the rows) with clamp-to-edge addressing. */
function sample(img: Rgb, u: number, v: number, out: number[]): void {
  const x = u * img.width - 0.5;
  const y = v * img.height - 0.5;
  const x0 = Math.floor(x);
  const y0 = Math.floor(y);
  const fx = x - x0;
  const fy = y - y0;
  const cx = (i: number) => Math.min(Math.max(i, 0), img.width - 1);
  const cy = (i: number) => Math.min(Math.max(i, 0), img.height - 1);
  const taps: [number, number, number][] = [
    [cx(x0), cy(y0), (1 - fx) * (1 - fy)],
    [cx(x0 + 1), cy(y0), fx * (1 - fy)],
    [cx(x0), cy(y0 + 1), (1 - fx) * fy],
    [cx(x0 + 1), cy(y0 + 1), fx * fy],
  ];
  out[0] = out[1] = out[2] = 0;
  for (const [tx, ty, w] of taps) {
    const o = (ty * img.width + tx) * 3;
    for (let c = 0; c < 3; c++) out[c]! += w * img.data[o + c]!;
  }
}

/** A `width` x `height` pass whose every pixel is `shade(u, v, out)` at its centre. */
function pass(width: number, height: number, shade: (u: number, v: number, out: number[]) => void): Rgb {
  const data = new Float32Array(width * height * 3);
  const px = [0, 0, 0];
  for (let y = 0; y < height; y++)
    for (let x = 0; x < width; x++) {
      shade((x + 0.5) / width, (y + 0.5) / height, px);
      data.set(px, (y * width + x) * 3);
    }
  return { width, height, data };
}

function blur(input: Rgb, width: number, height: number, kernelRadius: number, dx: number, dy: number): Rgb {
  const w = gaussianCoefficients(kernelRadius);
  const a = [0, 0, 0];
  const b = [0, 0, 0];
  return pass(width, height, (u, v, out) => {
    sample(input, u, v, a);
    for (let c = 0; c < 3; c++) out[c] = a[c]! * w[0]!;
    for (let i = 1; i < kernelRadius; i++) {
      sample(input, u + (dx * i) / width, v + (dy * i) / height, a);
      sample(input, u - (dx * i) / width, v - (dy * i) / height, b);
      for (let c = 0; c < 3; c++) out[c]! += (a[c]! + b[c]!) * w[i]!;
    }
  });
}

/** The BloomNode's output for `input`, at the input's size. */
export function bloomNodeReference(input: Rgb, s: BloomSettings): Rgb {
  let w = Math.floor(input.width * s.resolutionScale);
  let h = Math.floor(input.height * s.resolutionScale);
  const px = [0, 0, 0];
  const bright = pass(w, h, (u, v, out) => {
    sample(input, u, v, px);
    // Rec. 709 luminance, three's luminance() in the linear sRGB working space.
    const k = smoothstep(s.threshold, s.threshold + s.smoothWidth, 0.2126 * px[0]! + 0.7152 * px[1]! + 0.0722 * px[2]!);
    for (let c = 0; c < 3; c++) out[c] = px[c]! * k;
  });
  const mips: Rgb[] = [];
  let source = bright;
  for (const radius of KERNEL_RADII) {
    const horizontal = blur(source, w, h, radius, 1, 0);
    source = blur(horizontal, w, h, radius, 0, 1);
    mips.push(source);
    w = Math.floor(w / 2);
    h = Math.floor(h / 2);
  }
  const weights = BLOOM_FACTORS.map((f) => s.strength * (f + (1.2 - 2 * f) * s.radius));
  const composite = pass(mips[0]!.width, mips[0]!.height, (u, v, out) => {
    out[0] = out[1] = out[2] = 0;
    mips.forEach((m, i) => {
      sample(m, u, v, px);
      for (let c = 0; c < 3; c++) out[c]! += weights[i]! * px[c]!;
    });
  });
  return pass(input.width, input.height, (u, v, out) => sample(composite, u, v, out));
}
