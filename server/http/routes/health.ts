import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { Health } from '../../../schemas/api.js';
import type { AppDeps } from '../app.js';

export const healthRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { store, runtime, queue }) => {
  app.get('/healthz', { schema: { summary: 'Browser, adapter and queue state', response: { 200: Health } } }, async () => {
    const browser = runtime.status();
    const latest = store.bundles({ limit: 1 })[0];
    return {
      status: browser.launched && !browser.connected ? ('degraded' as const) : ('ok' as const),
      browser,
      adapter: latest ? { seen: true, adapterClass: latest.adapterClass, description: latest.adapter } : { seen: false },
      queue: { queued: store.countByState('queued'), running: store.countByState('running'), cap: queue.options.queueCap, paused: queue.isPaused },
    };
  });
};
