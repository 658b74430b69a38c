import { randomUUID } from 'node:crypto';
import { mkdir, readFile, rename, rm } from 'node:fs/promises';
import path from 'node:path';
import type { Readable } from 'node:stream';
import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { z } from 'zod';
import { ApiError, BundleDetail, BundleRefused, BundleSummary, BundleUploaded } from '../../../schemas/api.js';
import type { BundleFile } from '../../../schemas/bundle-layout.js';
import { ArchiveRefused, archivedFiles, bundleArchive, ENVELOPE, filesUnder, unpackBundleArchive } from '../../bundle/bundle-archive.js';
import { BundleFileError, readBundleFile } from '../../bundle/bundle-file.js';
import { summarizeBundleContents } from '../../bundle/bundle-summary.js';
import { resolveInside } from '../../bundle/confined-path.js';
import { sha256 } from '../../bundle/digest.js';
import { readBundle } from '../../bundle/read-bundle.js';
import { verifyBundle } from '../../bundle/verify-bundle.js';
import type { AppDeps } from '../app-deps.js';

const BundleId = z.string().regex(/^[A-Za-z0-9][A-Za-z0-9._:-]{0,159}$/);
const MEDIA: Record<string, string> = { '.json': 'application/json', '.png': 'image/png', '.bin': 'application/octet-stream' };
/** An uploaded archive: its compressed size, what it may unpack to, and how many entries it may hold. */
const UPLOAD_LIMITS = { maxBytes: 256 * 1024 * 1024, maxUnpackedBytes: 1024 * 1024 * 1024, maxEntries: 20_000 };

