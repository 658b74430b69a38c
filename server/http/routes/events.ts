import type { ServerResponse } from 'node:http';
import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import type { JobStatus, WorkerInfo } from '../../../schemas/api.js';
import { explainWaiting } from '../../lanes.js';
import type { AppDeps } from '../app-deps.js';

/** How often a stream re-reads the live workers, to say why a queued job waits. */
const WORKERS_REFRESH_MS = 2000;
/**
 * Events a client has not read yet, in bytes, past which its stream is closed: a reader that stopped
 * reading would otherwise make the service buffer every later event for it. It reconnects (EventSource
 * does) and is sent the open jobs again.
 */
export const MAX_UNREAD_EVENT_BYTES = 1024 * 1024;

/** Server-sent job events for the live dashboard: the queued and running jobs on connect, then every change. */
export const eventRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { queue }) => {
  const streams = new Set<ServerResponse>();
  // One re-read of the workers for every open stream, however many clients there are.
  let workers: WorkerInfo[] = [];
  let refresh: NodeJS.Timeout | undefined;
  let firstRead: Promise<unknown> = Promise.resolve();
  const refreshWorkers = () =>
    queue.workers().then(
      (w) => (workers = w),
      () => undefined,
    );
  // Streams never end on their own: closing the service ends them, or it would wait on them forever.
  app.addHook('preClose', async () => {
    clearInterval(refresh);
    for (const s of streams) s.end();
  });

  app.get('/v1/events', { schema: { summary: 'Job changes as server-sent events (event: job, data: JobStatus)' } }, async (req, reply) => {
    const open = (await queue.jobs()).filter((j) => j.state === 'queued' || j.state === 'running');
    if (!refresh) {
      refresh = setInterval(() => void refreshWorkers(), WORKERS_REFRESH_MS);
      refresh.unref();
      firstRead = refreshWorkers();
    }
    await firstRead;
    reply.hijack();
    const res = reply.raw;
    res.writeHead(200, { 'content-type': 'text/event-stream', 'cache-control': 'no-cache', connection: 'keep-alive' });
    // The client learns at once that its stream is open, not with the first event.
    res.flushHeaders();
    streams.add(res);
    const write = (text: string) => {
      if (res.writableLength > MAX_UNREAD_EVENT_BYTES) {
        req.log.warn({ unread: res.writableLength }, 'event stream client stopped reading: closing its stream');
        res.destroy();
        return;
      }
      res.write(text);
    };
    const send = (job: JobStatus) => write(`event: job\ndata: ${JSON.stringify(explainWaiting([job], workers)[0])}\n\n`);
    for (const job of open) send(job);
    const unsubscribe = queue.onChange(send);
    // A comment line now and then keeps proxies from closing an idle stream.
    const keepAlive = setInterval(() => write(': keep-alive\n\n'), 15_000);
    res.on('close', () => {
      streams.delete(res);
      clearInterval(keepAlive);
      unsubscribe();
      if (streams.size === 0) {
        clearInterval(refresh);
        refresh = undefined;
      }
    });
  });
};
