import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { z } from 'zod';
import { ApiError, BaselineApproval } from '../../../schemas/api.js';
import type { AppDeps } from '../app-deps.js';

/** The approved baseline of a workload: later runs are shown, and CI-gated, against it. */
export const baselineRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { index }) => {
  const params = z.object({ id: z.string().min(1).max(160) });
  app.post(
    '/v1/workloads/:id/baseline',
    {
      schema: {
        summary: "Approve a bundle as its workload's baseline",
        params,
        body: z.strictObject({ bundleId: z.string().min(1).max(160) }),
        response: { 200: BaselineApproval, 404: ApiError },
      },
    },
    async (req, reply) => {
      if (!index.approveBaseline(req.params.id, req.body.bundleId))
        return reply.code(404).send({ error: `workload ${req.params.id} has no bundle ${req.body.bundleId}` });
      return { workloadId: req.params.id, bundleId: req.body.bundleId };
    },
  );
  app.get(
    '/v1/workloads/:id/baseline',
    { schema: { summary: "A workload's approved baseline bundle", params, response: { 200: BaselineApproval, 404: ApiError } } },
    async (req, reply) => {
      const b = index.baselineOf(req.params.id);
      if (!b) return reply.code(404).send({ error: `workload ${req.params.id} has no approved baseline` });
      return { workloadId: req.params.id, bundleId: b.id };
    },
  );
};
