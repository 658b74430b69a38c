import { readFile } from 'node:fs/promises';
import path from 'node:path';
import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { z } from 'zod';
import { ApiError, BundleDetail, BundleSummary } from '../../../schemas/api.js';
import { verifyBundle } from '../../bundle/verify-bundle.js';
import type { AppDeps } from '../app.js';

const BundleId = z.string().regex(/^[A-Za-z0-9][A-Za-z0-9._:-]{0,159}$/);
const MEDIA: Record<string, string> = { '.json': 'application/json', '.png': 'image/png', '.bin': 'application/octet-stream' };

export const bundleRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { store }) => {
  app.get(
    '/v1/bundles',
    { schema: { summary: 'Bundle index, newest first', querystring: z.object({ workload: z.string().optional() }), response: { 200: z.array(BundleSummary) } } },
    async (req) => store.bundles({ workloadId: req.query.workload }),
  );

  app.get(
    '/v1/bundles/:id',
    { schema: { summary: 'A bundle, re-verified on every read', params: z.object({ id: BundleId }), response: { 200: BundleDetail, 404: ApiError } } },
    async (req, reply) => {
      const summary = store.bundle(req.params.id);
      if (!summary) return reply.code(404).send({ error: `no bundle ${req.params.id}` });
      const check = await verifyBundle(store.bundleDir(summary.id));
      return { summary, integrity: { ok: check.ok, problems: check.problems }, files: ['evidence-manifest.json', ...(check.envelope?.files.filter((f) => f.status === 'captured').map((f) => f.path) ?? [])] };
    },
  );

  app.get(
    '/v1/bundles/:id/files/*',
    { schema: { summary: 'A file the bundle envelope lists', params: z.object({ id: BundleId, '*': z.string() }) } },
    async (req, reply) => {
      const summary = store.bundle(req.params.id);
      if (!summary) return reply.code(404).send({ error: `no bundle ${req.params.id}` });
      const dir = store.bundleDir(summary.id);
      const wanted = req.params['*'];
      // Only paths the envelope lists are served: nothing else under the data folder is reachable.
      const envelope = JSON.parse(await readFile(path.join(dir, 'evidence-manifest.json'), 'utf8')) as { files: { path: string; status: string }[] };
      const listed = wanted === 'evidence-manifest.json' || envelope.files.some((f) => f.path === wanted && f.status === 'captured');
      if (!listed) return reply.code(404).send({ error: `bundle ${summary.id} lists no file ${wanted}` });
      return reply.type(MEDIA[path.extname(wanted)] ?? 'application/octet-stream').send(await readFile(path.join(dir, wanted)));
    },
  );
};
