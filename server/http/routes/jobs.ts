import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { z } from 'zod';
import { ApiError, JobStatus } from '../../../schemas/api.js';
import { explainWaiting } from '../../lanes.js';
import type { AppDeps } from '../app-deps.js';

const JobParams = z.object({ id: z.string().uuid() });

export const jobRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { queue }) => {
  app.get('/v1/jobs', { schema: { summary: 'Recent jobs', response: { 200: z.array(JobStatus) } } }, async () =>
    explainWaiting(await queue.jobs(), await queue.workers()),
  );
  app.get(
    '/v1/jobs/:id',
    {
      schema: {
        summary: 'One job: state, progress, error',
        description: 'A queued job that no live worker can take (its manifest requires an adapter none has) says so in its message.',
        params: JobParams,
        response: { 200: JobStatus, 404: ApiError },
      },
    },
    async (req, reply) => {
      const job = await queue.job(req.params.id);
      return job ? explainWaiting([job], await queue.workers())[0]! : reply.code(404).send({ error: `no job ${req.params.id}` });
    },
  );
  app.delete(
    '/v1/jobs/:id',
    {
      schema: {
        summary: 'Cancel a queued or running job',
        description: 'A running job has its page closed and writes no bundle. A finished job is answered 409.',
        security: [{ bearer: [] }],
        params: JobParams,
        response: { 200: JobStatus, 401: ApiError, 404: ApiError, 409: ApiError },
      },
    },
    async (req, reply) => {
      const cancelled = await queue.cancel(req.params.id);
      if (cancelled.outcome === 'missing') return reply.code(404).send({ error: `no job ${req.params.id}` });
      if (cancelled.outcome === 'finished')
        return reply.code(409).send({ error: `job ${req.params.id} already ${cancelled.job.state}: nothing to cancel` });
      return cancelled.job;
    },
  );
};
