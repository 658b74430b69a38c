import { z } from 'zod';
import { Slug, Verdict } from './labelled.js';

/** One row of a seed's decision table: its acceptance is the named gates of one shipped workload. */
export const DecisionRow = z.strictObject({
  id: Slug,
  /** The seed's situation and algorithm for this row, shortened. */
  situation: z.string().min(3).max(200),
  workload: Slug,
  /** The row is admissible only when every one of these gates PASSes. */
  gates: z.array(Slug).min(1),
  /** Gates whose PASS measures a consequence of the row that the decision's route cannot accept. */
  disqualifiedBy: z.array(Slug).optional(),
});
export type DecisionRow = z.infer<typeof DecisionRow>;

/** "Use the first row whose gate passes": the rows in the seed's order, for one declared route. */
export const Decision = z.strictObject({
  /** What the route needs, which decides what disqualifies a row. */
  route: z.string().min(3).max(200),
  rows: z.array(DecisionRow).min(2),
});
export type Decision = z.infer<typeof Decision>;

/** One row as this run measured it: the verdict of each gate it names, and the row's verdict. */
export const DecisionRowResult = z.strictObject({
  id: Slug,
  workload: Slug,
  /** The bundle whose gates decided the row; null when the workload was not measured in this run. */
  bundleId: z.string().min(1).nullable(),
  verdict: Verdict.exclude(['NOT_CLAIMED']),
  gates: z.array(z.strictObject({ gate: Slug, role: z.enum(['acceptance', 'disqualifier']), verdict: Verdict })),
  reason: z.string().min(1),
});
export type DecisionRowResult = z.infer<typeof DecisionRowResult>;

/** The computed choice: the first admissible row, or why none could be chosen. */
export const DecisionResult = z.strictObject({
  /** The claim of the skill's ledger that holds the decision table. */
  claim: Slug,
  skill: z.string().min(1),
  verdict: Verdict.exclude(['NOT_CLAIMED']),
  selectedRow: Slug.nullable(),
  reason: z.string().min(1),
  rows: z.array(DecisionRowResult),
});
export type DecisionResult = z.infer<typeof DecisionResult>;
