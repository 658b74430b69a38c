import { cp, mkdir, mkdtemp, readdir, readFile, symlink, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import * as tar from 'tar';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { RunResults } from '../../schemas/run-results.js';
import { jsonSchemaValidator } from '../helpers/bundle-checks.js';
import { cheapAurora } from '../helpers/cheap-workload.js';
import { type CliResult, runCli, runProgram } from '../helpers/cli.js';
import { startService, type TestService } from '../helpers/service.js';
import { launchViewer } from '../helpers/viewer.js';

const ARTIFACTS = path.resolve('test-artifacts');
const TOKEN = 'ci-write-token';
const tmp = (name: string) => mkdtemp(path.join(os.tmpdir(), `re-${name}-`));
const readJson = async (file: string) => JSON.parse(await readFile(file, 'utf8')) as Record<string, unknown>;
const auth = { authorization: `Bearer ${TOKEN}` };

/** The cheapest aurora whose gates all pass (the shipped 75 steps against one 150-step reference), or its step-dependence mistake (8 steps against 16). */
async function auroraFolder(broken: boolean): Promise<string> {
  const m = cheapAurora();
  const graph = m.graph as Record<string, unknown>;
  m.graph = broken ? { ...graph, steps: 8, referenceSteps: [16] } : { ...graph, steps: 75, referenceSteps: [150] };
  const dir = await tmp('workloads');
  await writeFile(path.join(dir, 'aurora-slab.json'), JSON.stringify(m));
  return dir;
}

/** The shell recipe of examples/ci, with the tool called from this checkout. */
const recipe = (env: Record<string, string>) =>
  runProgram('bash', ['examples/ci/render-evidence-ci.sh'], {
    RENDER_EVIDENCE: `${process.execPath} ${path.resolve('bin/render-evidence.js')}`,
    ...env,
  });

describe('a CI run: shell recipe, HTML report, results.json, upload, baseline (real Chromium)', () => {
  let svc: TestService;
  let out: string;
  let run: CliResult;
  let bundleDir: string;
  let bundleId: string;
  const index = async () => (await fetch(`${svc.base}/v1/bundles`)).json();

  beforeAll(async () => {
    svc = await startService({ worker: false, token: TOKEN });
    out = path.join(await tmp('ci'), 'evidence');
    run = await recipe({ WORKLOADS: await auroraFolder(false), OUT: out, RENDER_EVIDENCE_SERVER: svc.base, RENDER_EVIDENCE_TOKEN: TOKEN });
    bundleId = (await readdir(out)).find((n) => n.startsWith('aurora-slab.'))!;
    bundleDir = path.join(out, bundleId);
  }, 180_000);
  afterAll(async () => {
    await svc?.close();
  });

  it('the recipe runs, reports, uploads and exits with the run status (0)', async () => {
    expect(run.stderr).not.toMatch(/not measured|upload failed/);
    expect(run.code).toBe(0);
    expect((await readdir(out)).sort()).toEqual([bundleId, 'junit.xml', 'report', 'results.json', 'summary.md'].sort());
    expect(run.stdout).toContain(`${bundleId}: uploaded and indexed`);
    expect(run.stderr).toContain('baseline: aurora-slab has none; not compared');
  });

  it('the service verified and indexed the CLI run: listed, not corrupt, in the dashboard history', async () => {
    const list = (await index()) as { id: string; workerId: string }[];
    expect(list.map((b) => b.id)).toEqual([bundleId]);
    expect(list[0]!.workerId).toMatch(/^cli-\d+$/);
    const detail = (await (await fetch(`${svc.base}/v1/bundles/${bundleId}`)).json()) as { corrupt: boolean };
    expect(detail.corrupt).toBe(false);
    const history = await fetch(`${svc.base}/workloads/aurora-slab`);
    expect(history.status).toBe(200);
    expect(await history.text()).toContain(bundleId);
  });

  it('results.json holds every gate with its value, and validates against the zod schema and the exported JSON Schema', async () => {
    const results = await readJson(path.join(out, 'results.json'));
    const parsed = RunResults.parse(results);
    expect(await jsonSchemaValidator('run-results.schema.json')(results)).toEqual([]);
    const gates = ((await readJson(path.join(bundleDir, 'gates.json'))) as { gates: unknown[] }).gates;
    expect(parsed.workloads).toHaveLength(1);
    expect(parsed.workloads[0]).toMatchObject({
      status: 'measured',
      bundleId,
      bundlePath: bundleId,
      gates,
      baseline: { status: 'no-baseline' },
    });
    expect(parsed).toMatchObject({
      exitCode: 0,
      baseline: svc.base,
      totals: { workloads: 1, measured: 1, gatesPassed: gates.length, gatesFailed: 0 },
    });
  });

  it('the HTML report opens in headless Chromium from disk, with verdicts and inlined images and no request beyond its files', async () => {
    await mkdir(ARTIFACTS, { recursive: true });
    const browser = await launchViewer();
    try {
      const page = await browser.newPage();
      const requested: string[] = [];
      page.on('request', (r) => void requested.push(r.url()));
      await page.goto(`file://${path.join(out, 'report', 'index.html')}`, { waitUntil: 'load' });
      await page.screenshot({ path: path.join(ARTIFACTS, 'report-index.png'), fullPage: true });
      const overview = await page.evaluate(() => document.body.innerText);
      expect(overview).toContain('aurora-slab');
      expect(overview).toMatch(/visualCorrectness:\s*PASS/);
      expect(overview).toContain('Exit code 0');
      await Promise.all([page.waitForNavigation({ waitUntil: 'load' }), page.click(`a[href="${bundleId}.html"]`)]);
      await page.screenshot({ path: path.join(ARTIFACTS, 'report-bundle.png'), fullPage: true });
      const gates = ((await readJson(path.join(bundleDir, 'gates.json'))) as { gates: { id: string; verdict: string }[] }).gates;
      const rows = await page.$$eval('table[aria-labelledby="gates"] tbody tr', (trs) =>
        trs.map((tr) => [tr.cells[0]!.innerText.split('\n')[0], tr.cells[5]!.innerText.split('\n')[0]]),
      );
      expect(rows).toEqual(gates.map((g) => [g.id, g.verdict.replace('_', ' ')]));
      const images = await page.$$eval('img', (imgs) => imgs.map((i) => ({ src: i.src.slice(0, 22), width: i.naturalWidth })));
      expect(images.length).toBeGreaterThan(0);
      for (const img of images) expect(img).toEqual({ src: 'data:image/png;base64,', width: expect.any(Number) });
      expect(images.every((i) => i.width > 0)).toBe(true);
      expect(requested.filter((u) => !u.startsWith('file://') && !u.startsWith('data:'))).toEqual([]);
    } finally {
      await browser.close();
    }
  });

  it('a second upload of the same bundles changes nothing', async () => {
    const before = await index();
    const envelope = await (await fetch(`${svc.base}/v1/bundles/${bundleId}/files/evidence-manifest.json`)).text();
    const again = await runCli(['upload', out, '--server', svc.base, '--token', TOKEN]);
    expect(again.code).toBe(0);
    expect(again.stdout).toContain(`${bundleId}: already indexed, unchanged`);
    expect(await index()).toEqual(before);
    expect(await (await fetch(`${svc.base}/v1/bundles/${bundleId}/files/evidence-manifest.json`)).text()).toBe(envelope);
  });

  it('refuses a tampered bundle with the file that does not match, and indexes nothing', async () => {
    const before = await index();
    const forged = path.join(await tmp('forged'), bundleId);
    await cp(bundleDir, forged, { recursive: true });
    const gatesFile = path.join(forged, 'gates.json');
    await writeFile(gatesFile, (await readFile(gatesFile, 'utf8')).replace('"verdict": "PASS"', '"verdict": "FAIL"'));
    const r = await runCli(['upload', forged, '--server', svc.base, '--token', TOKEN]);
    expect(r.code).toBe(1);
    expect(r.stderr).toContain(`${bundleId}: refused (HTTP 422): bundle ${bundleId} refused: gates.json: sha256 differs from the envelope`);
    expect(await index()).toEqual(before);
  });

  it('refuses an archive holding a link, and an upload without the write token', async () => {
    const dir = await tmp('link');
    await mkdir(path.join(dir, 'aurora-slab.x'));
    await symlink('/etc/passwd', path.join(dir, 'aurora-slab.x', 'evidence-manifest.json'));
    const archive = tar.create({ gzip: true, cwd: dir, portable: true }, ['aurora-slab.x']);
    const chunks: Buffer[] = [];
    for await (const c of archive) chunks.push(Buffer.from(c as Uint8Array));
    const res = await fetch(`${svc.base}/v1/bundles`, {
      method: 'POST',
      body: new Uint8Array(Buffer.concat(chunks)),
      headers: { 'content-type': 'application/gzip', ...auth },
    });
    expect(res.status).toBe(400);
    expect(((await res.json()) as { error: string }).error).toContain('aurora-slab.x/evidence-manifest.json: a SymbolicLink entry');
    const noToken = await runCli(['upload', out, '--server', svc.base], { RENDER_EVIDENCE_TOKEN: '' });
    expect(noToken.code).toBe(2);
    expect(noToken.stderr).toContain('HTTP 401');
  });

  it('run --baseline against the server: regressions in summary.md, the HTML report, results.json, the job summary and annotations', async () => {
    const approve = await fetch(`${svc.base}/v1/workloads/aurora-slab/baseline`, {
      method: 'POST',
      body: JSON.stringify({ bundleId }),
      headers: { 'content-type': 'application/json', ...auth },
    });
    expect(approve.status).toBeLessThan(300);
    const pr = await tmp('pr');
    const stepSummary = path.join(pr, 'step-summary.md');
    const prOut = path.join(pr, 'evidence');
    const r = await runCli(['run', await auroraFolder(true), '--out', prOut, '--baseline', svc.base, '--report', 'html'], {
      GITHUB_ACTIONS: 'true',
      GITHUB_STEP_SUMMARY: stepSummary,
    });
    expect(r.code).toBe(1);
    const summary = await readFile(path.join(prOut, 'summary.md'), 'utf8');
    // 8 steps instead of the seed's 75 regresses the step-independence gate and the seed's step schedule gates.
    expect(summary).toContain('## Regressed against the baseline\n\n- aurora-slab / ');
    expect(summary).toContain(`- aurora-slab / mean-radiance-step-independent against \`${bundleId}\`: PASS in the baseline, FAIL now`);
    expect(await readFile(stepSummary, 'utf8')).toContain(summary);
    expect(r.stdout).toMatch(/^::error file=[^,]*aurora-slab\.json,title=aurora-slab \/ mean-radiance-step-independent%3A FAIL::/m);
    expect(r.stdout).toMatch(
      /^::error file=[^,]*aurora-slab\.json,title=aurora-slab \/ mean-radiance-step-independent%3A regressed::against /m,
    );
    const report = await readFile(path.join(prOut, 'report', 'index.html'), 'utf8');
    expect(report).toContain('Regressed against the baseline');
    expect(report).toMatch(
      /aurora-slab \/ mean-radiance-step-independent<\/strong> against <code>[^<]+<\/code>: PASS in the baseline, FAIL now/,
    );
    const results = RunResults.parse(await readJson(path.join(prOut, 'results.json')));
    const workload = results.workloads[0];
    if (workload?.status !== 'measured') throw new Error(`the workload was not measured: ${JSON.stringify(workload)}`);
    const { baseline } = workload;
    if (baseline.status !== 'compared') throw new Error(`no baseline comparison: ${baseline.status}`);
    expect(baseline.baselineBundleId).toBe(bundleId);
    expect(baseline.regressions.map((g) => g.gate)).toEqual(
      expect.arrayContaining(['mean-radiance-step-independent', 'seed-screen-step-count', 'uniform-step-length']),
    );
    expect(results.totals.regressions).toBe(baseline.regressions.length);
  });
});
