import type { Logger } from 'pino';
import type { ServiceConfig } from '../config.js';
import type { JobQueue } from '../queue/job-queue.js';
import type { RenderRuntime } from '../run/render-runtime.js';
import type { BundleIndex } from '../store/bundle-index.js';
import type { WorkerLoop } from '../worker/worker-loop.js';

/** What the HTTP app is built from: the app and each of its routes take these. */
export type HttpConfig = Pick<
  ServiceConfig,
  'token' | 'readToken' | 'rateLimitPerMinute' | 'maxEventLoopDelayMs' | 'maxRssBytes' | 'requestTimeoutMs' | 'allowModules'
>;

export interface AppDeps {
  index: BundleIndex;
  queue: JobQueue;
  runtime: RenderRuntime;
  /** This process's render worker, if it has one. */
  worker: WorkerLoop | undefined;
  logger: Logger;
  http: HttpConfig;
}
