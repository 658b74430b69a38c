import { z } from 'zod';
import { Feature, Graph, type WorkloadManifest } from './manifest.js';

/**
 * The arms a run builds, planned in Node from the manifest and sent to the page: every arm is a
 * full graph with its own features and size, so the page builds exactly what the plan lists.
 */
export const ArmRole = z.enum(['primary', 'baseline', 'candidate', 'sweep-baseline', 'variant', 'reference', 'extreme']);
export type ArmRole = z.infer<typeof ArmRole>;

export const PlannedArm = z.strictObject({
  name: z.string().regex(/^[a-z0-9][a-z0-9-]*$/),
  role: ArmRole,
  features: z.array(Feature),
  graph: Graph,
  width: z.number().int().min(1),
  height: z.number().int().min(1),
  /** The manifest's seed, for graphs that draw random numbers (never Math.random). */
  seed: z.number().int().min(0).max(0xffffffff),
  /** Timed arms are sampled; the others render once for their readbacks. */
  timed: z.boolean(),
  /**
   * Views this arm does not draw or read back: `arm` draws them texel for texel (its mechanism
   * says so for the same scene, camera, size and features), and metrics read that arm's.
   */
  viewsFrom: z.strictObject({ arm: z.string(), views: z.array(z.string()).min(1) }).optional(),
  /**
   * The only views this arm draws and reads back, of those it builds (its final image when it builds
   * none of them): a sweep's arms are compared on the sweep's error view alone, unless a metric names
   * the arm's views. Absent: every view.
   */
  readViews: z.array(z.string()).min(1).optional(),
});
export type PlannedArm = z.infer<typeof PlannedArm>;

/** A paired timing comparison: candidate minus baseline, interleaved ABBA. */
export const TimingPair = z.strictObject({ metric: z.string(), baseline: z.string(), candidate: z.string() });
export type TimingPair = z.infer<typeof TimingPair>;

export const ArmPlan = z.strictObject({ arms: z.array(PlannedArm).min(1), pairs: z.array(TimingPair), single: z.string().nullable() });
export type ArmPlan = z.infer<typeof ArmPlan>;

/** The arm the mechanism metrics read: the comparison's candidate, or the manifest graph itself. */
export function primaryArmName(m: WorkloadManifest): string {
  return m.comparison ? m.comparison.candidate.name : 'main';
}

const EXTREME_ARM = 'x-';

/** The arm that renders a declared extreme, and back from that arm's name to the extreme's id. */
export const extremeArmName = (id: string) => `${EXTREME_ARM}${id}`;
export const extremeIdOf = (armName: string) => armName.slice(EXTREME_ARM.length);

/** A stable, readable id for a sweep variant: v01, v02, ... in grid order. */
export const variantName = (i: number) => `v${String(i + 1).padStart(2, '0')}`;
