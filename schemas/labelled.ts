import { z } from 'zod';

/** The four provenance labels every number in a bundle carries (schema v2). */
export const NumberLabel = z.enum(['Authored', 'Derived', 'Measured', 'Gated']);
export type NumberLabel = z.infer<typeof NumberLabel>;

/** A number that is a claim: what it is, in which unit, where it came from. */
export const LabelledNumber = z.strictObject({
  value: z.number().refine(Number.isFinite, 'must be a finite number'),
  unit: z.string().min(1),
  label: NumberLabel,
  source: z.string().min(1),
});
export type LabelledNumber = z.infer<typeof LabelledNumber>;

export const Slug = z.string().regex(/^[a-z0-9][a-z0-9-]*$/, 'lower-case letters, digits and dashes, starting with a letter or digit');
export const Sha256 = z.string().regex(/^sha256:[a-f0-9]{64}$/, 'sha256:<64 hex digits>');

export const ClaimName = z.enum([
  'visualCorrectness',
  'mechanismCorrectness',
  'performanceCompliance',
  'gpuAttribution',
  'lifecycleStability',
  'visualError',
]);
export type ClaimName = z.infer<typeof ClaimName>;

export const Verdict = z.enum(['PASS', 'FAIL', 'INSUFFICIENT_EVIDENCE', 'NOT_CLAIMED']);
export type Verdict = z.infer<typeof Verdict>;

/** Build a labelled number; the one place that spells the object out. */
export function labelled(value: number, unit: string, label: NumberLabel, source: string): LabelledNumber {
  return { value, unit, label, source };
}
