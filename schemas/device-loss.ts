import { z } from 'zod';
import { TexelType } from './page-protocol.js';

/**
 * What a page records when the device under a built graph is lost, in the words of the
 * ambient-contact-shading seed's FrameExecutionRecord: the frame's overall status, each target's
 * execution status, the dependent actions cancelled, and each leased resource's disposition.
 */
export const FrameExecutionRecord = z.strictObject({
  generation: z.number().int().min(0),
  overallStatus: z.enum(['complete', 'device-lost']),
  targetStatusById: z.record(z.string(), z.enum(['complete', 'device-lost'])),
  cancelledActions: z.array(z.string()),
  leaseDispositionById: z.record(z.string(), z.enum(['live', 'lost-generation'])),
  /** GPUDeviceLostInfo.reason and .message as the device reported them. */
  lostReason: z.string().nullable(),
  lostMessage: z.string(),
});
export type FrameExecutionRecord = z.infer<typeof FrameExecutionRecord>;

/** One view read back by the device-loss probe: its texels as base64 bytes, rows padded to 256 bytes. */
export const ProbeReadback = z.strictObject({
  view: z.string(),
  generation: z.number().int().min(0),
  width: z.number().int().min(1),
  height: z.number().int().min(1),
  texelType: TexelType,
  bytesPerRow: z.number().int().min(1),
  base64: z.string(),
});
export type ProbeReadback = z.infer<typeof ProbeReadback>;

/** The probe: a frame under generation 1, its device destroyed, the record, and a frame under the next generation. */
export const DeviceLossRun = z.strictObject({
  before: z.array(ProbeReadback),
  record: FrameExecutionRecord.nullable(),
  /** Frames read back after the loss; empty when no renderer drew one. */
  after: z.array(ProbeReadback),
  /** Why no frame came after the loss, when none did. */
  afterError: z.string().nullable(),
});
export type DeviceLossRun = z.infer<typeof DeviceLossRun>;
