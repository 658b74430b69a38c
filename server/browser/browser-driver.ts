import { constants } from 'node:fs';
import { access } from 'node:fs/promises';
import puppeteer, { type Browser } from 'puppeteer-core';
import type { FaultInjector } from '../fault-injection.js';
import type { HarnessServer } from '../harness/harness-server.js';
import { chromiumFlags, needsNoSandbox } from './chromium-flags.js';
import { PageCallError, PageSession } from './page-session.js';
import { createProfile, removeOrphanProfiles, removeProfile, tempDirProblem } from './profile-folders.js';

export { type BlockedRequest, PageCallError, PageSession } from './page-session.js';

export interface DriverOptions {
  chromePath: string;
  hardwareGpu: boolean;
  extraFlags: string[];
  pageCallTimeoutMs: number;
}

/** The profile folders of killed launchers are removed once per process, before its first launch. */
let orphansRemoved: Promise<string[]> | undefined;

/** How long Chromium gets to exit on close before it is killed. */
const BROWSER_CLOSE_MS = 5_000;

/**
 * One Chromium with its own profile folder under the OS temp dir; a fresh page per job. The profile
 * is ours (not puppeteer's) so that it is removed on close even after the browser crashed.
 */
export class BrowserDriver {
  readonly runtime = 'chromium' as const;

  private constructor(
    private readonly browser: Browser,
    readonly flags: string[],
    readonly version: string,
    readonly options: DriverOptions,
    readonly profileDir: string,
    private readonly faults: FaultInjector | undefined,
  ) {}

  static async launch(options: DriverOptions, faults?: FaultInjector): Promise<BrowserDriver> {
    await access(options.chromePath, constants.X_OK).catch(() => {
      throw new PageCallError(
        `no Chromium executable at ${options.chromePath}: install Debian's chromium package (apt-get install chromium) or set CHROME_PATH to a Chromium or Chrome executable`,
        'browser-gone',
      );
    });
    const tempDir = tempDirProblem();
    if (tempDir) throw new PageCallError(`Chromium cannot start: ${tempDir}`, 'browser-gone');
    // A driver opens every page it uses itself: the startup tab would hold a renderer process no job uses.
    const flags = [...chromiumFlags({ hardwareGpu: options.hardwareGpu, extra: options.extraFlags }), '--no-startup-window'];
    orphansRemoved ??= removeOrphanProfiles().catch(() => []);
    await orphansRemoved;
    const profileDir = await createProfile();
    try {
      const browser = await puppeteer.launch({
        executablePath: options.chromePath,
        headless: true,
        // puppeteer edits the array it is given (it merges --enable-features): hand it a copy.
        args: [...flags],
        userDataDir: profileDir,
        waitForInitialPage: false,
        // DevTools over a pipe: Chromium exits when this process dies (a killed worker leaves no browser behind).
        pipe: true,
        protocolTimeout: options.pageCallTimeoutMs + 30_000,
      });
      return new BrowserDriver(browser, flags, await browser.version(), options, profileDir, faults);
    } catch (err) {
      await removeProfile(profileDir);
      throw err;
    }
  }

  get automationSurface(): string {
    return `puppeteer-core + ${this.version} headless`;
  }

  get sandboxed(): boolean {
    return !needsNoSandbox();
  }

  get connected(): boolean {
    return this.browser.connected;
  }

  get pid(): number | undefined {
    return this.browser.process()?.pid;
  }

  async openSession(harness: HarnessServer): Promise<PageSession> {
    const page = await this.browser.newPage().catch((err: unknown) => {
      throw new PageCallError(
        `could not open a page: ${err instanceof Error ? err.message : String(err)}`,
        this.connected ? 'page-error' : 'browser-gone',
      );
    });
    const session = new PageSession(page, harness.origin, this.options.pageCallTimeoutMs, this.faults);
    await session.open();
    return session;
  }

  /** Close Chromium (killing it if it does not exit in time) and remove its profile folder. */
  async close(): Promise<void> {
    const pid = this.browser.process()?.pid;
    let timer: NodeJS.Timeout | undefined;
    const late = new Promise<'late'>((resolve) => (timer = setTimeout(() => resolve('late'), BROWSER_CLOSE_MS)));
    await Promise.race([this.browser.close().catch(() => undefined), late]);
    clearTimeout(timer);
    if (pid !== undefined) endProcessGroup(pid);
    await removeProfile(this.profileDir);
  }
}

/**
 * Chromium's GPU, zygote and renderer processes can outlive the browser process by a moment (longer
 * on a loaded machine), still holding the profile. Puppeteer starts the browser as the leader of its
 * own process group, so one signal to the group ends what is left of it.
 */
function endProcessGroup(leader: number): void {
  if (process.platform === 'win32') return;
  try {
    process.kill(-leader, 'SIGKILL');
  } catch (err) {
    // ESRCH: the whole group has already exited.
    if ((err as NodeJS.ErrnoException).code !== 'ESRCH') throw err;
  }
}
