import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { Health } from '../../../schemas/api.js';
import type { AppDeps } from '../app.js';

export const healthRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { store, runtime, queue, worker }) => {
  app.get('/healthz', { schema: { summary: 'Browser, adapter, queue and worker state', response: { 200: Health } } }, async () => {
    const browser = runtime.status();
    const latest = store.bundles({ limit: 1 })[0];
    const [counts, workers] = await Promise.all([queue.counts(), queue.workers()]);
    return {
      status: browser.launched && !browser.connected ? ('degraded' as const) : ('ok' as const),
      browser,
      adapter: latest ? { seen: true, adapterClass: latest.adapterClass, description: latest.adapter } : { seen: false },
      queue: { backend: queue.backend, ...counts, cap: queue.options.queueCap },
      worker: worker ? { id: worker.id, state: worker.state } : null,
      liveWorkers: workers.length,
    };
  });
};
