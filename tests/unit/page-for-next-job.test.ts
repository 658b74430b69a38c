import { describe, expect, it } from 'vitest';
import { pageForNextJob } from '../../server/run/run-workload.js';
import type { ReadbackIngest, RuntimeDriver, WorkloadRuntime } from '../../server/run/workload-runtime.js';

/** A runtime that counts the pages it was asked to open ahead. */
function counting() {
  const runtime = { opened: 0, timedWorkDone: () => void runtime.opened++ };
  return runtime;
}
const driver = {} as RuntimeDriver;
const harness = {} as ReadbackIngest;

describe('pageForNextJob', () => {
  it('opens a page ahead when a job may follow, or when the caller cannot say', async () => {
    for (const follows of [undefined, () => true, () => Promise.resolve(true)]) {
      const runtime = counting();
      await pageForNextJob(runtime as unknown as WorkloadRuntime, driver, harness, follows);
      expect(runtime.opened).toBe(1);
    }
  });

  it('opens none when no job follows, or when asking failed (a queue out of reach)', async () => {
    const failing = [
      () => false,
      () => Promise.resolve(false),
      () => Promise.reject(new Error('queue unreachable')),
      () => {
        throw new Error('queue unreachable');
      },
    ];
    for (const follows of failing) {
      const runtime = counting();
      await pageForNextJob(runtime as unknown as WorkloadRuntime, driver, harness, follows);
      expect(runtime.opened).toBe(0);
    }
  });
});
