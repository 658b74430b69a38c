import { BrowserDriver, type DriverOptions } from '../browser/browser-driver.js';
import { FaultInjector, type FaultPlan } from '../browser/fault-injection.js';
import { startHarnessServer, type HarnessServer } from '../harness/harness-server.js';
import type { ServiceConfig } from '../config.js';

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
export class RenderRuntime {
  private harness: HarnessServer | undefined;
  private driver: BrowserDriver | undefined;
  private jobsOnDriver = 0;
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

  /** The running browser's process and profile folder (tests and the bench watch them). */
  browserProcess(): { pid: number | undefined; profileDir: string } | undefined {
    return this.driver && { pid: this.driver.pid, profileDir: this.driver.profileDir };
  }

  /** Browser state for /healthz, without launching anything. */
  status() {
    const common = { launches: this.launches, jobsOnThisBrowser: this.driver ? this.jobsOnDriver : 0, recycleAfterJobs: this.options.recycleAfterJobs };
    if (!this.driver) return { launched: false, connected: false, ...common };
    return { launched: true, connected: this.driver.connected, version: this.driver.version, sandboxed: this.driver.sandboxed, flags: this.driver.flags, ...common };
  }

  async restartBrowser(): Promise<void> {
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
