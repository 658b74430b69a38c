import { BrowserDriver, type DriverOptions, type PageSession } from '../browser/browser-driver.js';
import type { ServiceConfig } from '../config.js';
import { FaultInjector, type FaultPlan } from '../fault-injection.js';
import { type HarnessServer, startHarnessServer } from '../harness/harness-server.js';
import type { WorkloadRuntime } from './workload-runtime.js';

export interface RuntimeOptions extends DriverOptions {
  /** Relaunch Chromium after this many jobs on one browser. */
  recycleAfterJobs: number;
  /** Test only: see fault-injection.ts. */
  testFault?: FaultPlan | undefined;
}

export function runtimeOptionsFrom(config: ServiceConfig): RuntimeOptions {
  return {
    chromePath: config.chromePath,
    hardwareGpu: config.hardwareGpu,
    extraFlags: config.extraChromeFlags,
    pageCallTimeoutMs: config.pageCallTimeoutMs,
    recycleAfterJobs: config.browserRecycleJobs,
    testFault: config.testFault,
  };
}

/**
 * The harness origin plus one Chromium, launched on first use and relaunched when it went away, when
 * a job left it in doubt (the caller restarts it), or after `recycleAfterJobs` jobs.
 */
export class RenderRuntime implements WorkloadRuntime {
  private harness: HarnessServer | undefined;
  private driver: BrowserDriver | undefined;
  private jobsOnDriver = 0;
  /** The last job's page, kept for the next job of the same graph kind on the same browser. */
  private warm: { session: PageSession; kind: string; driver: BrowserDriver } | undefined;
  /**
   * A loaded page for a next job the warm page does not fit: opened once the last job had sampled, or
   * the page a worker's adapter probe asked. `opened` says which, for the job's page-load phase.
   */
  private spare: { session: Promise<PageSession | null>; driver: BrowserDriver; opened: string } | undefined;
  private readonly faults: FaultInjector | undefined;
  launches = 0;

  constructor(readonly options: RuntimeOptions) {
    this.faults = options.testFault && new FaultInjector(options.testFault);
  }

  /** The harness and a live browser for one job (or for a worker's adapter probe, which recycling does not count). */
  async acquire(use: 'job' | 'probe' = 'job'): Promise<{ harness: HarnessServer; driver: BrowserDriver }> {
    this.harness ??= await startHarnessServer();
    if (this.driver && (!this.driver.connected || this.jobsOnDriver >= this.options.recycleAfterJobs)) await this.restartBrowser();
    if (!this.driver) {
      this.driver = await BrowserDriver.launch(this.options, this.faults);
      this.launches++;
    }
    if (use === 'job') this.jobsOnDriver++;
    return { harness: this.harness, driver: this.driver };
  }

  /**
   * A page for a job of graph `kind`: the warm page when the last job on this browser rendered the
   * same kind and left it usable (its renderer, and the pipelines the new graph shares with the
   * last one, are reused), else the page opened ahead, else a fresh page.
   */
  async page(driver: BrowserDriver, harness: HarnessServer, kind: string): Promise<{ session: PageSession; opened: string }> {
    const w = this.warm;
    this.warm = undefined;
    if (w && w.kind === kind && w.driver === driver && driver.connected && w.session.reusable) {
      w.session.clearRecords();
      return { session: w.session, opened: `warm page of the last ${kind} job reused` };
    }
    // The last page closes while the spare finishes loading.
    const [, spare] = await Promise.all([w?.session.close(), this.takeSpare(driver)]);
    if (spare) return spare;
    return { session: await driver.openSession(harness), opened: 'harness page opened and ready' };
  }

  /**
   * Open the next job's page while this one reads back, computes its metrics and builds its bundle:
   * a job whose graph kind differs from the warm page's then starts on a page already loaded. One at
   * most, kept until such a job comes; a job on the warm page does not wait for it (it loads within
   * this job's untimed phases and the next job's build, before that job samples, unless jobs come
   * faster than a page loads).
   */
  timedWorkDone(driver: BrowserDriver, harness: HarnessServer): void {
    if (this.spare || driver !== this.driver || !driver.connected) return;
    this.spare = {
      session: driver.openSession(harness).catch(() => null),
      driver,
      opened: 'harness page opened once the last job had sampled',
    };
  }

  /**
   * Keep a page something else loaded (a worker's adapter probe) as the spare for the next job, which
   * then starts on a loaded page; closed if a spare is already kept or the page is of another browser.
   */
  async keepAsSpare(session: PageSession, driver: BrowserDriver): Promise<void> {
    if (this.spare || driver !== this.driver || !driver.connected || !session.reusable) return session.close();
    session.clearRecords();
    this.spare = { session: Promise.resolve(session), driver, opened: "the worker's adapter-probe page" };
  }

  /** The spare page once it has loaded and how it was opened, if it is usable on `driver` (closed otherwise). */
  private async takeSpare(driver: BrowserDriver | undefined): Promise<{ session: PageSession; opened: string } | null> {
    const spare = this.spare;
    this.spare = undefined;
    const session = await spare?.session;
    if (!session) return null;
    if (driver && spare!.driver === driver && driver.connected && session.reusable) return { session, opened: spare!.opened };
    await session.close();
    return null;
  }

  /** After a job: keep its page warm when the job succeeded and the page is usable, else close it. */
  async release(session: PageSession, kind: string, driver: BrowserDriver, succeeded: boolean): Promise<void> {
    if (succeeded && session.reusable && driver === this.driver && driver.connected) this.warm = { session, kind, driver };
    else await session.close();
  }

  /** The running browser's process and profile folder (tests and the bench watch them). */
  browserProcess(): { pid: number | undefined; profileDir: string } | undefined {
    return this.driver && { pid: this.driver.pid, profileDir: this.driver.profileDir };
  }

  /** Browser state for /healthz, without launching anything. */
  status() {
    const common = {
      launches: this.launches,
      jobsOnThisBrowser: this.driver ? this.jobsOnDriver : 0,
      recycleAfterJobs: this.options.recycleAfterJobs,
    };
    if (!this.driver) return { launched: false, connected: false, ...common };
    return {
      launched: true,
      connected: this.driver.connected,
      version: this.driver.version,
      sandboxed: this.driver.sandboxed,
      flags: this.driver.flags,
      ...common,
    };
  }

  async restartBrowser(): Promise<void> {
    await this.warm?.session.close();
    this.warm = undefined;
    // Taken for no driver, the spare is closed.
    await this.takeSpare(undefined);
    const old = this.driver;
    this.driver = undefined;
    this.jobsOnDriver = 0;
    await old?.close();
  }

  async close(): Promise<void> {
    await this.restartBrowser();
    await this.harness?.close();
    this.harness = undefined;
  }
}
