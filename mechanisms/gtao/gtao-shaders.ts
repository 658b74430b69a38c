import { extremeArmName } from '../../schemas/arm-plan.js';
import type { MetricInputs, MetricSet } from '../shared/metric-set.js';
import { GTAO_FACTS } from './facts.js';

/** The extreme whose normals come from depth: the same graph with the normal attachment toggled off. */
const RECONSTRUCTED = extremeArmName('reconstructed-normals');

/**
 * Texture reads counted in the generated WGSL of the GTAO and reconstruction (rtt(denoise)) fragment
 * stages, per pixel, with constant loops unrolled (mechanisms/shared/wgsl-executed.ts): the denoise's
 * taps, its depth reads, and the depth loads one normal reconstruction adds, from the primary arm
 * (normal MRT) against the same graph with normals reconstructed from depth.
 */
export function gtaoShaderMetrics(inputs: MetricInputs, out: MetricSet): void {
  const factsOf = (name: string) => inputs.build.arms.find((a) => a.name === name)?.facts ?? {};
  const main = factsOf(inputs.primary);
  const recon = factsOf(RECONSTRUCTED);
  const hasRecon = inputs.build.arms.some((a) => a.name === RECONSTRUCTED);
  const src = (what: string) => `${what}, read from the WGSL three generated on ${inputs.adapter}`;

  const mainDepth = main[GTAO_FACTS.wgslDenoiseDepthReads];
  if (mainDepth !== undefined)
    out.put(
      'wgsl.denoise-depth-reads-per-pixel',
      mainDepth,
      'reads / pixel',
      'Measured',
      src(
        `depth-texture reads per pixel of arm ${inputs.primary}'s reconstruction fragment stage (fragment_RTT), constant loops unrolled, branches counted as taken`,
      ),
    );
  else
    out.missing(
      'wgsl.denoise-depth-reads-per-pixel',
      `arm ${inputs.primary} created no reconstruction fragment stage (fragment_RTT) whose loops the text bounds: it needs the 'denoise' feature`,
    );

  if (!hasRecon) {
    for (const k of ['wgsl.denoise-taps-per-pixel', 'wgsl.denoise-depth-loads-per-normal', 'wgsl.gtao-depth-loads-per-normal'])
      out.missing(k, `declare an extreme 'reconstructed-normals' with {"features.normal-mrt": false}`);
    return;
  }
  // With normals from depth (textureLoad), the visibility texture is the one filtered read the denoise makes.
  const taps = recon[GTAO_FACTS.wgslDenoiseFilteredSamples];
  if (taps !== undefined)
    out.put(
      'wgsl.denoise-taps-per-pixel',
      taps,
      'taps / pixel',
      'Measured',
      src(
        `filtered texture samples per pixel of arm ${RECONSTRUCTED}'s reconstruction fragment stage, where the AO visibility is the only filtered read (depth and noise are textureLoad-ed)`,
      ),
    );
  else out.missing('wgsl.denoise-taps-per-pixel', `arm ${RECONSTRUCTED} created no reconstruction fragment stage`);

  const reconDepth = recon[GTAO_FACTS.wgslDenoiseDepthReads];
  if (taps !== undefined && taps > 0 && reconDepth !== undefined && mainDepth !== undefined) {
    out.put(
      'wgsl.denoise-depth-loads-per-normal',
      (reconDepth - mainDepth) / taps,
      'depth loads / normal',
      'Measured',
      src(
        `(depth reads per pixel with normals from depth ${reconDepth} - with the normal attachment ${mainDepth}) / ${taps} normal evaluations (one per denoise tap), reconstruction stages of arms ${RECONSTRUCTED} and ${inputs.primary}`,
      ),
    );
  } else out.missing('wgsl.denoise-depth-loads-per-normal', 'needs the reconstruction stage of both arms');

  const g0 = main[GTAO_FACTS.wgslGtaoDepthReadSites];
  const g1 = recon[GTAO_FACTS.wgslGtaoDepthReadSites];
  if (g0 !== undefined && g1 !== undefined)
    out.put(
      'wgsl.gtao-depth-loads-per-normal',
      g1 - g0,
      'depth loads / normal',
      'Measured',
      src(
        `depth-texture read call sites of the GTAO fragment stage (fragment_GTAO) with normals from depth (${g1}, arm ${RECONSTRUCTED}) minus with the normal attachment (${g0}, arm ${inputs.primary}); GTAO evaluates one normal per pixel, outside its sample loops`,
      ),
    );
  else out.missing('wgsl.gtao-depth-loads-per-normal', `needs the GTAO fragment stage of arms ${inputs.primary} and ${RECONSTRUCTED}`);
}
