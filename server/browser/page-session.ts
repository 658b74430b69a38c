import type { CDPSession, EvaluateFunc, Page } from 'puppeteer-core';
import type { z } from 'zod';
import type { FaultInjector } from '../fault-injection.js';

export type PageCallErrorKind = 'timeout' | 'device-lost' | 'page-error' | 'browser-gone' | 'protocol' | 'cancelled';

export class PageCallError extends Error {
  constructor(
    message: string,
    readonly kind: PageCallErrorKind,
  ) {
    super(message);
  }
}

/** A request the page tried to make outside our origin, and what stopped it. */
export interface BlockedRequest {
  url: string;
  /** `interception` (aborted by the driver before any connection) or `csp:<directive>` (refused by the page's policy). */
  blockedBy: string;
}

/** The page's own functions, as the renderer page installs them (functions given to evaluate run in the page: they name it inline). */
type PageWindow = { harness: Record<string, (...x: unknown[]) => unknown> };

/** A quick question to a page that just failed a call. */
const PROBE_MS = 2_000;

/** How long a page gets to close. */
const PAGE_CLOSE_MS = 5_000;

/**
 * A page on our harness origin. Every call has a timeout; a call that times out or is cancelled kills
 * the page (a wedged renderer must not keep running into the next job). Every foreign request is
 * refused, by request interception and by the page's CSP, and recorded either way.
 */
export class PageSession {
  readonly blockedRequests: BlockedRequest[] = [];
  readonly consoleErrors: string[] = [];
  private killedBy: PageCallError | undefined;
  private readonly onKill = new Set<(reason: PageCallError) => void>();

  constructor(
    private readonly page: Page,
    private readonly origin: string,
    private readonly timeoutMs: number,
    private readonly faults?: FaultInjector,
  ) {}

  async open(): Promise<void> {
    await this.withTimeout('open', this.guard());
    await this.withTimeout('open', this.page.goto(`${this.origin}/harness/index.html`, { waitUntil: 'load' }));
    await this.withTimeout(
      'ready',
      this.page.waitForFunction(() => document.documentElement.dataset.harness === 'ready'),
    );
  }

  /** Whether another job may use this page: it was never killed or closed. */
  get reusable(): boolean {
    return !this.killedBy && !this.page.isClosed();
  }

  /** A page kept warm starts the next job with nothing recorded against it. */
  clearRecords(): void {
    this.blockedRequests.length = 0;
    this.consoleErrors.length = 0;
  }

  /** Refuse and record every request off our origin; collect the page's errors. */
  private async guard(): Promise<void> {
    await this.page.setRequestInterception(true);
    // Readbacks are POSTed to our origin, megabytes each: without a limit Chromium copies every body
    // into the request events on the driver's own DevTools session, and puppeteer decodes it there.
    // Interception needs the URL only; the limit must be set on that session, not a new one.
    await (this.page as unknown as { _client(): CDPSession })._client().send('Network.enable', { maxPostDataSize: 1 });
    this.page.on('request', (req) => {
      const url = req.url();
      if (url.startsWith(`${this.origin}/`)) void req.continue();
      else {
        this.blockedRequests.push({ url, blockedBy: 'interception' });
        void req.abort('blockedbyclient');
      }
    });
    // CSP refusals happen inside the renderer and never reach interception: DevTools' issues report them.
    const cdp = await this.page.createCDPSession();
    cdp.on('Audits.issueAdded', ({ issue }) => {
      const csp = issue.details.contentSecurityPolicyIssueDetails;
      if (csp && !csp.isReportOnly)
        this.blockedRequests.push({ url: csp.blockedURL ?? '(inline)', blockedBy: `csp:${csp.violatedDirective}` });
    });
    await cdp.send('Audits.enable');
    this.page.on('console', (msg) => {
      if (msg.type() === 'error') this.consoleErrors.push(msg.text());
    });
    this.page.on('pageerror', (err) => this.consoleErrors.push(String(err)));
  }

