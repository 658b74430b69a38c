import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { Health } from '../../../schemas/api.js';
import { QueueUnavailableError } from '../../queue/job-queue.js';
import type { AppDeps } from '../app-deps.js';

export const healthRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { index, runtime, queue, worker }) => {
  app.get('/healthz', { schema: { summary: 'Browser, adapter, queue and worker state', response: { 200: Health } } }, async () => {
    const browser = runtime.status();
    const latest = index.bundles({ limit: 1 })[0];
    // An unreachable queue makes the service degraded, not its health check fail.
    const reached = await Promise.all([queue.counts(), queue.workers()]).catch((err: unknown) => {
      if (err instanceof QueueUnavailableError) return undefined;
      throw err;
    });
    return {
      status: (browser.launched && !browser.connected) || !reached ? ('degraded' as const) : ('ok' as const),
      browser,
      adapter: latest ? { seen: true, adapterClass: latest.adapterClass, description: latest.adapter } : { seen: false },
      queue: {
        backend: queue.backend,
        reachable: reached !== undefined,
        queued: reached?.[0].queued ?? null,
        running: reached?.[0].running ?? null,
        cap: queue.options.queueCap,
      },
      worker: worker ? { id: worker.id, state: worker.state } : null,
      liveWorkers: reached?.[1].length ?? null,
    };
  });
};
