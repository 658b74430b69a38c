import type { JobStatus, WorkerCapabilities, WorkerInfo } from '../schemas/api.js';
import type { WorkerRequirement } from '../schemas/manifest.js';

/**
 * Jobs wait in lanes named by what they require of a worker, and a worker takes jobs only from the
 * lanes it can honour. Both queue backends route by these names (BullMQ as one queue per lane).
 * An adapter identity fixes the adapter, so its lane ignores any class named beside it.
 */
export const ANY_LANE = 'any';

export function laneOf(requires: WorkerRequirement | undefined): string {
  if (requires?.adapterIdentity) return `adapter-${requires.adapterIdentity.slice('sha256:'.length)}`;
  if (requires?.adapterClass) return `class-${requires.adapterClass}`;
  return ANY_LANE;
}

/** The lanes a worker serves, most specific first (it takes its own adapter's jobs before anyone's). */
export function lanesServedBy(caps: WorkerCapabilities): string[] {
  const lanes = [`adapter-${caps.adapterIdentity.slice('sha256:'.length)}`];
  if (caps.adapterClass !== 'unknown') lanes.push(`class-${caps.adapterClass}`);
  lanes.push(ANY_LANE);
  return lanes;
}

export function describeLane(lane: string): string {
  if (lane === ANY_LANE) return 'any worker';
  if (lane.startsWith('class-')) return `a worker with adapterClass ${lane.slice('class-'.length)}`;
  return `the worker with adapterIdentity sha256:${lane.slice('adapter-'.length, 'adapter-'.length + 12)}...`;
}

/** Why a queued job is not being picked up, or undefined when some live worker serves its lane. */
export function waitingReason(lane: string, workers: WorkerInfo[]): string | undefined {
  if (workers.some((w) => w.state !== 'draining' && w.lanes.includes(lane))) return undefined;
  const live =
    workers.length === 0
      ? 'no worker is live'
      : `none of the ${workers.length} live worker(s) qualifies (${workers.map((w) => `${w.id}: ${w.capabilities.adapterClass} ${w.capabilities.adapter}`).join('; ')})`;
  return `waiting for ${describeLane(lane)}: ${live}`;
}

/** Queued jobs that no live worker can take say why in their message. */
export function explainWaiting(jobs: JobStatus[], workers: WorkerInfo[]): JobStatus[] {
  return jobs.map((j) => {
    const why = j.state === 'queued' ? waitingReason(j.lane, workers) : undefined;
    return why ? { ...j, message: why } : j;
  });
}
