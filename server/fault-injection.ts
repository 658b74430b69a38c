import type { Page } from 'puppeteer-core';

/**
 * TEST ONLY. Faults injected into real jobs, so the recovery paths run against real Chromium,
 * SQLite, Redis and files instead of mocks:
 * - `lose-device` calls the page's `harness.loseDevice()` right after the page built the graph
 *   (device.destroy(), as a driver reset would);
 * - `hang-page` starts an endless loop on the page's main thread after the build, so the next page
 *   call never returns;
 * - `crash-at:<point>` SIGKILLs this process when it reaches the named crash point (CRASH_POINTS).
 * Each fires the first `times` times (default 1), then never again.
 * Off unless a test passes a plan or RENDER_EVIDENCE_TEST_FAULT is set, e.g. `lose-device`,
 * `hang-page:2` or `crash-at:bundle-renamed`.
 */
export const FAULT_ACTIONS = ['lose-device', 'hang-page', 'crash-at'] as const;
export type FaultAction = (typeof FAULT_ACTIONS)[number];

/**
 * The steps of a job's life at which a process may die, in order. The API tier passes the submit and
 * index points (index points only on Redis: on SQLite the worker's commit indexes in the same
 * transaction), a worker the rest. The README says what the service promises at each.
 */
export const CRASH_POINTS = [
  /** Redis: the job's index entry written, the BullMQ job not yet added. */
  'submit-recorded',
  /** The job is stored; the 202 has not been sent. */
  'submit-persisted',
  /** A worker holds the job's lease; nothing has run. */
  'claimed',
  /** The page built the job's graph. */
  'page-built',
  /** The first batch of frames was rendered and timed. */
  'sampling',
  /** The render targets were read back. */
  'readback',
  /** The bundle is written and verified in its temporary folder, not yet renamed into place. */
  'bundle-temp',
  /** The bundle folder is in place; the job has not committed it. */
  'bundle-renamed',
  /** The job committed its bundle (SQLite: and indexed it); the worker has not moved on. */
  'committed',
  /** Redis API tier: a completed job's bundle verified on the bundle path, not yet indexed. */
  'index-verified',
  /** Redis API tier: the bundle is in the index. */
  'indexed',
] as const;
export type CrashPoint = (typeof CRASH_POINTS)[number];

export type FaultPlan = { action: 'lose-device' | 'hang-page'; times: number } | { action: 'crash-at'; point: CrashPoint; times: number };

/** The page call after which `lose-device` and `hang-page` fire: the graph exists, sampling has not begun. */
export const FAULT_AFTER_CALL = 'build';

/** The crash points a page call's return passes. */
const PAGE_CALL_POINTS: Record<string, CrashPoint> = {
  build: 'page-built',
  frames: 'sampling',
  // Sampling blocks drawn ahead: the first call has drawn the first block.
  framesAhead: 'sampling',
  readback: 'readback',
};

export function parseFaultPlan(text: string, source: string): FaultPlan {
  const [action, ...rest] = text.split(':');
  if (!FAULT_ACTIONS.includes(action as FaultAction))
    throw new Error(`${source} must be one of ${FAULT_ACTIONS.join(', ')} (optionally :<times>), got ${JSON.stringify(text)}`);
  let point: string | undefined;
  if (action === 'crash-at') {
    point = rest.shift();
    if (!CRASH_POINTS.includes(point as CrashPoint))
      throw new Error(`${source}: crash-at needs a point, one of ${CRASH_POINTS.join(', ')}, got ${JSON.stringify(point ?? '')}`);
  }
  const [times = '1'] = rest;
  const n = Number(times);
  if (!Number.isInteger(n) || n < 1) throw new Error(`${source}: times must be an integer >= 1, got ${JSON.stringify(times)}`);
  return point === undefined
    ? { action: action as 'lose-device' | 'hang-page', times: n }
    : { action: 'crash-at', point: point as CrashPoint, times: n };
}

/** The crash point this process dies at, armed by a `crash-at` plan. */
let armedCrash: { point: CrashPoint; remaining: number } | undefined;

/**
 * Called at each crash point of the job's path; SIGKILLs this process where a `crash-at` plan names
 * the point. No cleanup runs (no exit handlers, no finally blocks): what a power cut or the OOM
 * killer leaves is what the recovery paths must handle. The line on stderr is the test's proof the
 * point was reached.
 */
export function crashPoint(point: CrashPoint): void {
  if (armedCrash?.point !== point || armedCrash.remaining <= 0) return;
  armedCrash.remaining--;
  process.stderr.write(`crash point ${point} reached: SIGKILL (RENDER_EVIDENCE_TEST_FAULT)\n`);
  process.kill(process.pid, 'SIGKILL');
}

/** Counts down a plan across every session of one runtime (browser relaunches included); a `crash-at` plan arms the process. */
export class FaultInjector {
  private remaining: number;

  constructor(readonly plan: FaultPlan) {
    this.remaining = plan.times;
    if (plan.action === 'crash-at') armedCrash = { point: plan.point, remaining: plan.times };
  }

  async afterCall(call: string, page: Page): Promise<void> {
    const point = PAGE_CALL_POINTS[call];
    if (point) crashPoint(point);
    if (this.plan.action === 'crash-at' || call !== FAULT_AFTER_CALL || this.remaining <= 0) return;
    this.remaining--;
    if (this.plan.action === 'lose-device') {
      await page.evaluate(() => (window as unknown as { harness: { loseDevice(): void } }).harness.loseDevice());
    } else {
      // Scheduled, not run inline: this evaluate returns, and the page is wedged for every later call.
      await page.evaluate(() => {
        setTimeout(() => {
          for (;;);
        }, 0);
      });
    }
  }
}
