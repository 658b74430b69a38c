import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { z } from 'zod';
import { Accepted, ApiError } from '../../../schemas/api.js';
import { WorkloadManifest } from '../../../schemas/manifest.js';
import { resolutionProblem } from '../../run/adapter-fit.js';
import type { AppDeps } from '../app-deps.js';

/** Printable ASCII without spaces, as the IETF Idempotency-Key draft's examples use. */
const IdempotencyKey = z.string().min(1).max(255).regex(/^[\x21-\x7e]+$/, 'printable ASCII without spaces');

/** Retry-After when no job has finished yet to tell how long one takes. */
const FALLBACK_JOB_SECONDS = 10;

export const workloadRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { queue }) => {
  app.post(
    '/v1/workloads',
    {
      schema: {
        summary: 'Queue a workload manifest for measurement',
        description:
          'An Idempotency-Key header makes a retried POST return the job the first one created; the same key with a different body is refused with 422. A full queue answers 429 with Retry-After.',
        security: [{ bearer: [] }],
        headers: z.looseObject({ authorization: z.string().optional(), 'idempotency-key': IdempotencyKey.optional() }),
        body: WorkloadManifest,
        response: { 202: Accepted, 400: ApiError, 401: ApiError, 422: ApiError, 429: ApiError },
      },
    },
    async (req, reply) => {
      // Refused now when no live worker's adapter could hold the targets; with no worker known yet it is checked at run time.
      const dims = (await queue.workers()).map((w) => w.capabilities.maxTextureDimension2D);
      const problem = dims.length === 0 ? undefined : resolutionProblem(req.body, Math.max(...dims));
      if (problem) {
        const path = problem.path.join('.');
        return reply.code(400).send({ error: `invalid body: ${path}: ${problem.message}`, issues: [{ path, message: problem.message }] });
      }
      const key = req.headers['idempotency-key'];
      const submitted = await queue.submit(req.body, key);
      switch (submitted.outcome) {
        case 'created':
        case 'replayed': {
          const { job } = submitted;
          const location = `/v1/jobs/${job.id}`;
          if (submitted.outcome === 'replayed') reply.header('idempotent-replayed', 'true');
          return reply.code(202).header('location', location).send({ jobId: job.id, state: job.state, location });
        }
        case 'key-conflict':
          return reply.code(422).send({
            error: `Idempotency-Key ${JSON.stringify(key)} was already used for job ${submitted.job.id} with a different body; use a new key for a different manifest`,
            issues: [{ path: 'idempotency-key', message: 'reused with a different body' }],
          });
        case 'full': {
          const seconds = Math.max(1, Math.ceil((await queue.typicalJobSeconds()) ?? FALLBACK_JOB_SECONDS));
          return reply
            .code(429)
            .header('retry-after', seconds)
            .send({ error: `queue is full: ${submitted.depth} jobs queued or running (cap ${queue.options.queueCap}); retry after ${seconds} s` });
        }
      }
    },
  );
};
