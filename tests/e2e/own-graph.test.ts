import { cp, mkdtemp, readFile, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import sharp from 'sharp';
import * as tar from 'tar';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { validateWithExportedSchema } from '../helpers/bundle-checks.js';
import { runCli } from '../helpers/cli.js';
import { startService, type TestService, waitForJob } from '../helpers/service.js';

const EXAMPLE = 'examples/own-graph';

/** A copy of the example project, changed by `edit`, as the .tar.gz a user's CI uploads. */
async function exampleArchive(edit: (dir: string) => Promise<void> = async () => undefined): Promise<Uint8Array<ArrayBuffer>> {
  const dir = await mkdtemp(path.join(os.tmpdir(), 're-own-graph-'));
  await cp(EXAMPLE, dir, { recursive: true });
  await edit(dir);
  return archiveOf(dir, ['.']);
}

async function archiveOf(cwd: string, entries: string[], opts: { preservePaths?: boolean } = {}): Promise<Uint8Array<ArrayBuffer>> {
  const chunks: Buffer[] = [];
  for await (const c of tar.create({ gzip: true, cwd, portable: true, ...opts }, entries)) chunks.push(c as Buffer);
  return new Uint8Array(Buffer.concat(chunks));
}

const postArchive = (base: string, body: Uint8Array<ArrayBuffer>) =>
  fetch(`${base}/v1/workloads`, { method: 'POST', body, headers: { 'content-type': 'application/gzip' } });

async function editText(file: string, from: string, to: string): Promise<void> {
  const text = await readFile(file, 'utf8');
  if (!text.includes(from)) throw new Error(`${file} does not contain ${from}`);
  await writeFile(file, text.replace(from, to));
}

describe("a user's own graph: a module uploaded as an archive (real Chromium)", () => {
  let svc: TestService;
  beforeAll(async () => {
    svc = await startService({ allowModules: true });
  });
  afterAll(async () => svc.close());

  let baselineId = '';
  /** The example's manifest with one more golden, the approved baseline's colour view, gated like its file golden. */
  const withBaselineGolden = (dir: string) =>
    editText(
      path.join(dir, 'manifest.json'),
      '"gates": [',
      `"gates": [{ "id": "unchanged-from-baseline", "claim": "visualCorrectness", "metric": "golden.approved.flip-ldr", "comparison": "<=", "threshold": { "value": 0.001, "unit": "FLIP", "label": "Gated", "source": "the approved run on the same adapter renders the same texels" } },`,
    ).then(() =>
      editText(path.join(dir, 'manifest.json'), '"goldens": {', '"goldens": { "approved": { "view": "color", "baseline": true },'),
    );
  const run = async (archive: Uint8Array<ArrayBuffer>) => {
    const res = await postArchive(svc.base, archive);
    expect(res.status, await res.clone().text()).toBe(202);
    return waitForJob(svc.base, ((await res.json()) as { location: string }).location);
  };
  const gatesOf = async (bundleId: string) =>
    Object.fromEntries(
      (
        (await (await fetch(`${svc.base}/v1/bundles/${bundleId}/files/gates.json`)).json()) as { gates: { id: string; verdict: string }[] }
      ).gates.map((g) => [g.id, g.verdict]),
    );

  it('runs the example module, computes its generic gates and records its source closure', async () => {
    const job = await run(await exampleArchive());
    expect(job.state, JSON.stringify(job.error)).toBe('succeeded');
    const gates = await gatesOf(job.bundleId as string);
    expect(gates).toMatchObject({
      'colour-finite': 'PASS',
      'half-of-each-colour': 'PASS',
      'unchanged-from-golden': 'PASS',
      'antialiased-like-supersampled': 'PASS',
      'stripes-smoothed-by-derivatives': 'PASS',
      'derivatives-in-uniform-control-flow': 'PASS',
      'no-unneeded-attachments': 'PASS',
    });
    const detail = (await (await fetch(`${svc.base}/v1/bundles/${job.bundleId as string}`)).json()) as { integrity: { ok: boolean } };
    expect(detail.integrity.ok).toBe(true);
    expect(
      await validateWithExportedSchema(
        await (await fetch(`${svc.base}/v1/bundles/${job.bundleId as string}/files/evidence-manifest.json`)).json(),
      ),
    ).toEqual([]);
    const sources = (await (await fetch(`${svc.base}/v1/bundles/${job.bundleId as string}/files/module-sources.json`)).json()) as {
      entry: string;
      files: { path: string; sha256: string }[];
    };
    expect(sources.entry).toBe('stripe-material.ts');
    expect(sources.files.map((f) => f.path)).toEqual(['stripe-material.ts', 'palette.ts']);
    expect(sources.files[1]!.sha256).toMatch(/^sha256:[0-9a-f]{64}$/);
    const approved = await fetch(`${svc.base}/v1/workloads/own-graph-stripes/baseline`, {
      method: 'POST',
      body: JSON.stringify({ bundleId: job.bundleId }),
      headers: { 'content-type': 'application/json' },
    });
    expect(approved.status).toBeLessThan(300);
    baselineId = job.bundleId as string;
    for (const page of ['/', '/workloads/own-graph-stripes', `/bundles/${baselineId}`])
      expect((await fetch(`${svc.base}${page}`)).status, page).toBe(200);
  }, 120_000);

  it("compares with the server's approved baseline: the same image passes, a duty-cycle mistake fails it and the mean gate", async () => {
    const same = await run(await exampleArchive(withBaselineGolden));
    expect(same.state, JSON.stringify(same.error)).toBe('succeeded');
    expect(await gatesOf(same.bundleId as string)).toMatchObject({ 'unchanged-from-baseline': 'PASS', 'unchanged-from-golden': 'PASS' });
    const manifest = (await (await fetch(`${svc.base}/v1/bundles/${same.bundleId as string}/files/workload-manifest.json`)).json()) as {
      goldens: Record<string, { file: string }>;
    };
    expect(manifest.goldens.approved!.file).toBe(`baseline/${baselineId}/main.color.f32`);
    const duty = await run(
      await exampleArchive((dir) =>
        withBaselineGolden(dir).then(() => editText(path.join(dir, 'manifest.json'), '"duty": 0', '"duty": 0.5')),
      ),
    );
    expect(duty.state, JSON.stringify(duty.error)).toBe('succeeded');
    expect(await gatesOf(duty.bundleId as string)).toMatchObject({
      'unchanged-from-baseline': 'FAIL',
      'half-of-each-colour': 'FAIL',
      'unchanged-from-golden': 'FAIL',
    });
  }, 120_000);

  it('fails the golden-image FLIP gate against a perturbed golden', async () => {
    const perturbed = await run(
      await exampleArchive(async (dir) => {
        const golden = path.join(dir, 'golden/color.png');
        const { data, info } = await sharp(await readFile(golden))
          .raw()
          .toBuffer({ resolveWithObject: true });
        // A 16x16 block of the approved image turned black: what a visual regression looks like.
        for (let y = 24; y < 40; y++)
          for (let x = 24; x < 40; x++) data.fill(0, (y * info.width + x) * info.channels, (y * info.width + x + 1) * info.channels);
        await writeFile(
          golden,
          await sharp(data, { raw: { width: info.width, height: info.height, channels: info.channels } })
            .png()
            .toBuffer(),
        );
      }),
    );
    expect(perturbed.state, JSON.stringify(perturbed.error)).toBe('succeeded');
    expect(await gatesOf(perturbed.bundleId as string)).toMatchObject({ 'unchanged-from-golden': 'FAIL', 'half-of-each-colour': 'PASS' });
  }, 120_000);

  it("fails a job whose module throws with the module's own file and line", async () => {
    const job = await run(
      await exampleArchive((dir) =>
        editText(
          path.join(dir, 'palette.ts'),
          'export const stripeColours',
          "if (Date.now() > 0) throw new RangeError('palette out of gamut');\nexport const stripeColours",
        ),
      ),
    );
    expect(job.state).toBe('failed');
    expect(JSON.stringify(job.error)).toMatch(/RangeError: palette out of gamut \(at .*palette\.ts:2:\d+\)/);
  }, 60_000);

  it('blocks a module that fetches another origin, and the job says so', async () => {
    const job = await run(
      await exampleArchive((dir) =>
        editText(
          path.join(dir, 'stripe-material.ts'),
          '  const stripes =',
          "  void fetch('https://example.com/collect').catch(() => undefined);\n  const stripes =",
        ),
      ),
    );
    expect(job.state).toBe('failed');
    expect(JSON.stringify(job.error)).toMatch(
      /request to https:\/\/example\.com\/collect \(blocked by [^)]+\) was refused: a module runs confined to the harness origin/,
    );
  }, 60_000);

  it('refuses an archive with a path leading out of it, and queues nothing', async () => {
    const root = await mkdtemp(path.join(os.tmpdir(), 're-traversal-'));
    await cp(EXAMPLE, path.join(root, 'project'), { recursive: true });
    await writeFile(path.join(root, 'outside.ts'), 'export {};\n');
    const before = svc.store.jobs.recent().length;
    const res = await postArchive(
      svc.base,
      await archiveOf(path.join(root, 'project'), ['manifest.json', 'stripe-material.ts', 'palette.ts', '../outside.ts'], {
        preservePaths: true,
      }),
    );
    expect(res.status).toBe(400);
    expect(((await res.json()) as { error: string }).error).toMatch(/\.\.\/outside\.ts: not a plain relative path inside the archive/);
    expect(svc.store.jobs.recent().length).toBe(before);
  });
});

