import type { Logger } from 'pino';
import type { ServiceConfig } from '../config.js';
import type { Store } from '../store/store.js';
import { BullmqQueue } from './bullmq-queue.js';
import { queueOptionsFrom, type JobQueue } from './job-queue.js';
import { SqliteQueue } from './sqlite-queue.js';

/**
 * The queue the configuration names: BullMQ when RENDER_EVIDENCE_QUEUE is a Redis URL, else the
 * embedded SQLite queue. `index` is the API tier's store (bundle index); a worker-only process on
 * Redis has none, while the SQLite queue lives in it.
 */
export function openQueue(config: ServiceConfig, log: Logger, index: Store | undefined): JobQueue {
  const options = queueOptionsFrom(config);
  if (config.queueUrl) return new BullmqQueue(config.queueUrl, config.queuePrefix, log, options, index);
  if (!index) throw new Error('the embedded queue lives in the data folder: open its store first');
  return new SqliteQueue(index, log, options);
}
