import { channelPlane, maskWhere, meanAbsDifference } from '../../server/image/ao-measures.js';
import type { DecodedTarget } from '../shared/decoded-target.js';
import { type MetricInputs, type MetricSet, primaryFacts } from '../shared/metric-set.js';
import { GTAO_FACTS } from './facts.js';
import { AO_VIEW } from './probe-views.js';

/** The extreme that rebases the origin of the primary graph. */
const REBASED = 'x-rebased';

/** Mean |V_a - V_b| over every pixel of two visibility readbacks of one size. */
function visibilityDifference(a: DecodedTarget, b: DecodedTarget): number {
  if (a.width !== b.width || a.height !== b.height) return NaN;
  const pa = channelPlane(a, 0);
  return meanAbsDifference(
    pa,
    channelPlane(b, 0),
    maskWhere(pa, () => true),
  );
}

/**
 * Physics scale: the radius and thickness the GTAONode was built with against the seed's
 * radiusRender = radiusMeters * sRender (sRender read from the presented scene's world matrix), the
 * same visibility at two world scales (the comparison's arms), and after an origin rebase (the
 * `rebased` extreme).
 */
export function gtaoPhysicsMetrics(inputs: MetricInputs, out: MetricSet): void {
  const graph = inputs.manifest.graph;
  if (graph.kind !== 'gtao') return;
  const facts = primaryFacts(inputs);
  const s = facts[GTAO_FACTS.renderUnitsPerMeter];
  for (const [name, meters] of [
    ['radius', graph.radius],
    ['thickness', graph.thickness],
  ] as const) {
    const built = facts[`built.gtao-${name}`];
    if (built === undefined || s === undefined) continue;
    out.put(
      `ao.${name}-render-ratio`,
      built / (meters * s),
      'ratio',
      'Measured',
      `GTAONode ${name} uniform as built ${built} / (${name}Meters ${meters} * sRender ${s}, render units per metre from the presented scene's world matrix), arm ${inputs.primary}`,
    );
  }

  const vis = (arm: string) => inputs.targets.get(`${arm}.${AO_VIEW.visibility}`);
  const c = inputs.manifest.comparison;
  const armScale = (name: string) => inputs.build.arms.find((a) => a.name === name)?.facts[GTAO_FACTS.renderUnitsPerMeter];
  if (c && armScale(c.baseline.name) !== undefined && armScale(c.baseline.name) !== armScale(c.candidate.name)) {
    const a = vis(c.baseline.name);
    const b = vis(c.candidate.name);
    if (!a || !b)
      out.missing('ao.scale-visibility-difference', `readback ${a ? c.candidate.name : c.baseline.name}.${AO_VIEW.visibility} missing`);
    else
      out.put(
        'ao.scale-visibility-difference',
        visibilityDifference(a, b),
        'visibility',
        'Measured',
        `mean |V(${c.candidate.name}, sRender ${armScale(c.candidate.name)}) - V(${c.baseline.name}, sRender ${armScale(c.baseline.name)})| over all ${a.width * a.height} pixels, the same metre-authored scene and camera path, ${inputs.adapter}`,
      );
  }

  if (inputs.build.arms.some((a) => a.name === REBASED)) {
    const a = vis(inputs.primary);
    const b = vis(REBASED);
    if (!a || !b) out.missing('ao.rebase-visibility-difference', `readback ${a ? REBASED : inputs.primary}.${AO_VIEW.visibility} missing`);
    else
      out.put(
        'ao.rebase-visibility-difference',
        visibilityDifference(a, b),
        'visibility',
        'Measured',
        `mean |V(${REBASED}, origin moved by ${inputs.manifest.extremes?.find((e) => e.id === 'rebased')?.params.originOffset} render units) - V(${inputs.primary})| over all ${a.width * a.height} pixels, same uniform scale, ${inputs.adapter}`,
      );
  }
}
