import { fresnelF0 } from '../derived/formulas.js';
import { regionMean } from '../image/readback.js';
import { primaryFacts, primaryView, type MetricInputs, type MetricSet } from './metric-set.js';

/** The centre quarter of a target: away from plate edges, at normal incidence. */
function centre(width: number, height: number) {
  return { x: Math.floor(width / 4), y: Math.floor(height / 4), w: Math.max(1, Math.floor(width / 2)), h: Math.max(1, Math.floor(height / 2)) };
}

function centreLuma(inputs: MetricInputs, name: string): number | undefined {
  const t = primaryView(inputs, name);
  if (!t) return undefined;
  const rect = centre(t.width, t.height);
  const [r, g, b] = [0, 1, 2].map((c) => regionMean(t.data, t.width, t.channels, rect, c).mean);
  return 0.2126 * r! + 0.7152 * g! + 0.0722 * b!;
}

export function materialPlateMetrics(inputs: MetricInputs, out: MetricSet): void {
  const ior = primaryFacts(inputs)['built.dielectric-probe-ior'];
  if (ior === undefined) out.missing('derived.dielectric-f0', 'the page did not report the built probe ior');
  else out.put('derived.dielectric-f0', fresnelF0(ior), 'reflectance', 'Derived', `((n2 - 1)/(n2 + 1))^2 with the built material's ior ${ior}`);

  const d = centreLuma(inputs, 'f0-dielectric');
  const black = centreLuma(inputs, 'f0-conductor-black');
  const white = centreLuma(inputs, 'f0-conductor-white');
  if (d === undefined || black === undefined || white === undefined) out.missing('materials.measured-f0', 'probe readbacks missing');
  else if (white - black <= 1e-6) out.missing('materials.measured-f0', `white and black conductor probes do not differ (${white} vs ${black}): no reflection to measure`);
  else {
    out.put('materials.measured-f0', (d - black) / (white - black), 'reflectance', 'Measured', `(L_dielectric - L_black) / (L_white - L_black), centre-quarter luminance of mirror plates at normal incidence under uniform radiance, ${inputs.adapter}`);
  }

  const m = primaryView(inputs, 'metalness');
  if (!m) {
    for (const k of ['materials.metalness-interior-mixture-fraction', 'materials.metalness-boundary-fraction']) out.missing(k, 'metalness channel readback missing');
    return;
  }
  const { interior, boundary, covered } = classifyMetalness(m.data, m.width, m.height, m.channels);
  const src = `metalness channel readback, pixels farther than 1e-3 from 0 and 1, ${inputs.adapter}`;
  out.put('materials.metalness-interior-mixture-fraction', covered ? interior / covered : NaN, 'fraction of covered pixels', 'Measured', `${src}, not on a filtered identity boundary`);
  out.put('materials.metalness-boundary-fraction', covered ? boundary / covered : NaN, 'fraction of covered pixels', 'Measured', `${src}, on a filtered identity boundary (3x3 range >= 0.25)`);
}

/**
 * A fractional metalness pixel is a filtered boundary when its 3x3 neighbourhood spans the
 * transition; a broad mixture (e.g. 0.78 everywhere) has flat neighbours and counts as interior.
 */
export function classifyMetalness(data: Float32Array, width: number, height: number, channels: number) {
  const at = (x: number, y: number) => data[(y * width + x) * channels]!;
  let interior = 0;
  let boundary = 0;
  let covered = 0;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const v = at(x, y);
      if (!Number.isFinite(v)) continue;
      covered++;
      // Half-float resolution near 1 is 2^-11; anything further from an endpoint is a mixture.
      if (Math.min(Math.abs(v), Math.abs(1 - v)) <= 1e-3) continue;
      let lo = v;
      let hi = v;
      for (let dy = -1; dy <= 1; dy++) {
        for (let dx = -1; dx <= 1; dx++) {
          const nx = x + dx;
          const ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          const n = at(nx, ny);
          if (Number.isFinite(n)) {
            lo = Math.min(lo, n);
            hi = Math.max(hi, n);
          }
        }
      }
      if (hi - lo >= 0.25) boundary++;
      else interior++;
    }
  }
  return { interior, boundary, covered };
}
