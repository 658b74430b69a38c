import { mkdir, readFile, writeFile } from 'node:fs/promises';
import path from 'node:path';
import { summarizeBundleContents } from '../bundle/bundle-summary.js';
import { readBundle } from '../bundle/read-bundle.js';
import { bundlePage } from '../dashboard/bundle-page.js';
import { html, page } from '../dashboard/html.js';
import type { PageLinks } from '../dashboard/links.js';
import { workloadRows, workloadTable } from '../dashboard/overview-page.js';
import { EXIT_CODE_MEANINGS, type ExitCode } from './exit-codes.js';
import { regressionsOf, type WorkloadOutcome } from './reports.js';

const MEDIA: Record<string, string> = { '.png': 'image/png', '.svg': 'image/svg+xml' };
const pageName = (bundleId: string) => `${bundleId.replace(/[^A-Za-z0-9._-]/g, '_')}.html`;

/** Links between the report's own files; a bundle's images are data URIs, so no page needs a server or the bundle folder. */
function reportLinks(inlined: Map<string, string>): PageLinks {
  return {
    home: 'index.html',
    bundle: pageName,
    workload: () => undefined,
    // Anything not inlined is a file of the bundle folder that sits beside report/ in the run's output.
    file: (id, p) => inlined.get(`${id}/${p}`) ?? `../${encodeURIComponent(id)}/${p}`,
    archive: () => undefined,
    compare: () => undefined,
  };
}

/**
 * `run --report html`: <out>/report/index.html (the dashboard's overview table of this run, the
 * regressions against the baseline, what could not be measured) and one page per bundle (the
 * dashboard's bundle page) with every image inlined. Static files: open them from disk or upload them
 * as a CI artifact.
 */
export async function writeHtmlReport(outDir: string, outcomes: WorkloadOutcome[], exitCode: ExitCode): Promise<string> {
  const reportDir = path.join(outDir, 'report');
  await mkdir(reportDir, { recursive: true });
  const inlined = new Map<string, string>();
  const links = reportLinks(inlined);
  const histories = [];
  for (const o of outcomes) {
    if (o.kind !== 'bundle') continue;
    const b = await readBundle(o.dir);
    for (const img of b.envelope.images) {
      if (img.status !== 'captured') continue;
      const body = await readFile(path.join(o.dir, img.path));
      inlined.set(
        `${o.bundleId}/${img.path}`,
        `data:${MEDIA[path.extname(img.path)] ?? 'application/octet-stream'};base64,${body.toString('base64')}`,
      );
    }
    const summary = summarizeBundleContents(b);
    histories.push([summary]);
    await writeFile(
      path.join(reportDir, pageName(o.bundleId)),
      bundlePage({ ...b, summary, baseline: undefined, producer: b.session.producer }, links),
    );
  }
  const regressed = regressionsOf(outcomes);
  const notMeasured = outcomes.filter((o) => o.kind === 'error');
  const body = html`<header><h1>render-evidence run</h1>
    <p>Exit code <strong id="exit-code">${exitCode}</strong>: ${EXIT_CODE_MEANINGS[exitCode]}. ${outcomes.length} workload(s); verdicts are computed from gates measured in this run.
    Data: <a href="../results.json">results.json</a> · <a href="../junit.xml">junit.xml</a> · <a href="../summary.md">summary.md</a></p></header>
  <main id="workloads">${workloadTable(workloadRows(histories, new Map(), links), 'No workload was measured.')}</main>
  ${regressed.length ? html`<section aria-labelledby="regressed"><h2 id="regressed">Regressed against the baseline</h2><ul>${regressed.map((r) => html`<li class="regressed"><strong>${r.workloadId} / ${r.gate}</strong> against <code>${r.baselineBundleId}</code>: ${r.reason}</li>`)}</ul></section>` : ''}
  ${notMeasured.length ? html`<section aria-labelledby="not-measured"><h2 id="not-measured">Not measured</h2><ul>${notMeasured.map((o) => html`<li><strong>${o.workloadId}</strong> (${o.file}): ${o.kind === 'error' ? o.reason : ''}</li>`)}</ul></section>` : ''}`;
  const index = path.join(reportDir, 'index.html');
  await writeFile(index, page('render-evidence: run report', body));
  return index;
}
