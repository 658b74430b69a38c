/**
 * The ambient-contact-shading seed's quality tiers as its Authored starting values, and a check of
 * a built GTAO graph against them. The tier is a claim about the graph; it is never applied to it.
 */

export type AoTier = 'full' | 'balanced' | 'constrained';

export interface TierSpec {
  /** Inclusive resolution-scale range. */
  scale: [number, number];
  /** Inclusive GTAO samples range. */
  samples: [number, number];
  normal: 'mrt' | 'any';
  denoise: 'materialized' | 'any';
  /** `off`: no temporal rotation and no TRAA; `optional`: either, but rotation only with TRAA. */
  temporal: 'off' | 'optional';
  seedText: string;
}

/** Authored starting values, verbatim from the seed's quality-gates table. */
export const AO_TIERS: Record<AoTier, TierSpec> = {
  full: {
    scale: [0.5, 0.5],
    samples: [16, 16],
    normal: 'mrt',
    denoise: 'materialized',
    temporal: 'optional',
    seedText: 'scale 0.5, samples 16, MRT normal, materialized denoise, optional TRAA',
  },
  balanced: {
    scale: [0.5, 0.5],
    samples: [8, 12],
    normal: 'any',
    denoise: 'any',
    temporal: 'off',
    seedText: 'scale 0.5, samples 8-12, MRT normal if shared, no temporal history',
  },
  constrained: {
    scale: [0.25, 0.33],
    samples: [8, 8],
    normal: 'any',
    denoise: 'any',
    temporal: 'optional',
    seedText: 'scale 0.25-0.33, samples 8, depth-reconstructed normal only if it beats the MRT attachment',
  },
};

/** What the page read from the graph it built. */
export interface BuiltAoGraph {
  samples: number;
  resolutionScale: number;
  normalFromMrt: boolean;
  /** DenoiseNode instances, and those not materialised behind an RTTNode. */
  denoiseNodes: number;
  inlineDenoiseNodes: number;
  temporalFiltering: boolean;
  traaNodes: number;
}

const within = (v: number, [lo, hi]: [number, number]) => v >= lo - 1e-9 && v <= hi + 1e-9;

/** Every authored constraint of the tier the built graph breaks, in words (empty = conforms). */
export function tierViolations(tier: AoTier, built: BuiltAoGraph): string[] {
  const spec = AO_TIERS[tier];
  const out: string[] = [];
  if (!within(built.resolutionScale, spec.scale)) out.push(`resolution scale ${built.resolutionScale} outside [${spec.scale.join(', ')}]`);
  if (!within(built.samples, spec.samples)) out.push(`samples ${built.samples} outside [${spec.samples.join(', ')}]`);
  if (spec.normal === 'mrt' && !built.normalFromMrt) out.push('normals reconstructed from depth, the tier uses the MRT normal');
  if (spec.denoise === 'materialized' && (built.denoiseNodes === 0 || built.inlineDenoiseNodes > 0)) {
    out.push(
      built.denoiseNodes === 0
        ? 'no reconstruction, the tier materialises denoise'
        : `${built.inlineDenoiseNodes} inline DenoiseNode(s), the tier materialises denoise with rtt()`,
    );
  }
  if (spec.temporal === 'off' && (built.temporalFiltering || built.traaNodes > 0))
    out.push('temporal rotation or TRAA present, the tier keeps no temporal history');
  if (built.temporalFiltering && built.traaNodes === 0) out.push('temporal rotation without a TRAA resolve');
  return out;
}
