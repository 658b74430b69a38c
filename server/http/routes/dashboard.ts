import { readFile } from 'node:fs/promises';
import path from 'node:path';
import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { z } from 'zod';
import type { GatesFile, PerformanceEnvelope, SweepResults } from '../../../schemas/bundle-files.js';
import { verifyBundle } from '../../bundle/verify-bundle.js';
import { bundlePage } from '../../dashboard/bundle-page.js';
import { overviewPage } from '../../dashboard/overview-page.js';
import type { AppDeps } from '../app.js';

export const dashboardRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { store }) => {
  app.get('/', { schema: { hide: true } }, async (_req, reply) => reply.type('text/html; charset=utf-8').send(overviewPage(store.bundles())));

  app.get('/bundles/:id', { schema: { hide: true, params: z.object({ id: z.string() }) } }, async (req, reply) => {
    const summary = store.bundle(req.params.id);
    if (!summary) return reply.code(404).type('text/plain').send(`no bundle ${req.params.id}`);
    const dir = store.bundleDir(summary.id);
    const integrity = await verifyBundle(dir);
    if (!integrity.envelope) return reply.code(500).type('text/plain').send(`bundle ${summary.id} is unreadable: ${integrity.problems.join('; ')}`);
    const read = async <T>(file: string) => JSON.parse(await readFile(path.join(dir, file), 'utf8')) as T;
    const hasSweep = integrity.envelope.files.some((f) => f.path === 'sweep-results.json');
    const html = bundlePage({
      summary,
      envelope: integrity.envelope,
      gates: await read<GatesFile>('gates.json'),
      performance: await read<PerformanceEnvelope>('performance-envelope.json'),
      sweep: hasSweep ? await read<SweepResults>('sweep-results.json') : null,
      integrity: { ok: integrity.ok, problems: integrity.problems },
    });
    return reply.type('text/html; charset=utf-8').send(html);
  });
};
