import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { z } from 'zod';
import { Accepted, ApiError } from '../../../schemas/api.js';
import { WorkloadManifest } from '../../../schemas/manifest.js';
import type { AppDeps } from '../app.js';

export const workloadRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, deps) => {
  app.post(
    '/v1/workloads',
    {
      schema: {
        summary: 'Queue a workload manifest for measurement',
        headers: z.object({ authorization: z.string().optional() }),
        body: WorkloadManifest,
        response: { 202: Accepted, 400: ApiError, 401: ApiError },
      },
    },
    async (req, reply) => {
      if (deps.token && req.headers.authorization !== `Bearer ${deps.token}`) {
        return reply.code(401).header('www-authenticate', 'Bearer').send({ error: 'a bearer token is required for write routes' });
      }
      const job = deps.queue.submit(req.body);
      const location = `/v1/jobs/${job.id}`;
      return reply.code(202).header('location', location).send({ jobId: job.id, state: job.state, location });
    },
  );
};
