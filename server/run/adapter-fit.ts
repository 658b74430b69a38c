import { extremeArmName } from '../../schemas/arm-plan.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import { planArms } from './arm-plan.js';

export interface FieldProblem {
  path: (string | number)[];
  message: string;
}

/**
 * The one check of a manifest's render targets against an adapter's maxTextureDimension2D: every
 * arm it plans, at its own size (the sweep's supersampled reference and sized extremes included).
 * measure.ts runs it once the page reports the adapter; POST /v1/workloads runs it before queueing
 * when an earlier job already told the service that limit, so the manifest is refused with a 400.
 */
export function resolutionProblem(manifest: WorkloadManifest, maxTextureDimension2D: number): FieldProblem | undefined {
  const arm = planArms(manifest).arms.find((a) => a.width > maxTextureDimension2D || a.height > maxTextureDimension2D);
  if (!arm) return undefined;
  const beyond = `${arm.width}x${arm.height} exceeds this adapter's maxTextureDimension2D ${maxTextureDimension2D}`;
  if (arm.role === 'reference')
    return { path: ['sweep', 'reference', 'supersample'], message: `the supersampled sweep reference at ${beyond}` };
  if (arm.role === 'extreme') {
    const i = (manifest.extremes ?? []).findIndex((e) => extremeArmName(e.id) === arm.name);
    return { path: ['extremes', i, 'resolution'], message: `extreme ${manifest.extremes![i]!.id} at ${beyond}` };
  }
  return { path: ['resolution'], message: `resolution ${beyond}` };
}
