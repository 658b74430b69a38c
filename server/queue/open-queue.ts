import type { Logger } from 'pino';
import type { ServiceConfig } from '../config.js';
import type { Store } from '../store/store.js';
import { type JobQueue, queueOptionsFrom } from './job-queue.js';
import { SqliteQueue } from './sqlite-queue.js';

/**
 * The queue the configuration names: BullMQ when RENDER_EVIDENCE_QUEUE is a Redis URL, else the
 * embedded SQLite queue. `store` is the data folder's: on Redis the API tier indexes bundles into it
 * (a worker-only process has none), while the SQLite queue is its job table. BullMQ and ioredis are
 * imported only for a Redis queue: otherwise they added 0.14-0.18 CPU-s to every process start.
 */
export async function openQueue(config: ServiceConfig, log: Logger, store: Store | undefined): Promise<JobQueue> {
  const options = queueOptionsFrom(config);
  if (config.queueUrl) {
    const { BullmqQueue } = await import('./bullmq-queue.js');
    return new BullmqQueue(config.queueUrl, config.queuePrefix, log, options, store?.index);
  }
  if (!store) throw new Error('the embedded queue lives in the data folder: open its store first');
  return new SqliteQueue(store.jobs, log, options);
}
