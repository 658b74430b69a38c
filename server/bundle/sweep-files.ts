import type { SweepResults } from '../../schemas/bundle-files.js';
import type { ImageEntry } from '../../schemas/evidence-manifest.js';
import { HEATMAP_METHOD, heatmapPng } from '../image/heatmap-png.js';
import type { SweepOutcome } from '../metrics/sweep-metrics.js';
import { digestOf, sha256 } from './digest.js';
import { num } from './labels.js';
import { paretoPng, paretoSvg } from './pareto-plot.js';
import type { BundleFile } from './render-target-files.js';

const params = (p: Record<string, string | number | boolean>, source: string) =>
  Object.fromEntries(
    Object.entries(p).map(([k, v]) => [
      k,
      typeof v === 'number' ? num(v, k.startsWith('features.') ? 'toggle' : 'parameter', 'Authored', source) : v,
    ]),
  );

/** sweep-results.json, the Pareto plot (SVG, and a PNG the envelope lists), and each variant's error heat map. */
export async function sweepFiles(
  header: { schemaVersion: 2; bundleId: string },
  s: SweepOutcome,
): Promise<{ results: SweepResults; files: BundleFile[]; images: ImageEntry[] }> {
  const dominated = new Map(s.split.dominated.map((d) => [d.name, d.dominatedBy]));
  const results: SweepResults = {
    ...header,
    errorMetric: s.sweep.error.metric,
    view: s.sweep.error.view,
    reference: {
      arm: 'reference',
      supersample: num(s.sweep.reference.supersample, 'x per axis', 'Authored', 'manifest sweep.reference.supersample'),
      cacheKey: s.reference.key as SweepResults['reference']['cacheKey'],
      cacheHit: s.reference.hit,
      params: params(s.sweep.reference.params, 'manifest sweep.reference.params'),
    },
    variants: s.variants.map((v) => ({
      name: v.name,
      params: params(v.params, 'manifest sweep.parameters'),
      ...(v.cost ? { cost: v.cost } : {}),
      ...(v.error ? { error: v.error } : {}),
      paretoOptimal: s.split.optimal.includes(v.name),
      dominatedBy: dominated.get(v.name) ?? [],
    })),
    recommendation: {
      ...(s.sweep.budget?.maxError !== undefined
        ? {
            maxError: num(
              s.sweep.budget.maxError,
              s.variants.find((v) => v.error)?.error?.unit ?? 'error',
              'Gated',
              'manifest sweep.budget.maxError',
            ),
          }
        : {}),
      ...(s.sweep.budget?.maxCostMs !== undefined
        ? { maxCostMs: num(s.sweep.budget.maxCostMs, 'ms', 'Gated', 'manifest sweep.budget.maxCostMs') }
        : {}),
      variant: s.recommendation.variant,
      reason: s.recommendation.reason,
    },
  };
  const svg = Buffer.from(paretoSvg(s));
  const png = await paretoPng(svg.toString());
  const image: ImageEntry = {
    path: 'images/pareto.png',
    status: 'captured',
    kind: 'derived-image',
    role: 'sweep.pareto',
    mediaType: 'image/png',
    sha256: sha256(png),
    byteLength: png.byteLength,
    derivation: {
      method: 'cost (paired GPU delta) against error with CIs, Pareto front joined',
      implementation: 'server/bundle/pareto-plot.ts',
      parametersDigest: digestOf({ metric: s.sweep.error.metric, view: s.sweep.error.view }),
    },
    sourceCaptures: ['sweep-results.json'],
  };
  const files: BundleFile[] = [
    { path: 'images/pareto.svg', kind: 'binary-artifact', body: svg },
    { path: 'images/pareto.png', kind: 'binary-artifact', body: png },
  ];
  const images = [image];
  for (const v of s.variants) {
    if (!v.errorMap) continue;
    const heat = await heatmapPng(v.errorMap);
    const path = `images/${v.name}.error-heatmap.png`;
    files.push({ path, kind: 'binary-artifact', body: heat.png });
    images.push({
      path,
      status: 'captured',
      kind: 'derived-image',
      role: 'sweep.error-heatmap',
      mediaType: 'image/png',
      sha256: sha256(heat.png),
      byteLength: heat.png.byteLength,
      derivation: {
        method: `${s.sweep.error.metric} per pixel of ${v.name}.${s.sweep.error.view} against the reference; ${HEATMAP_METHOD} (${heat.max.toPrecision(4)})`,
        implementation: 'server/image/heatmap-png.ts',
        parametersDigest: digestOf({ metric: s.sweep.error.metric, view: s.sweep.error.view, variant: v.name }),
      },
      sourceCaptures: ['sweep-results.json'],
    });
  }
  return { results, files, images };
}
