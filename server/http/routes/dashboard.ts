import type { FastifyPluginAsyncZod } from 'fastify-type-provider-zod';
import { z } from 'zod';
import { readBundleFile } from '../../bundle/bundle-file.js';
import { type BundleContents, readBundle } from '../../bundle/read-bundle.js';
import { readStoredTexels } from '../../bundle/render-target-files.js';
import { loadLedgers } from '../../claims/claims-ledgers.js';
import { bundlePage } from '../../dashboard/bundle-page.js';
import { comparePage } from '../../dashboard/compare-page.js';
import { coveragePage } from '../../dashboard/coverage-page.js';
import { overviewPage } from '../../dashboard/overview-page.js';
import { workloadPage } from '../../dashboard/workload-page.js';
import { errorHeatmap } from '../../image/error-metrics.js';
import { heatmapPng } from '../../image/heatmap-png.js';
import type { AppDeps } from '../app-deps.js';

export const dashboardRoutes: FastifyPluginAsyncZod<AppDeps> = async (app, { index, queue }) => {
  // Trends show each workload's last 20 runs.
  const HISTORY = 20;
  const ledgers = await loadLedgers();
  const filter = z.object({
    skill: z.string().max(80).optional(),
    verdict: z.string().max(40).optional(),
    adapter: z.string().max(40).optional(),
  });
  app.get('/', { schema: { hide: true, querystring: filter } }, async (req, reply) => {
    const histories = index.workloadHistories(HISTORY);
    const baselines = index.baselines();
    const f = Object.fromEntries(Object.entries(req.query).filter(([, v]) => v)) as typeof req.query;
    return reply.type('text/html; charset=utf-8').send(
      overviewPage(
        histories,
        baselines,
        f,
        await queue.workers(),
        ledgers.map((l) => l.skill),
      ),
    );
  });

  app.get('/coverage/:skill', { schema: { hide: true, params: z.object({ skill: z.string().max(80) }) } }, async (req, reply) => {
    const ledger = ledgers.find((l) => l.skill === req.params.skill);
    if (!ledger) return reply.code(404).type('text/plain').send(`no claims ledger for skill ${req.params.skill}`);
    const latest = new Map(index.workloadHistories(1).map((h) => [h[0]!.workloadId, h[0]!]));
    return reply.type('text/html; charset=utf-8').send(coveragePage(ledger, latest));
  });

  app.get('/workloads/:id', { schema: { hide: true, params: z.object({ id: z.string().max(160) }) } }, async (req, reply) => {
    const history = index.bundles({ workloadId: req.params.id });
    if (history.length === 0) return reply.code(404).type('text/plain').send(`no bundles of workload ${req.params.id}`);
    return reply.type('text/html; charset=utf-8').send(workloadPage(req.params.id, history));
  });

  app.get(
    '/compare',
    { schema: { hide: true, querystring: z.object({ a: z.string().max(160), b: z.string().max(160) }) } },
    async (req, reply) => {
      const [a, b] = [index.bundle(req.query.a), index.bundle(req.query.b)];
      if (!a || !b)
        return reply
          .code(404)
          .type('text/plain')
          .send(`no bundle ${a ? req.query.b : req.query.a}`);
      // Listing images needs the envelope only; each bundle's own page re-hashes its files.
      const finals = async (s: typeof a) => {
        const envelope = await readBundleFile(index.bundleDir(s.id), 'evidence-manifest.json');
        // The arms' own final images, not extremes (x-*), sweep variants (vNN) or the reference.
        return envelope.images
          .filter(
            (img) =>
              (img.role === 'final-hdr' || img.role === 'final-hdr-no-bloom') && !/^images\/(x-|v\d\d\.|reference\.|sweep-)/.test(img.path),
          )
          .map((img) => img.path)
          .slice(0, 4);
      };
      return reply.type('text/html; charset=utf-8').send(comparePage(a, b, { a: await finals(a), b: await finals(b) }));
    },
  );

  // Per-pixel |B - A| of one readback both bundles hold, from their linear readbacks (not the previews).
  app.get(
    '/compare/heatmap.png',
    {
      schema: {
        hide: true,
        querystring: z.object({ a: z.string().max(160), b: z.string().max(160), view: z.string().regex(/^[a-z0-9-]+\.[a-z0-9-]+$/) }),
      },
    },
    async (req, reply) => {
      const load = async (id: string) => {
        const s = index.bundle(id);
        if (!s) return undefined;
        const dir = index.bundleDir(s.id);
        const targets = await readBundleFile(dir, 'render-targets.json');
        const t = targets.targets.find((x) => x.name === req.query.view);
        if (!t) return undefined;
        return readStoredTexels(dir, t);
      };
      const [a, b] = await Promise.all([load(req.query.a), load(req.query.b)]);
      if (!a || !b) return reply.code(404).type('text/plain').send(`both bundles need a readback ${req.query.view}`);
      if (a.width !== b.width || a.height !== b.height)
        return reply.code(409).type('text/plain').send(`${req.query.view} is ${a.width}x${a.height} in A and ${b.width}x${b.height} in B`);
      const { png, max } = await heatmapPng(errorHeatmap(a, b));
      return reply.type('image/png').header('x-heatmap-max', String(max)).send(png);
    },
  );

  app.get('/bundles/:id', { schema: { hide: true, params: z.object({ id: z.string() }) } }, async (req, reply) => {
    const summary = index.bundle(req.params.id);
    if (!summary) return reply.code(404).type('text/plain').send(`no bundle ${req.params.id}`);
    let b: BundleContents;
    try {
      b = await readBundle(index.bundleDir(summary.id));
    } catch (err) {
      return reply
        .code(500)
        .type('text/plain')
        .send(`bundle ${summary.id} is unreadable: ${(err as Error).message}`);
    }
    const html = bundlePage({ ...b, summary, baseline: index.baselineOf(summary.workloadId), producer: b.session.producer });
    return reply.type('text/html; charset=utf-8').send(html);
  });
};
