import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import type { JobStatus, WorkerInfo } from '../../../schemas/api.js';
import { explainWaiting } from '../../queue/lanes.js';
import type { AppDeps } from '../app.js';

/** How often a stream re-reads the live workers, to say why a queued job waits. */
const WORKERS_REFRESH_MS = 2000;

/** Server-sent job events for the live dashboard: the queued and running jobs on connect, then every change. */
export const eventRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { queue }) => {
  app.get('/v1/events', { schema: { summary: 'Job changes as server-sent events (event: job, data: JobStatus)' } }, async (req, reply) => {
    const open = (await queue.jobs()).filter((j) => j.state === 'queued' || j.state === 'running');
    let workers: WorkerInfo[] = await queue.workers();
    reply.hijack();
    reply.raw.writeHead(200, { 'content-type': 'text/event-stream', 'cache-control': 'no-cache', connection: 'keep-alive' });
    const send = (job: JobStatus) => reply.raw.write(`event: job\ndata: ${JSON.stringify(explainWaiting([job], workers)[0])}\n\n`);
    for (const job of open) send(job);
    const unsubscribe = queue.onChange(send);
    const refresh = setInterval(() => void queue.workers().then((w) => (workers = w), () => undefined), WORKERS_REFRESH_MS);
    // A comment line now and then keeps proxies from closing an idle stream.
    const keepAlive = setInterval(() => reply.raw.write(': keep-alive\n\n'), 15_000);
    req.raw.on('close', () => {
      clearInterval(keepAlive);
      clearInterval(refresh);
      unsubscribe();
    });
  });
};
