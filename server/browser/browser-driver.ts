import puppeteer, { type Browser, type Page } from 'puppeteer-core';
import type { z } from 'zod';
import { chromiumFlags, needsNoSandbox } from './chromium-flags.js';
import type { HarnessServer } from '../harness/harness-server.js';

export class PageCallError extends Error {
  constructor(
    message: string,
    readonly kind: 'timeout' | 'device-lost' | 'page-error' | 'browser-gone' | 'protocol',
  ) {
    super(message);
  }
}

export interface DriverOptions {
  chromePath: string;
  hardwareGpu: boolean;
  extraFlags: string[];
  pageCallTimeoutMs: number;
}

/** One Chromium, launched once and reused; a fresh page per job. */
export class BrowserDriver {
  private constructor(
    private readonly browser: Browser,
    readonly flags: string[],
    readonly version: string,
    readonly options: DriverOptions,
  ) {}

  static async launch(options: DriverOptions): Promise<BrowserDriver> {
    const flags = chromiumFlags({ hardwareGpu: options.hardwareGpu, extra: options.extraFlags });
    const browser = await puppeteer.launch({
      executablePath: options.chromePath,
      headless: true,
      // puppeteer edits the array it is given (it merges --enable-features): hand it a copy.
      args: [...flags],
      protocolTimeout: options.pageCallTimeoutMs + 30_000,
    });
    return new BrowserDriver(browser, flags, await browser.version(), options);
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
    const page = await this.browser.newPage();
    const session = new PageSession(page, harness.origin, this.options.pageCallTimeoutMs);
    await session.open();
    return session;
  }

  async close(): Promise<void> {
    await this.browser.close().catch(() => undefined);
  }
}

/** A page on our harness origin; every call has a timeout and every foreign request is refused. */
export class PageSession {
  readonly blockedRequests: string[] = [];
  readonly consoleErrors: string[] = [];

  constructor(
    private readonly page: Page,
    private readonly origin: string,
    private readonly timeoutMs: number,
  ) {}

  async open(): Promise<void> {
    await this.page.setRequestInterception(true);
    this.page.on('request', (req) => {
      const url = req.url();
      if (url.startsWith(`${this.origin}/`)) void req.continue();
      else {
        this.blockedRequests.push(url);
        void req.abort('blockedbyclient');
      }
    });
    this.page.on('console', (msg) => {
      if (msg.type() === 'error') this.consoleErrors.push(msg.text());
    });
    this.page.on('pageerror', (err) => this.consoleErrors.push(String(err)));
    await this.withTimeout('open', this.page.goto(`${this.origin}/harness/index.html`, { waitUntil: 'load' }));
    await this.withTimeout('ready', this.page.waitForFunction(() => document.documentElement.dataset.harness === 'ready'));
  }

  /** Call `window.harness[name](...args)` and validate the reply. */
  async call<S extends z.ZodType>(name: string, args: unknown[], schema: S, timeoutMs = this.timeoutMs): Promise<z.infer<S>> {
    const result = await this.withTimeout(
      name,
      this.page.evaluate(
        (n: string, a: unknown[]) => (window as unknown as { harness: Record<string, (...x: unknown[]) => unknown> }).harness[n]!(...a),
        name,
        args,
      ),
      timeoutMs,
    );
    const parsed = schema.safeParse(result);
    if (!parsed.success) throw new PageCallError(`page reply to ${name} is malformed: ${parsed.error.issues[0]?.message ?? ''}`, 'protocol');
    return parsed.data;
  }

  /** Evaluate arbitrary script in the page (tests use it to probe the sandbox). */
  evaluate<T>(fn: () => T | Promise<T>): Promise<T> {
    return this.withTimeout('evaluate', this.page.evaluate(fn) as Promise<T>);
  }

  private async withTimeout<T>(what: string, promise: Promise<T>, ms = this.timeoutMs): Promise<T> {
    let timer: NodeJS.Timeout | undefined;
    const timeout = new Promise<never>((_, reject) => {
      timer = setTimeout(() => reject(new PageCallError(`timeout: page call ${what} exceeded ${ms} ms`, 'timeout')), ms);
    });
    try {
      return await Promise.race([promise, timeout]);
    } catch (err) {
      if (err instanceof PageCallError) throw err;
      const message = err instanceof Error ? err.message : String(err);
      if (/device lost/i.test(message)) throw new PageCallError(message, 'device-lost');
      if (/Target closed|Session closed|detached|Protocol error.*closed|browser has disconnected/i.test(message)) throw new PageCallError(message, 'browser-gone');
      throw new PageCallError(`page call ${what} failed: ${message}`, 'page-error');
    } finally {
      clearTimeout(timer);
    }
  }

  async close(): Promise<void> {
    await this.page.close().catch(() => undefined);
  }
}
