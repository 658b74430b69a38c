import { execFile } from 'node:child_process';
import { mkdtemp, readdir, readFile, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { promisify } from 'node:util';
import { Ajv2020 } from 'ajv/dist/2020.js';
import addFormatsModule from 'ajv-formats';
import { beforeAll, describe, expect, it } from 'vitest';
import { cheapAurora } from '../helpers/cheap-workload.js';

const exec = promisify(execFile);
const addFormats = addFormatsModule as unknown as (ajv: Ajv2020) => void;

interface Ran {
  code: number;
  stdout: string;
  stderr: string;
}
/** A command in the installed project's folder, as its user would type it; never throws on a non-zero exit. */
async function inApp(cwd: string, file: string, args: string[], env: Record<string, string> = {}): Promise<Ran> {
  try {
    const { stdout, stderr } = await exec(file, args, { cwd, env: { ...process.env, ...env }, maxBuffer: 16 * 1024 * 1024 });
    return { code: 0, stdout, stderr };
  } catch (err) {
    const e = err as { code: number; stdout: string; stderr: string };
    return { code: e.code, stdout: e.stdout, stderr: e.stderr };
  }
}

describe('the packed tarball installs into an empty folder and runs a workload there', () => {
  let app: string;
  let packed: string[];
  let install: Ran;
  let run: Ran;
  const bin = () => path.join(app, 'node_modules', '.bin', 'render-evidence');

  beforeAll(async () => {
    const dir = await mkdtemp(path.join(os.tmpdir(), 're-pack-'));
    // dist/ is built already (npm test builds first); prepack would build it again, so scripts are skipped here.
    const pack = await exec('npm', ['pack', '--ignore-scripts', '--json', '--pack-destination', dir]);
    const [info] = JSON.parse(pack.stdout) as { filename: string; files: { path: string }[] }[];
    packed = info!.files.map((f) => f.path);
    app = path.join(dir, 'app');
    await exec('mkdir', [app]);
    await writeFile(path.join(app, 'package.json'), JSON.stringify({ name: 'app', private: true, type: 'module' }));
    // From the npm cache where it can; no dependency the CLI loads needs its install script (the store's SQLite is prebuilt).
    install = await inApp(app, 'npm', [
      'install',
      '--prefer-offline',
      '--no-audit',
      '--no-fund',
      '--ignore-scripts',
      path.join(dir, info!.filename),
    ]);
    await writeFile(
      path.join(app, 'aurora.json'),
      JSON.stringify({ ...cheapAurora(), graph: { ...(cheapAurora().graph as object), steps: 75, referenceSteps: [150] } }),
    );
    run = await inApp(app, bin(), ['run', 'aurora.json', '--out', 'evidence']);
  }, 420_000);

  it('ships the built output, the renderer page, the JSON Schemas and the licence, and no sources or tests', () => {
    for (const f of [
      'bin/render-evidence.js',
      'dist/server/cli/cli.js',
      'dist/server/library.js',
      'renderer-page/index.html',
      'renderer-page/dist/harness.js',
      'schemas/json/evidence-manifest.schema.json',
      'schemas/json/run-results.schema.json',
      'claims/threejs-procedural-vfx.json',
      'LICENSE',
      'package.json',
    ]) {
      expect(packed, f).toContain(f);
    }
    expect(packed.filter((f) => f.endsWith('.ts') || f.startsWith('tests/') || f.endsWith('.map'))).toEqual([]);
  });

  it('installs without an engine warning on this Node', () => {
    expect(install.code, install.stderr).toBe(0);
    expect(install.stderr).not.toContain('EBADENGINE');
  });

  it('runs the workload from the installed bin, and its bundle verifies and validates', async () => {
    expect(run.stderr).not.toMatch(/not measured/);
    expect(run.code).toBe(0);
    const bundle = (await readdir(path.join(app, 'evidence'))).find((n) => n.startsWith('aurora-slab.'))!;
    const verify = await inApp(app, bin(), ['verify', path.join('evidence', bundle)]);
    expect(verify).toMatchObject({ code: 0, stdout: expect.stringContaining('verified') });
    // The library entry points, imported by package name as a user's script would.
    const script = `import { readBundle, RunResults } from 'render-evidence'; import { readFileSync } from 'node:fs';
      const b = await readBundle(${JSON.stringify(path.join('evidence', bundle))});
      const r = RunResults.safeParse(JSON.parse(readFileSync('evidence/results.json', 'utf8')));
      console.log(JSON.stringify({ integrity: b.integrity, gates: b.gates.gates.length, results: r.success }));`;
    const lib = await inApp(app, process.execPath, ['--input-type=module', '-e', script]);
    expect(lib.code, lib.stderr).toBe(0);
    expect(JSON.parse(lib.stdout)).toMatchObject({ integrity: { ok: true, problems: [] }, results: true });
    const schema = JSON.parse(
      await readFile(path.join(app, 'node_modules', 'render-evidence', 'schemas', 'json', 'evidence-manifest.schema.json'), 'utf8'),
    ) as Record<string, unknown>;
    const ajv = new Ajv2020({ strict: false, allErrors: true });
    addFormats(ajv);
    const validate = ajv.compile(schema);
    expect(
      validate(JSON.parse(await readFile(path.join(app, 'evidence', bundle, 'evidence-manifest.json'), 'utf8'))),
      JSON.stringify(validate.errors),
    ).toBe(true);
  });
});
