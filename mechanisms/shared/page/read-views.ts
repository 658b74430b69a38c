import type { PlannedArm } from '../../../schemas/arm-plan.js';

/**
 * Whether the plan reads back any view of this arm besides `view` (every view, unless the plan lists
 * the ones it reads): a builder need not build views the harness would neither draw nor read.
 */
export const readsBeyond = (arm: Pick<PlannedArm, 'readViews'>, view: string): boolean => arm.readViews?.some((v) => v !== view) ?? true;

/** Whether the plan reads back `view` of this arm. */
export const reads = (arm: Pick<PlannedArm, 'readViews'>, view: string): boolean => arm.readViews?.includes(view) ?? true;
