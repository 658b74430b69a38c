import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { z } from 'zod';
import { ApiError, JobStatus } from '../../../schemas/api.js';
import type { AppDeps } from '../app.js';

export const jobRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { store }) => {
  app.get('/v1/jobs', { schema: { summary: 'Recent jobs', response: { 200: z.array(JobStatus) } } }, async () => store.jobs());
  app.get(
    '/v1/jobs/:id',
    { schema: { summary: 'One job: state, progress, error', params: z.object({ id: z.string().uuid() }), response: { 200: JobStatus, 404: ApiError } } },
    async (req, reply) => {
      const job = store.job(req.params.id);
      return job ? job : reply.code(404).send({ error: `no job ${req.params.id}` });
    },
  );
};
