import { gtaoViewsSharedWith } from '../../mechanisms/gtao/shared-views.js';
import type { MechanismKind } from '../../mechanisms/registry.js';
import { type ArmPlan, extremeArmName, type PlannedArm, primaryArmName, type TimingPair, variantName } from '../../schemas/arm-plan.js';
import { type Arm, applyOverrides, devicePixelSize, Graph, sweepGrid, type WorkloadManifest } from '../../schemas/manifest.js';
import { armsReadByName } from '../metrics/generic-metrics.js';

/** The manifest graph with an arm's own parameter overrides. */
const armGraph = (graph: Graph, a: Arm): Graph => (a.params ? Graph.parse(applyOverrides(graph, a.features, a.params).graph) : graph);

/**
 * Plan every arm a manifest needs. Timed arms: the comparison pair (or the single main arm) and,
 * for a sweep, its shared baseline plus each variant. Untimed arms: the sweep's supersampled
 * reference and each declared extreme, rendered once for their readbacks. A sweep's arms read back
 * only the view its error compares.
 */
export function planArms(m: WorkloadManifest): ArmPlan {
  const { width, height } = devicePixelSize(m);
  const arms: PlannedArm[] = [];
  const pairs: TimingPair[] = [];
  let single: string | null = null;
  const arm = (
    name: string,
    role: PlannedArm['role'],
    features: PlannedArm['features'],
    graph: Graph,
    timed: boolean,
    w = width,
    h = height,
  ): PlannedArm => ({ name, role, features, graph, seed: m.seed, width: w, height: h, timed });

  if (m.comparison) {
    const c = m.comparison;
    arms.push(
      arm(c.baseline.name, 'baseline', c.baseline.features, armGraph(m.graph, c.baseline), true),
      arm(c.candidate.name, 'candidate', c.candidate.features, armGraph(m.graph, c.candidate), true),
    );
    pairs.push({ metric: c.metric, baseline: c.baseline.name, candidate: c.candidate.name });
    if (c.reference) {
      // Timed against the same baseline; a baseline-role arm, so the page builds it as its features say and no probe views.
      arms.push(arm(c.reference.arm.name, 'baseline', c.reference.arm.features, armGraph(m.graph, c.reference.arm), true));
      pairs.push({ metric: c.reference.metric, baseline: c.baseline.name, candidate: c.reference.arm.name });
    }
  } else {
    arms.push(arm('main', 'primary', m.features, m.graph, !m.sweep));
    if (!m.sweep) single = 'main';
  }

  if (m.sweep) {
    const s = m.sweep;
    // A sweep's arms are read on its error view alone (a baseline of other features may not build it:
    // then its final image); an arm a metric names keeps every view.
    const named = armsReadByName(m);
    const scored = (a: PlannedArm): PlannedArm => (named.has(a.name) ? a : { ...a, readViews: [s.error.view] });
    const baseline = `sweep-${s.baseline.name}`;
    arms.push(scored(arm(baseline, 'sweep-baseline', s.baseline.features, armGraph(m.graph, s.baseline), true)));
    sweepGrid(s.parameters).forEach((combo, i) => {
      const v = applyOverrides(m.graph, s.features, combo);
      arms.push(scored(arm(variantName(i), 'variant', v.features, Graph.parse(v.graph), true)));
      pairs.push({ metric: `sweep.${variantName(i)}`, baseline, candidate: variantName(i) });
    });
    const r = applyOverrides(m.graph, s.features, s.reference.params);
    arms.push(
      scored(
        arm(
          'reference',
          'reference',
          r.features,
          Graph.parse(r.graph),
          false,
          width * s.reference.supersample,
          height * s.reference.supersample,
        ),
      ),
    );
  }

  const primary = arms.find((a) => a.name === primaryArmName(m));
  for (const e of m.extremes ?? []) {
    const x = applyOverrides(m.graph, m.features, e.params);
    const size = e.resolution === 'transpose' ? { width: height, height: width } : (e.resolution ?? { width, height });
    const extreme = arm(extremeArmName(e.id), 'extreme', x.features, Graph.parse(x.graph), false, size.width, size.height);
    const views = primary ? viewsSharedWith(extreme, primary) : [];
    arms.push(views.length > 0 ? { ...extreme, viewsFrom: { arm: primary!.name, views } } : extreme);
  }
  return { arms, pairs, single };
}

type GraphOfKind<K extends MechanismKind> = Extract<Graph, { kind: K }>;

/**
 * Views a mechanism knows another arm draws texel for texel (same scene, camera and size): an
 * extreme takes them from the primary arm instead of drawing and reading them back again.
 */
const SHARED_VIEWS: { [K in MechanismKind]?: (graph: GraphOfKind<K>, other: GraphOfKind<K>) => string[] } = {
  gtao: gtaoViewsSharedWith,
};

/** The views `arm` would draw as `other` already does, by its mechanism's rule: same size and features, a graph of the same kind. */
function viewsSharedWith(arm: PlannedArm, other: PlannedArm): string[] {
  const rule = SHARED_VIEWS[arm.graph.kind] as ((a: Graph, b: Graph) => string[]) | undefined;
  const same = arm.width === other.width && arm.height === other.height && sameFeatures(arm.features, other.features);
  return rule && same && other.graph.kind === arm.graph.kind ? rule(arm.graph, other.graph) : [];
}

const sameFeatures = (a: readonly string[], b: readonly string[]) => a.length === b.length && a.every((f) => b.includes(f));
