import type { GraphOf } from '../../shared/page/types.js';

type GtaoGraph = GraphOf<'gtao'>;

/** The presented frame the velocity probe draws: late enough that steps and presentations interleave. */
const PRESENTED_FRAME = 7;

/** Box displacement (m) after n fixed steps. */
const stepState = (g: GtaoGraph, n: number) => (n * g.boxSpeed) / g.physicsStepHz;

/** The presented pose at time t: the step states around t, interpolated by the elapsed fraction of the step. */
function presentedPose(g: GtaoGraph, t: number): number {
  const n = Math.floor(t * g.physicsStepHz);
  const alpha = t * g.physicsStepHz - n;
  return stepState(g, n) + alpha * (stepState(g, n + 1) - stepState(g, n));
}

/**
 * The box offsets (m, from the current presented pose) of the velocity probe's previous and
 * current frame: adjacent presented poses, or the step endpoints the current one interpolates.
 */
export function velocityProbePoses(g: GtaoGraph): { previous: number; current: number; presentedPrevious: number } {
  const t = PRESENTED_FRAME / g.presentHz;
  const now = presentedPose(g, t);
  const presentedPrevious = presentedPose(g, (PRESENTED_FRAME - 1) / g.presentHz) - now;
  if (g.velocityPoses === 'presented') return { previous: presentedPrevious, current: 0, presentedPrevious };
  const n = Math.floor(t * g.physicsStepHz);
  return { previous: stepState(g, n) - now, current: stepState(g, n + 1) - now, presentedPrevious };
}