export const bundleRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { index }) => {
  app.get(
    '/v1/bundles',
    {
      schema: {
        summary: 'Bundle index, newest first',
        querystring: z.object({ workload: z.string().optional() }),
        response: { 200: z.array(BundleSummary) },
      },
    },
    async (req) => index.bundles({ workloadId: req.query.workload }),
  );

  app.get(
    '/v1/bundles/:id',
    {
      schema: {
        summary: 'A bundle, re-verified on every read',
        params: z.object({ id: BundleId }),
        response: { 200: BundleDetail, 404: ApiError },
      },
    },
    async (req, reply) => {
      const summary = index.bundle(req.params.id);
      if (!summary) return reply.code(404).send({ error: `no bundle ${req.params.id}` });
      const check = await verifyBundle(index.bundleDir(summary.id));
      const files = [ENVELOPE, ...(check.envelope?.files.filter((f) => f.status === 'captured').map((f) => f.path) ?? [])];
      return { summary, corrupt: !check.ok, integrity: { ok: check.ok, problems: check.problems }, files };
    },
  );

  app.get(
    '/v1/bundles/:id/files/*',
    { schema: { summary: 'A file the bundle envelope lists', params: z.object({ id: BundleId, '*': z.string() }) } },
    async (req, reply) => {
      const summary = index.bundle(req.params.id);
      if (!summary) return reply.code(404).send({ error: `no bundle ${req.params.id}` });
      const dir = index.bundleDir(summary.id);
      const wanted = req.params['*'];
      const refuse = () => reply.code(404).send({ error: `bundle ${summary.id} lists no file ${wanted}` });
      // Two fences: only paths the envelope lists are served, and only where they really lie inside the
      // bundle folder (no `..`, no symlink out): nothing else under the data folder is reachable.
      let envelope: BundleFile<typeof ENVELOPE>;
      try {
        envelope = await readBundleFile(dir, ENVELOPE);
      } catch (err) {
        if (err instanceof BundleFileError) return reply.code(409).send({ error: `bundle ${summary.id} is corrupt: ${err.message}` });
        throw err;
      }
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
      const summary = index.bundle(req.params.id);
      if (!summary) return reply.code(404).send({ error: `no bundle ${req.params.id}` });
      const dir = index.bundleDir(summary.id);
      const check = await verifyBundle(dir);
      if (!check.ok || !check.envelope)
        return reply.code(409).send({ error: `bundle ${summary.id} is corrupt: ${check.problems.join('; ')}` });
      return reply
        .type('application/gzip')
        .header('content-disposition', `attachment; filename="${summary.id}.tar.gz"`)
        .send(bundleArchive(dir, check.envelope));
    },
  );

  // The archive is streamed to disk, never buffered: the parser hands the handler the request stream.
  app.addContentTypeParser(['application/gzip', 'application/x-gzip'], (_req, payload, done) => done(null, payload));
  app.post(
    '/v1/bundles',
    {
      schema: {
        summary:
          'Upload a bundle archive (.tar.gz as GET /v1/bundles/:id/archive gives it, one bundle folder): verified, then indexed; idempotent by bundle id',
        response: {
          200: BundleUploaded,
          201: BundleUploaded,
          400: ApiError,
          409: ApiError,
          413: ApiError,
          415: ApiError,
          422: BundleRefused,
        },
      },
    },
    async (req, reply) => {
      if (!/^application\/(x-)?gzip\b/.test(req.headers['content-type'] ?? ''))
        return reply.code(415).send({ error: 'a bundle upload is a .tar.gz body with content-type application/gzip' });
      const staging = path.join(index.bundlesDir, '.incoming', randomUUID());
      await mkdir(staging, { recursive: true });
      try {
        let folder: string;
        try {
          folder = await unpackBundleArchive(req.body as Readable, staging, UPLOAD_LIMITS);
        } catch (err) {
          if (err instanceof ArchiveRefused)
            return reply.code(err.tooLarge ? 413 : 400).send({ error: `bundle archive refused: ${err.message}` });
          throw err;
        }
        const stagedDir = path.join(staging, folder);
        const refused = (problems: string[]) =>
          reply.code(422).send({ error: `bundle ${folder} refused: ${problems.join('; ')}`, problems });
        let summary: BundleSummary;
        try {
          const b = await readBundle(stagedDir);
          if (!b.integrity.ok) return refused(b.integrity.problems);
          if (b.envelope.bundleId !== folder)
            return refused([`the folder is named ${folder} but its envelope is bundle ${b.envelope.bundleId}`]);
          const listed = new Set(archivedFiles(b.envelope));
          const unlisted = (await filesUnder(stagedDir)).filter((f) => !listed.has(f));
          if (unlisted.length) return refused(unlisted.map((f) => `${f}: not listed in the envelope`));
          summary = summarizeBundleContents(b);
          if (!folder.startsWith(`${summary.workloadId}.`))
            return refused([`bundle ${folder} does not belong to its workload ${summary.workloadId}`]);
        } catch (err) {
          return refused([(err as Error).message]);
        }
        const answer = (code: 200 | 201) =>
          reply
            .code(code)
            .header('location', `/v1/bundles/${encodeURIComponent(folder)}`)
            .send({ bundleId: folder, created: code === 201, location: `/v1/bundles/${encodeURIComponent(folder)}` });
        const target = index.bundleDir(folder);
        const moved = await rename(stagedDir, target).then(
          () => true,
          (err: NodeJS.ErrnoException) => {
            if (err.code === 'ENOTEMPTY' || err.code === 'EEXIST') return false;
            throw err;
          },
        );
        if (!moved) {
          // Already here (an earlier upload, or a worker of this service wrote it): the same envelope changes nothing.
          const envelopeOf = async (dir: string) => sha256(await readFile(path.join(dir, ENVELOPE)));
          if ((await envelopeOf(stagedDir)) !== (await envelopeOf(target).catch(() => '')))
            return reply.code(409).send({ error: `bundle ${folder} already exists with a different envelope` });
        }
        if (index.bundle(folder)) return answer(200);
        index.indexBundle(summary);
        return answer(201);
      } finally {
        await rm(staging, { recursive: true, force: true });
      }
    },
  );
};
