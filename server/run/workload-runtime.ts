import type { z } from 'zod';
import type { RuntimeKind } from '../../schemas/bundle-files.js';
import type { BlockedRequest, PageCallError } from '../browser/page-session.js';
import type { HarnessServer } from '../harness/harness-server.js';

/** One renderer page: the page protocol's calls, each validated and under a timeout. */
export interface RenderSession {
  readonly blockedRequests: BlockedRequest[];
  call<S extends z.ZodType>(name: string, args: unknown[], schema: S, timeoutMs?: number): Promise<z.infer<S>>;
  /** Fail every pending and later call with `reason`, then end the page. */
  kill(reason: PageCallError): Promise<void>;
  close(): Promise<void>;
}

/** Where a page's readbacks arrive as bytes. */
export type ReadbackIngest = Pick<HarnessServer, 'openIngest'>;

/** What a bundle says about the program that ran the page. */
export interface RuntimeDriver {
  readonly runtime: RuntimeKind;
  readonly version: string;
  readonly flags: string[];
  readonly automationSurface: string;
  openSession(ingest: ReadbackIngest): Promise<RenderSession>;
}

/** What the run code needs from a runtime: a page per job, restarted when a job left it in doubt. */
export interface WorkloadRuntime {
  /** Browsers (or other long-lived renderer processes) started so far: a job that raised it paid the launch. */
  readonly launches: number;
  acquire(): Promise<{ harness: ReadbackIngest; driver: RuntimeDriver }>;
  /** A page for a job of graph `kind`, and how it was opened (a warm page of an earlier job of that kind, one opened ahead, a fresh one). */
  page(driver: RuntimeDriver, harness: ReadbackIngest, kind: string): Promise<{ session: RenderSession; opened: string }>;
  /** The job has sampled its last timed frame (what follows is untimed): a runtime may open the next job's page now. */
  timedWorkDone?(driver: RuntimeDriver, harness: ReadbackIngest): void;
  /** After a job: the runtime may keep a page that served a successful job warm, else it is closed. */
  release(session: RenderSession, kind: string, driver: RuntimeDriver, succeeded: boolean): Promise<void>;
  restartBrowser(): Promise<void>;
  close(): Promise<void>;
}
