import { describe, expect, it } from 'vitest';
import type { JobStatus, WorkerInfo } from '../../schemas/api.js';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { ANY_LANE, explainWaiting, laneOf, lanesServedBy, waitingReason } from '../../server/lanes.js';
import { cheapAurora } from '../helpers/cheap-workload.js';

const digest = (c: string) => `sha256:${c.repeat(64)}`;
const worker = (adapterClass: 'hardware' | 'software' | 'unknown', id = 'w1', state: WorkerInfo['state'] = 'idle'): WorkerInfo => {
  const capabilities = { adapterClass, adapterIdentity: digest('a'), adapter: 'SwiftShader', browser: 'b', maxTextureDimension2D: 8192 };
  return {
    id,
    host: 'h',
    pid: 1,
    state,
    capabilities,
    lanes: lanesServedBy(capabilities),
    currentJob: null,
    jobsDone: 0,
    jobsFailed: 0,
    startedAt: '',
    heartbeatAt: '',
  };
};

describe('lanes', () => {
  it('names a lane by the most specific requirement', () => {
    expect(laneOf(undefined)).toBe(ANY_LANE);
    expect(laneOf({ adapterClass: 'hardware' })).toBe('class-hardware');
    expect(laneOf({ adapterIdentity: digest('c') })).toBe(`adapter-${'c'.repeat(64)}`);
    // An identity fixes the adapter: the class named beside it does not split the lane.
    expect(laneOf({ adapterClass: 'hardware', adapterIdentity: digest('c') })).toBe(`adapter-${'c'.repeat(64)}`);
  });

  it('lets a worker serve its own adapter, its class and any, but an unknown class only its adapter and any', () => {
    expect(worker('software').lanes).toEqual([`adapter-${'a'.repeat(64)}`, 'class-software', 'any']);
    expect(worker('unknown').lanes).toEqual([`adapter-${'a'.repeat(64)}`, 'any']);
  });

  it('says why a job waits only when no live, undrained worker serves its lane', () => {
    expect(waitingReason('class-hardware', [])).toBe('waiting for a worker with adapterClass hardware: no worker is live');
    expect(waitingReason('class-hardware', [worker('software')])).toBe(
      'waiting for a worker with adapterClass hardware: none of the 1 live worker(s) qualifies (w1: software SwiftShader)',
    );
    expect(waitingReason('class-hardware', [worker('hardware')])).toBeUndefined();
    expect(waitingReason('class-hardware', [worker('hardware', 'w1', 'draining')])).toMatch(
      /^waiting for a worker with adapterClass hardware/,
    );
    expect(waitingReason(ANY_LANE, [worker('software')])).toBeUndefined();
  });

  it('rewrites the message of queued jobs only', () => {
    const job = (state: JobStatus['state']): JobStatus => ({
      id: 'j',
      workloadId: 'w',
      state,
      progress: 0,
      message: 'queued',
      error: null,
      errorKind: null,
      bundleId: null,
      attempts: 0,
      createdAt: '',
      startedAt: null,
      finishedAt: null,
      lane: 'class-hardware',
      workerId: null,
    });
    expect(explainWaiting([job('queued')], [])[0]!.message).toMatch(/^waiting for a worker with adapterClass hardware/);
    expect(explainWaiting([job('failed')], [])[0]!.message).toBe('queued');
  });

  it('refuses a requirement that names nothing, and a malformed identity', () => {
    expect(WorkloadManifest.safeParse({ ...cheapAurora(), requires: {} }).error?.issues[0]).toMatchObject({
      path: ['requires'],
      message: 'name an adapterClass, an adapterIdentity or both',
    });
    expect(WorkloadManifest.safeParse({ ...cheapAurora(), requires: { adapterIdentity: 'nvidia' } }).error?.issues[0]?.path).toEqual([
      'requires',
      'adapterIdentity',
    ]);
    expect(WorkloadManifest.safeParse({ ...cheapAurora(), requires: { adapterClass: 'unknown' } }).success).toBe(false);
  });
});
