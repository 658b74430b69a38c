import { z } from 'zod';
import { MODULE_LIMITS, WorkloadPath } from '../../schemas/workload-files.js';

/**
 * A graph the user brings: an ES module (TypeScript or JavaScript) beside the manifest, whose default
 * export builds the arm from the same context the shipped builders get. The manifest names its entry
 * and parameters; its files travel in the manifest's `files`.
 */
const ParamValue = z.union([z.number(), z.boolean(), z.string().max(64)]);

export const ModuleGraph = z.strictObject({
  kind: z.literal('module'),
  /** The module's entry, relative to the manifest (e.g. `./my-material.ts`). */
  entry: WorkloadPath.refine((p) => /\.(ts|js|mjs|mts)$/.test(p), 'the entry is a .ts, .mts, .js or .mjs file'),
  /** Handed to the module as `context.params`; arms, sweeps and extremes override them by name. */
  params: z
    .record(z.string().regex(/^[a-zA-Z][a-zA-Z0-9-]*$/), ParamValue)
    .refine((p) => Object.keys(p).length <= MODULE_LIMITS.maxParams, `at most ${MODULE_LIMITS.maxParams} parameters`)
    .default({}),
});
export type ModuleGraph = z.infer<typeof ModuleGraph>;
