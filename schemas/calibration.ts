import { z } from 'zod';
import { AdapterClass, PerformanceEnvelope, StopReason } from './bundle-files.js';
import { LabelledNumber, Sha256, Slug } from './labelled.js';

const L = LabelledNumber;

/** One A/A run of a calibration: a whole evidence bundle of its own under runs/. */
export const CalibrationRun = z.strictObject({
  bundleId: z.string().min(1),
  path: z.string().regex(/^runs\/[A-Za-z0-9][A-Za-z0-9._:-]*$/),
  /** sha256 of the run's evidence-manifest.json, which in turn hashes every file of the run. */
  envelopeSha256: Sha256,
  /** The run's reported interval excluded 0: a false decision, identical arms being equal. */
  decided: z.boolean(),
  stop: StopReason,
  framesPerArm: L,
  estimate: L.optional(),
});
export type CalibrationRun = z.infer<typeof CalibrationRun>;

/**
 * calibration.json: the A/A self-check of one adapter. Identical arms measured `runs` times through
 * the real sampling loop and stop rule: how often they were told apart (should be at most
 * 1 - confidence), the position effect counterbalancing cancels, and the smallest effect each
 * frame count decides with 80% power.
 */
export const CalibrationReport = z.strictObject({
  schemaVersion: z.literal(2),
  bundleId: z.string().min(1),
  kind: z.literal('aa-calibration'),
  workload: Slug,
  adapter: z.string().min(1),
  adapterClass: AdapterClass,
  createdAt: z.iso.datetime({ offset: true }),
  framePolicy: PerformanceEnvelope.shape.framePolicy,
  runs: L,
  falseDecisions: z.strictObject({ count: L, rate: L, nominal: L, interval: z.strictObject({ low: L, high: L, confidence: L }) }),
  positionEffect: z.array(z.strictObject({ position: L, ms: L })),
  minimumDetectableEffect: z.strictObject({
    power: L,
    confidence: L,
    atFrames: z.array(z.strictObject({ framesPerArm: L, ms: L.optional() })).min(1),
  }),
  runBundles: z.array(CalibrationRun).min(1),
});
export type CalibrationReport = z.infer<typeof CalibrationReport>;