  /** Call `window.harness[name](...args)` and validate the reply. */
  async call<S extends z.ZodType>(name: string, args: unknown[], schema: S, timeoutMs = this.timeoutMs): Promise<z.infer<S>> {
    let result: unknown;
    try {
      result = await this.withTimeout(
        name,
        this.page.evaluate((n: string, a: unknown[]) => (window as unknown as PageWindow).harness[n]!(...a), name, args),
        timeoutMs,
      );
    } catch (err) {
      throw await this.blameLostDevice(err);
    }
    const parsed = schema.safeParse(result);
    if (!parsed.success)
      throw new PageCallError(`page reply to ${name} is malformed: ${parsed.error.issues[0]?.message ?? ''}`, 'protocol');
    if (this.faults) await this.withTimeout(`${name} (injected fault)`, this.faults.afterCall(name, this.page));
    return parsed.data;
  }

  /**
   * A lost device surfaces as whatever WebGPU call failed next ("mapAsync ... Device was lost"): ask
   * the page, which heard the loss itself, so the job records it as one, with the page's reason.
   */
  private async blameLostDevice(err: unknown): Promise<unknown> {
    if (!(err instanceof PageCallError) || (err.kind !== 'page-error' && err.kind !== 'device-lost')) return err;
    const lost = await this.withTimeout(
      'deviceLost',
      this.page.evaluate(() => (window as unknown as PageWindow).harness.deviceLost!() as string | null),
      PROBE_MS,
    ).catch(() => null);
    if (!lost && err.kind === 'page-error') return err;
    return new PageCallError(`device lost${lost ? ` (${lost})` : ''}; ${err.message}`, 'device-lost');
  }

  /** Evaluate arbitrary script in the page (tests use it to probe the sandbox). */
  evaluate<Params extends unknown[], Func extends EvaluateFunc<Params>>(fn: Func, ...args: Params): Promise<Awaited<ReturnType<Func>>> {
    return this.withTimeout('evaluate', this.page.evaluate(fn, ...args));
  }

  /** Fail every pending and later call with `reason`, then close the page. */
  async kill(reason: PageCallError): Promise<void> {
    if (!this.killedBy) {
      this.killedBy = reason;
      for (const reject of this.onKill) reject(reason);
    }
    await this.close();
  }

  private async withTimeout<T>(what: string, promise: Promise<T>, ms = this.timeoutMs): Promise<T> {
    // Whichever way this goes, the call's own promise must not surface later as an unhandled rejection.
    promise.catch(() => undefined);
    if (this.killedBy) throw this.killedBy;
    let timer: NodeJS.Timeout | undefined;
    let reject: ((reason: PageCallError) => void) | undefined;
    const stopped = new Promise<never>((_, rej) => {
      reject = rej;
      this.onKill.add(rej);
      timer = setTimeout(() => void this.kill(new PageCallError(`timeout: page call ${what} exceeded ${ms} ms`, 'timeout')), ms);
    });
    try {
      return await Promise.race([promise, stopped]);
    } catch (err) {
      throw this.classify(what, err);
    } finally {
      clearTimeout(timer);
      this.onKill.delete(reject!);
    }
  }

  private classify(what: string, err: unknown): PageCallError {
    if (err instanceof PageCallError) return err;
    const message = err instanceof Error ? err.message : String(err);
    if (/device (was )?lost/i.test(message)) return new PageCallError(`page call ${what} failed: ${message}`, 'device-lost');
    // Whatever puppeteer's wording, a call that failed while the browser is gone failed because of it.
    if (
      !this.page.browser().connected ||
      /Target closed|Target crashed|Session closed|detached|Connection closed|browser has disconnected/i.test(message)
    ) {
      return new PageCallError(`browser gone during page call ${what}: ${message}`, 'browser-gone');
    }
    return new PageCallError(`page call ${what} failed: ${message}`, 'page-error');
  }

  /**
   * Close the page, waiting at most PAGE_CLOSE_MS: a renderer that ignores even that is left to the
   * browser recycle that follows a timeout.
   */
  async close(): Promise<void> {
    if (this.page.isClosed()) return;
    let timer: NodeJS.Timeout | undefined;
    const late = new Promise<void>((resolve) => (timer = setTimeout(resolve, PAGE_CLOSE_MS)));
    await Promise.race([this.page.close().catch(() => undefined), late]);
    clearTimeout(timer);
  }
}
