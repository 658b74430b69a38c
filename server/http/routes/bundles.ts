import { readFile } from 'node:fs/promises';
import * as tar from 'tar';
import path from 'node:path';
import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { z } from 'zod';
import { ApiError, BundleDetail, BundleSummary } from '../../../schemas/api.js';
import { resolveInside } from '../../bundle/confined-path.js';
import { verifyBundle } from '../../bundle/verify-bundle.js';
import type { AppDeps } from '../app.js';

const BundleId = z.string().regex(/^[A-Za-z0-9][A-Za-z0-9._:-]{0,159}$/);
const MEDIA: Record<string, string> = { '.json': 'application/json', '.png': 'image/png', '.bin': 'application/octet-stream' };
const ENVELOPE = 'evidence-manifest.json';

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
      const files = [ENVELOPE, ...(check.envelope?.files.filter((f) => f.status === 'captured').map((f) => f.path) ?? [])];
      return { summary, corrupt: !check.ok, integrity: { ok: check.ok, problems: check.problems }, files };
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
      const refuse = () => reply.code(404).send({ error: `bundle ${summary.id} lists no file ${wanted}` });
      // Two fences: only paths the envelope lists are served, and only where they really lie inside the
      // bundle folder (no `..`, no symlink out): nothing else under the data folder is reachable.
      const envelopeFile = await resolveInside(dir, ENVELOPE);
      if ('refused' in envelopeFile) return refuse();
      const envelope = JSON.parse(await readFile(envelopeFile.file, 'utf8')) as { files: { path: string; status: string }[] };
      const listed = wanted === ENVELOPE || envelope.files.some((f) => f.path === wanted && f.status === 'captured');
      if (!listed) return refuse();
      const located = await resolveInside(dir, wanted);
      if ('refused' in located) return refuse();
      return reply.type(MEDIA[path.extname(wanted)] ?? 'application/octet-stream').send(await readFile(located.file));
    },
  );

  app.get(
    '/v1/bundles/:id/archive',
    { schema: { summary: 'The whole bundle as a .tar.gz, re-verified first (409 when corrupt)', params: z.object({ id: BundleId }) } },
    async (req, reply) => {
      const summary = store.bundle(req.params.id);
      if (!summary) return reply.code(404).send({ error: `no bundle ${req.params.id}` });
      const dir = store.bundleDir(summary.id);
      const check = await verifyBundle(dir);
      if (!check.ok || !check.envelope) return reply.code(409).send({ error: `bundle ${summary.id} is corrupt: ${check.problems.join('; ')}` });
      // Only the files the envelope lists, under one folder named after the bundle.
      const files = [ENVELOPE, ...check.envelope.files.filter((f) => f.status === 'captured').map((f) => f.path)];
      const stream = tar.create({ gzip: true, cwd: path.dirname(dir), portable: true }, files.map((f) => path.join(path.basename(dir), f)));
      return reply.type('application/gzip').header('content-disposition', `attachment; filename="${summary.id}.tar.gz"`).send(stream);
    },
  );
};
