import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { z } from 'zod';
import { WorkerInfo } from '../../../schemas/api.js';
import type { AppDeps } from '../app-deps.js';

export const workerRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { queue }) => {
  app.get(
    '/v1/workers',
    { schema: { summary: 'Live render workers: adapter, lanes served, state, current job', response: { 200: z.array(WorkerInfo) } } },
    async () => queue.workers(),
  );
};
