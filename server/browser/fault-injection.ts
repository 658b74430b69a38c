import type { Page } from 'puppeteer-core';

/**
 * TEST ONLY. Faults injected into real page sessions right after the page has built a job's graph,
 * so the recovery paths run against real Chromium instead of a mock:
 * - `lose-device` calls the page's `harness.loseDevice()` (device.destroy(), as a driver reset would);
 * - `hang-page` starts an endless loop on the page's main thread, so the next page call never returns.
 * Each fires for the first `times` jobs of the runtime (default 1), then never again.
 * Off unless a test passes a plan or RENDER_EVIDENCE_TEST_FAULT is set, e.g. `lose-device` or `hang-page:2`.
 */
export const FAULT_ACTIONS = ['lose-device', 'hang-page'] as const;
export type FaultAction = (typeof FAULT_ACTIONS)[number];

export interface FaultPlan {
  action: FaultAction;
  times: number;
}

/** The page call after which a fault fires: the graph exists, sampling has not begun. */
export const FAULT_AFTER_CALL = 'build';

export function parseFaultPlan(text: string, source: string): FaultPlan {
  const [action, times = '1'] = text.split(':');
  if (!FAULT_ACTIONS.includes(action as FaultAction)) throw new Error(`${source} must be one of ${FAULT_ACTIONS.join(', ')} (optionally :<times>), got ${JSON.stringify(text)}`);
  const n = Number(times);
  if (!Number.isInteger(n) || n < 1) throw new Error(`${source}: times must be an integer >= 1, got ${JSON.stringify(times)}`);
  return { action: action as FaultAction, times: n };
}

/** Counts down a plan across every session of one runtime (browser relaunches included). */
export class FaultInjector {
  private remaining: number;

  constructor(readonly plan: FaultPlan) {
    this.remaining = plan.times;
  }

  async afterCall(call: string, page: Page): Promise<void> {
    if (call !== FAULT_AFTER_CALL || this.remaining <= 0) return;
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
