import type { GateResult } from '../../schemas/bundle-files.js';
import type { ClaimVerdicts } from '../../schemas/evidence-manifest.js';
import type { ClaimName, Verdict } from '../../schemas/labelled.js';

function rollUp(gates: GateResult[]): Verdict {
  if (gates.length === 0) return 'NOT_CLAIMED';
  if (gates.some((g) => g.verdict === 'FAIL')) return 'FAIL';
  if (gates.some((g) => g.verdict === 'INSUFFICIENT_EVIDENCE')) return 'INSUFFICIENT_EVIDENCE';
  return 'PASS';
}

/**
 * Claim verdicts are computed from gates only. A claim no gate feeds is NOT_CLAIMED; performance is
 * NOT_CLAIMED off hardware and PASSes only with gpuAttribution PASS and GPU timestamps.
 */
export function claimVerdicts(
  gates: GateResult[],
  ctx: { adapterClass: 'hardware' | 'software' | 'unknown'; timestampQuerySupported: boolean },
): ClaimVerdicts {
  const of = (claim: ClaimName) => rollUp(gates.filter((g) => g.claim === claim));
  const gpuAttribution = of('gpuAttribution');
  let performanceCompliance = of('performanceCompliance');
  if (ctx.adapterClass !== 'hardware') performanceCompliance = 'NOT_CLAIMED';
  else if (performanceCompliance === 'PASS' && !(gpuAttribution === 'PASS' && ctx.timestampQuerySupported))
    performanceCompliance = 'INSUFFICIENT_EVIDENCE';
  const visualError = of('visualError');
  return {
    visualCorrectness: of('visualCorrectness'),
    mechanismCorrectness: of('mechanismCorrectness'),
    performanceCompliance,
    gpuAttribution,
    lifecycleStability: of('lifecycleStability'),
    ...(visualError !== 'NOT_CLAIMED' ? { visualError } : {}),
  };
}
