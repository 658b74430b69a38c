import { z } from 'zod';
import type { ArmPlan } from './arm-plan.js';
import { FrameMode } from './manifest.js';

/** The page protocol speaks the manifest's frame modes. */
export { FrameMode };

/**
 * What the renderer page reports back to the driver. The page is code we run in a browser we do
 * not trust blindly: the driver validates each reply with these schemas before using it.
 */

export const TexelType = z.enum(['float16', 'float32', 'uint8']);
export type TexelType = z.infer<typeof TexelType>;

export const PageRendererInfo = z.strictObject({
  adapter: z.strictObject({
    vendor: z.string(),
    architecture: z.string(),
    device: z.string(),
    description: z.string(),
    isFallbackAdapter: z.boolean(),
  }),
  features: z.array(z.string()),
  limits: z.record(z.string(), z.number()),
  isWebGPUBackend: z.boolean(),
  timestampQuerySupported: z.boolean(),
  reversedDepthBuffer: z.boolean(),
  threeRevision: z.string(),
  userAgent: z.string(),
});
export type PageRendererInfo = z.infer<typeof PageRendererInfo>;

export const PageAttachment = z.strictObject({
  name: z.string(),
  format: z.string(),
  type: z.string(),
  width: z.number().int().min(0),
  height: z.number().int().min(0),
  neededBy: z.array(z.string()),
});
export type PageAttachment = z.infer<typeof PageAttachment>;

export const PageView = z.strictObject({
  name: z.string(),
  role: z.string(),
  width: z.number().int().min(1),
  height: z.number().int().min(1),
  channels: z.number().int().min(1).max(4),
  texelType: TexelType,
});
export type PageView = z.infer<typeof PageView>;

export const PageArm = z.strictObject({
  name: z.string(),
  features: z.array(z.string()),
  passes: z.array(z.strictObject({ name: z.string(), kind: z.string(), attachments: z.array(PageAttachment) })),
  nodeCounts: z.record(z.string(), z.number().int().min(0)),
  /** Values read from the objects actually built (uniforms, material slots), keyed like metrics. */
  facts: z.record(z.string(), z.number()),
  views: z.array(PageView).min(1),
  /** Wall time of this arm's first draw of itself and its views, pipeline compilation included. */
  compileMs: z.number().min(0),
});
export type PageArm = z.infer<typeof PageArm>;

export const PageBuildResult = z.strictObject({
  arms: z.array(PageArm).min(1),
  compileMs: z.number().min(0),
});
export type PageBuildResult = z.infer<typeof PageBuildResult>;

export const PageSample = z.strictObject({
  arm: z.string(),
  /** null when the frame produced no fresh timestamp query: never a repeat of the previous value. */
  gpuMs: z.number().nullable(),
  passes: z.array(z.strictObject({ uid: z.string(), ms: z.number() })),
  /** Page wall time of the draw call itself: encoding and submission. */
  cpuMs: z.number().min(0),
  /** The frame's turn in the block (a query pool rotation before its draw included) until the queue drained (isolated) or the next frame's turn (pipelined; the last: its block's timestamps resolved). */
  wallMs: z.number().min(0),
});
export type PageSample = z.infer<typeof PageSample>;

/** One `frames` call: the frames of a block, in the order asked, and what the block cost the page. */
export const PageFrameBlock = z.strictObject({
  mode: FrameMode,
  samples: z.array(PageSample),
  /** From the first draw to the last timestamp resolved. */
  wallMs: z.number().min(0),
  /** Waits for the GPU inside the block: timestamp resolves (pool rotations included) and the final drain. */
  resolves: z.number().int().min(0),
});
export type PageFrameBlock = z.infer<typeof PageFrameBlock>;

export const PageReadback = z.strictObject({
  /** `<arm>.<view>` */
  name: z.string(),
  /** This readback's id within the job (the reference cache names its file by it). */
  slot: z.string().regex(/^r\d+$/),
  arm: z.string(),
  role: z.string(),
  width: z.number().int().min(1),
  height: z.number().int().min(1),
  channels: z.number().int().min(1).max(4),
  texelType: TexelType,
  /** Row length of the texels sent: tight (the page removes the GPU copy's 256-byte row alignment before it encodes). */
  bytesPerRow: z.number().int().min(1),
  /** The tightly packed texels. */
  byteLength: z.number().int().min(1),
  /** Its share of the call's upload (READBACK_UPLOAD): the packed texels as byte planes with a row delta, deflated (zlib stream). */
  storedByteLength: z.number().int().min(1),
  /** Page wall time of this view's draw and copy to a mapped buffer (its encoding overlaps the next view). */
  ms: z.number().min(0),
});
export type PageReadback = z.infer<typeof PageReadback>;

/**
 * The calls a driver makes into a renderer runtime (the Chromium page, or any other runtime that
 * renders the same graphs), each reply checked against the schemas above.
 */
export interface PageProtocol {
  init(): Promise<PageRendererInfo>;
  build(plan: ArmPlan): Promise<PageBuildResult>;
  /** Render one frame per entry of `order`, in that order, as one block; timings by frame id. */
  frames(order: string[], mode: FrameMode): Promise<PageFrameBlock>;
  /** Render `order` as one block and return the block the previous call rendered (null first; an empty order only returns it). */
  framesAhead(order: string[], mode: FrameMode): Promise<PageFrameBlock | null>;
  /** Read back every arm's views, POSTing the bytes to `<ingestUrl>/<slot>`. */
  readback(ingestUrl: string): Promise<PageReadback[]>;
}