describe('a service that does not allow modules', () => {
  let svc: TestService;
  beforeAll(async () => {
    svc = await startService({ worker: false });
  });
  afterAll(async () => svc.close());

  it('answers an archive upload and a JSON module manifest with 403 naming the setting', async () => {
    const archive = await postArchive(svc.base, await exampleArchive());
    expect(archive.status).toBe(403);
    expect(((await archive.json()) as { error: string }).error).toMatch(/RENDER_EVIDENCE_ALLOW_MODULES=1/);
    const json = await fetch(`${svc.base}/v1/workloads`, {
      method: 'POST',
      body: await readFile(`${EXAMPLE}/manifest.json`),
      headers: { 'content-type': 'application/json' },
    });
    expect(json.status).toBe(403);
    expect(svc.store.jobs.recent()).toHaveLength(0);
  });
});

describe('render-evidence run <manifest> of a module workload', () => {
  it("reads the module and its golden from the manifest's folder, measures it and exits 0", async () => {
    const out = await mkdtemp(path.join(os.tmpdir(), 're-own-graph-cli-'));
    const cli = await runCli(['run', `${EXAMPLE}/manifest.json`, '--out', out]);
    expect(cli.code, cli.stderr).toBe(0);
    const results = JSON.parse(await readFile(path.join(out, 'results.json'), 'utf8')) as {
      workloads: { gates: { id: string; verdict: string }[] }[];
    };
    const verdicts = Object.fromEntries(results.workloads[0]!.gates.map((g) => [g.id, g.verdict]));
    expect(verdicts).toMatchObject({
      'unchanged-from-golden': 'PASS',
      'half-of-each-colour': 'PASS',
      'derivatives-in-uniform-control-flow': 'PASS',
    });
  }, 120_000);
});
