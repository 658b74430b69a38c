import { BrowserDriver, type DriverOptions } from '../browser/browser-driver.js';
import { startHarnessServer, type HarnessServer } from '../harness/harness-server.js';

/** The harness origin plus one Chromium, launched on first use and relaunched if it went away. */
export class RenderRuntime {
  private harness: HarnessServer | undefined;
  private driver: BrowserDriver | undefined;
  launches = 0;

  constructor(readonly options: DriverOptions) {}

  async acquire(): Promise<{ harness: HarnessServer; driver: BrowserDriver }> {
    this.harness ??= await startHarnessServer();
    if (!this.driver || !this.driver.connected) {
      await this.driver?.close();
      this.driver = await BrowserDriver.launch(this.options);
      this.launches++;
    }
    return { harness: this.harness, driver: this.driver };
  }

  /** Browser state for /healthz, without launching anything. */
  status(): { launched: boolean; connected: boolean; version?: string; sandboxed?: boolean; flags?: string[] } {
    if (!this.driver) return { launched: false, connected: false };
    return { launched: true, connected: this.driver.connected, version: this.driver.version, sandboxed: this.driver.sandboxed, flags: this.driver.flags };
  }

  async restartBrowser(): Promise<void> {
    await this.driver?.close();
    this.driver = undefined;
  }

  async close(): Promise<void> {
    await this.driver?.close();
    await this.harness?.close();
    this.driver = undefined;
    this.harness = undefined;
  }
}
