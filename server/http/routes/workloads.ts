import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { z } from 'zod';
import { Accepted, ApiError } from '../../../schemas/api.js';
import { WorkloadManifest } from '../../../schemas/manifest.js';
import { resolutionProblem } from '../../run/adapter-fit.js';
import type { AppDeps } from '../app-deps.js';
import { manifestFromArchive, moduleRefusal, resolveBaselineGoldens } from '../workload-upload.js';

/** Printable ASCII without spaces, as the IETF Idempotency-Key draft's examples use. */
const IdempotencyKey = z
  .string()
  .min(1)
  .max(255)
  .regex(/^[\x21-\x7e]+$/, 'printable ASCII without spaces');

/** Retry-After when no job has finished yet to tell how long one takes. */
const FALLBACK_JOB_SECONDS = 10;

export const workloadRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { queue, http, index }) => {
  // A workload archive reaches the handler as its stream; the hook below turns it into the manifest it holds.
  app.addContentTypeParser(['application/gzip', 'application/x-gzip'], (_req, payload, done) => done(null, payload));
  app.post(
    '/v1/workloads',
    {
      schema: {
        summary: 'Queue a workload manifest for measurement',
        description:
          'An Idempotency-Key header makes a retried POST return the job the first one created; the same key with a different body is refused with 422. A full queue answers 429 with Retry-After. A workload with its own module is a .tar.gz (content-type application/gzip) of manifest.json and the files beside it, accepted only where RENDER_EVIDENCE_ALLOW_MODULES=1 (else 403).',
        security: [{ bearer: [] }],
        headers: z.looseObject({ authorization: z.string().optional(), 'idempotency-key': IdempotencyKey.optional() }),
        body: WorkloadManifest,
        response: { 202: Accepted, 400: ApiError, 401: ApiError, 403: ApiError, 413: ApiError, 422: ApiError, 429: ApiError },
      },
      preValidation: async (req, reply) => {
        const archive = /^application\/(x-)?gzip\b/.test(req.headers['content-type'] ?? '');
        const refused = archive ? await manifestFromArchive(req, http.allowModules) : moduleRefusal(req.body, http.allowModules);
        if (refused) return reply.code(refused.status).send(refused.body);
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
      const manifest = await resolveBaselineGoldens(req.body, index);
      if ('status' in manifest) return reply.code(manifest.status).send(manifest.body);
      const key = req.headers['idempotency-key'];
      const submitted = await queue.submit(manifest, key);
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
            .send({
              error: `queue is full: ${submitted.depth} jobs queued or running (cap ${queue.options.queueCap}); retry after ${seconds} s`,
            });
        }
      }
    },
  );
};
