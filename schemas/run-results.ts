import { z } from 'zod';
import { GateResult } from './bundle-files.js';
import { DecisionResult } from './decision.js';
import { ClaimVerdicts } from './evidence-manifest.js';

/** A gate of this run that regressed against the same gate of the baseline bundle. */
export const GateRegression = z.strictObject({ gate: z.string().min(1), reason: z.string().min(1) });

/** How a measured workload compared with its baseline: not compared (no --baseline), none found, or the gates that regressed. */
export const BaselineComparison = z.discriminatedUnion('status', [
  z.strictObject({ status: z.literal('not-compared') }),
  z.strictObject({ status: z.literal('no-baseline') }),
  z.strictObject({ status: z.literal('compared'), baselineBundleId: z.string().min(1), regressions: z.array(GateRegression) }),
]);
export type BaselineComparison = z.infer<typeof BaselineComparison>;

export const WorkloadResult = z.discriminatedUnion('status', [
  z.strictObject({
    status: z.literal('measured'),
    workloadId: z.string().min(1),
    /** The manifest file as given on the command line. */
    file: z.string().min(1),
    bundleId: z.string().min(1),
    /** The bundle folder, relative to results.json. */
    bundlePath: z.string().min(1),
    /** Wall-clock seconds this workload took in this run, browser start included. */
    seconds: z.number().min(0),
    claimVerdicts: ClaimVerdicts,
    /** Every gate as the bundle's gates.json holds it: verdict, labelled value with its CI, threshold. */
    gates: z.array(GateResult).min(1),
    baseline: BaselineComparison,
  }),
  z.strictObject({
    status: z.literal('not-measured'),
    workloadId: z.string().min(1),
    file: z.string().min(1),
    seconds: z.number().min(0),
    reason: z.string().min(1),
  }),
]);
export type WorkloadResult = z.infer<typeof WorkloadResult>;

/** results.json: one `render-evidence run`, every workload with its gates, verdicts, values and CIs. */
export const RunResults = z.strictObject({
  resultsVersion: z.literal(1),
  tool: z.strictObject({ name: z.literal('render-evidence'), version: z.string().min(1) }),
  startedAt: z.iso.datetime(),
  finishedAt: z.iso.datetime(),
  exitCode: z.union([z.literal(0), z.literal(1), z.literal(2), z.literal(3)]),
  strict: z.boolean(),
  /** The --baseline folder or server, when one was given. */
  baseline: z.string().nullable(),
  totals: z.strictObject({
    workloads: z.number().int().min(0),
    measured: z.number().int().min(0),
    notMeasured: z.number().int().min(0),
    gatesPassed: z.number().int().min(0),
    gatesFailed: z.number().int().min(0),
    gatesInsufficient: z.number().int().min(0),
    regressions: z.number().int().min(0),
  }),
  workloads: z.array(WorkloadResult),
  /** Each decision table of the claims ledgers whose rows this run measured: the row chosen and every row's verdicts. */
  decisions: z.array(DecisionResult),
});
export type RunResults = z.infer<typeof RunResults>;
