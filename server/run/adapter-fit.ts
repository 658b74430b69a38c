import { devicePixelSize, type WorkloadManifest } from '../../schemas/manifest.js';

export interface FieldProblem {
  path: (string | number)[];
  message: string;
}

/**
 * The one check of a manifest's render-target size against an adapter's maxTextureDimension2D.
 * measure.ts runs it after the page reports the adapter; POST /v1/workloads runs it before queueing
 * when an earlier job already told the service that limit, so the manifest is refused with a 400.
 */
export function resolutionProblem(manifest: WorkloadManifest, maxTextureDimension2D: number): FieldProblem | undefined {
  const { width, height } = devicePixelSize(manifest);
  if (width <= maxTextureDimension2D && height <= maxTextureDimension2D) return undefined;
  return { path: ['resolution'], message: `resolution ${width}x${height} exceeds this adapter's maxTextureDimension2D ${maxTextureDimension2D}` };
}
