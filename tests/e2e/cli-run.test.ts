import { createHash } from 'node:crypto';
import { cp, mkdir, mkdtemp, readdir, readFile, rm, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { collectManifestFiles } from '../../server/cli/manifest-files.js';
import { unlabelledNumbers, validateWithExportedSchema } from '../helpers/bundle-checks.js';
import { FEWEST_FRAMES } from '../helpers/cheap-workload.js';
import { type CliResult, runCli } from '../helpers/cli.js';

const tmp = (name: string) => mkdtemp(path.join(os.tmpdir(), `re-${name}-`));
const readJson = async (file: string) => JSON.parse(await readFile(file, 'utf8')) as Record<string, unknown>;

/**
 * A folder of shipped workloads through the CLI's run, reports and verify: the GTAO workload and
 * budget whose seed checks and decision rows the tests below read, a material, and a VFX sweep with
 * its reference. Every graph kind's bundle is written, verified and checked against the exported
 * JSON Schema by tests/e2e/broken-variants.test.ts, which runs the first workload of each kind as a
 * job (the runWorkload the CLI runs), and every shipped workload is rendered there with its gates.
 * Copied at the fewest frames: no gate on this software adapter reads a timing (timing budgets are
 * INSUFFICIENT_EVIDENCE here at any frame count), so a longer sampling phase would check nothing more;
 * except in the workload whose measured timing the seed checks read (its paired delta needs the
 * rounds its own frame policy samples to have a bounded confidence sequence). Copied lighter where
 * the CLI path gains nothing from the full workload (TRIMMED).
 */
const FOLDER = ['ao/gtao-wall-receiver', 'ao/gtao-budget-delta-ao', 'materials/gold-walnut-plate', 'vfx/aurora-steps-sweep'];
const TIMED = new Set(['ao/gtao-wall-receiver']);
type Manifest = Record<string, unknown> & { gates: { metric: string }[]; sweep?: { parameters: Record<string, unknown[]> } };
const TRIMMED: Record<string, (m: Manifest) => Manifest> = {
  // Eleven extreme renders of a material: the extremes' path through run, reports and verify is
  // gtao-wall-receiver's ten, and the F0 seed check reads the main arm's readback.
  'materials/gold-walnut-plate': ({ extremes: _extremes, ...m }) => m as Manifest,
  // Still a sweep with its reference and the 75-step variant its error gate reads (v03 of the
  // shipped grid, v02 of this one); the 40- and 150-step variants are two more arms of the same path.
  'vfx/aurora-steps-sweep': (m) => ({
    ...m,
    sweep: { ...m.sweep!, parameters: { steps: [20, 75] } },
    gates: m.gates.map((g) => ({ ...g, metric: g.metric.replace(/^sweep\.v03\./, 'sweep.v02.') })),
  }),
};

describe('render-evidence run <folder> (real Chromium, SwiftShader)', () => {
  let folder: string;
  let out: string;
  let result: CliResult;
  let bundles: string[];

  beforeAll(async () => {
    folder = path.join(await tmp('folder'), 'workloads');
    for (const w of FOLDER) {
      await mkdir(path.dirname(path.join(folder, w)), { recursive: true });
      const m = (TRIMMED[w] ?? ((x: Manifest) => x))((await readJson(`workloads/${w}.json`)) as Manifest);
      await writeFile(path.join(folder, `${w}.json`), JSON.stringify(TIMED.has(w) ? m : { ...m, framePolicy: FEWEST_FRAMES }));
    }
    out = await tmp('run');
    result = await runCli(['run', folder, '--out', out]);
    bundles = (await readdir(out, { withFileTypes: true })).filter((d) => d.isDirectory()).map((d) => path.join(out, d.name));
  }, 900_000);

  it('exits 0 with one bundle per workload, junit.xml and summary.md', async () => {
    expect(result.stderr).not.toMatch(/not measured/);
    expect(result.code).toBe(0);
    const ids = await Promise.all((await collectManifestFiles([folder])).map(async (f) => (await readJson(f)).id as string));
    expect(bundles.map((b) => path.basename(b).split('.')[0]).sort()).toEqual(ids.sort());
    const junit = await readFile(path.join(out, 'junit.xml'), 'utf8');
    let gates = 0;
    for (const b of bundles) gates += ((await readJson(path.join(b, 'gates.json'))) as { gates: unknown[] }).gates.length;
    // One test case per gate of each bundle; the cross-workload decisions are test cases of their own.
    expect(junit.match(/<testcase classname="(?!decisions")/g)).toHaveLength(gates);
    const summary = await readFile(path.join(out, 'summary.md'), 'utf8');
    expect(summary).toContain('Insufficient evidence');
    expect(summary).toContain('delta-ao-budget');
  });

  it('writes envelopes that validate against the exported JSON Schema and verify', async () => {
    for (const b of bundles) {
      const envelope = await readJson(path.join(b, 'evidence-manifest.json'));
      expect(await validateWithExportedSchema(envelope), b).toEqual([]);
    }
    // One verify of every bundle: it checks each folder on its own and prints a line per folder.
    const verify = await runCli(['verify', ...bundles]);
    expect(verify.stdout.trim().split('\n').sort()).toEqual(bundles.map((b) => `${b}: verified`).sort());
    expect(verify.code).toBe(0);
  });

  it('refuses a bundle that lost a render-target readback: acceptance needs the readbacks, not only the numbers', async () => {
    const copy = path.join(await tmp('lost-readback'), 'bundle');
    await cp(bundles.find((b) => path.basename(b).startsWith('gtao-wall-receiver.'))!, copy, { recursive: true });
    const readback = (await readdir(path.join(copy, 'readbacks')))[0]!;
    await rm(path.join(copy, 'readbacks', readback));
    const verify = await runCli(['verify', copy]);
    expect(verify.code).toBe(1);
    expect(verify.stdout).toContain('CORRUPT');
    expect(verify.stdout).toMatch(/readbacks\/[^:]+: missing/);
  });

  it('refuses a bundle with a number that lost its provenance label, even re-hashed into the envelope', async () => {
    const copy = path.join(await tmp('unlabelled'), 'bundle');
    await cp(bundles.find((b) => path.basename(b).startsWith('gtao-wall-receiver.'))!, copy, { recursive: true });
    const metrics = (await readJson(path.join(copy, 'mechanism-metrics.json'))) as { metrics: Record<string, { label?: string }> };
    delete Object.values(metrics.metrics)[0]!.label;
    const body = Buffer.from(JSON.stringify(metrics));
    await writeFile(path.join(copy, 'mechanism-metrics.json'), body);
    const envelope = (await readJson(path.join(copy, 'evidence-manifest.json'))) as {
      files: { path: string; sha256: string; byteLength: number }[];
    };
    const entry = envelope.files.find((f) => f.path === 'mechanism-metrics.json')!;
    Object.assign(entry, { sha256: `sha256:${createHash('sha256').update(body).digest('hex')}`, byteLength: body.byteLength });
    await writeFile(path.join(copy, 'evidence-manifest.json'), JSON.stringify(envelope));
    const verify = await runCli(['verify', copy]);
    expect(verify.code).toBe(1);
    expect(verify.stdout).toContain('label: Invalid option: expected one of "Authored"|"Derived"|"Measured"|"Gated"');
  });

  it('leaves no unlabelled number in any normative JSON file', async () => {
    for (const b of bundles) {
      const envelope = (await readJson(path.join(b, 'evidence-manifest.json'))) as { files: { path: string; kind: string }[] };
      const normative = envelope.files.filter((f) =>
        ['normative-json', 'capture-session-document', 'capture-session-write-ledger'].includes(f.kind),
      );
      expect(normative.length).toBeGreaterThanOrEqual(10);
      for (const f of normative) expect(unlabelledNumbers(await readJson(path.join(b, f.path))), `${b}/${f.path}`).toEqual([]);
    }
  });

  it('computes verdicts from gates: performance is never PASS on the software adapter', async () => {
    for (const b of bundles) {
      const envelope = (await readJson(path.join(b, 'evidence-manifest.json'))) as {
        claimVerdicts: Record<string, string>;
        captureSessions: { adapterClass: string }[];
      };
      expect(envelope.captureSessions[0]!.adapterClass).toBe('software');
      expect(envelope.claimVerdicts.performanceCompliance).not.toBe('PASS');
      const gates = (await readJson(path.join(b, 'gates.json'))) as { gates: { verdict: string; value: unknown }[] };
      for (const g of gates.gates) if (g.verdict === 'PASS') expect(g.value).not.toBeNull();
    }
  });

  it('measures what the seeds say: taps 36, F0 0.04 from readback, an AO-free baseline graph', async () => {
    const metricsOf = async (prefix: string) => {
      const dir = bundles.find((b) => path.basename(b).startsWith(prefix))!;
      return ((await readJson(path.join(dir, 'mechanism-metrics.json'))) as { metrics: Record<string, { value: number; label: string }> })
        .metrics;
    };
    const ao = await metricsOf('gtao-wall-receiver');
    expect(ao['derived.gtao-taps-per-pixel']).toMatchObject({ value: 36, label: 'Derived' });
    expect(ao['graph.no-ao.gtao-nodes']!.value).toBe(0);
    expect(ao['graph.ao.gtao-nodes']!.value).toBe(1);
    expect(ao['timing.delta-ao']!.label).toBe('Measured');
    const mat = await metricsOf('gold-walnut-plate');
    expect(mat['materials.measured-f0']!.value).toBeCloseTo(0.04, 2);
    expect(mat['materials.measured-f0']!.label).toBe('Measured');
  });

  it('--strict turns insufficient evidence into a failing job (exit 1)', async () => {
    // A hardware-only timing budget: INSUFFICIENT_EVIDENCE on this software adapter, exit 0 in the run above.
    const budget = path.join(folder, 'ao/gtao-budget-delta-ao.json');
    const bundle = bundles.find((b) => path.basename(b).startsWith('gtao-budget-delta-ao.'))!;
    const gates = ((await readJson(path.join(bundle, 'gates.json'))) as { gates: { verdict: string }[] }).gates;
    expect(gates.some((g) => g.verdict === 'INSUFFICIENT_EVIDENCE')).toBe(true);
    expect(gates.some((g) => g.verdict === 'FAIL')).toBe(false);
    const r = await runCli(['run', budget, '--out', await tmp('strict'), '--strict']);
    expect(r.code).toBe(1);
  }, 120_000);
});

describe('render-evidence run exit codes', () => {
  it('exits 1 when a gate fails, naming it in the summary', async () => {
    const dir = await tmp('fail');
    const m = await readJson('workloads/ao/gtao-wall-receiver.json');
    const gates = m.gates as { id: string; threshold: { value: number } }[];
    gates.find((g) => g.id === 'taps-per-pixel')!.threshold.value = 35;
    // The exit code needs one failing gate, not the extremes' renders or a long sampling phase.
    delete m.extremes;
    m.framePolicy = FEWEST_FRAMES;
    await writeFile(path.join(dir, 'wrong-taps.json'), JSON.stringify(m));
    const out = path.join(dir, 'out');
    const r = await runCli(['run', path.join(dir, 'wrong-taps.json'), '--out', out]);
    expect(r.code).toBe(1);
    expect(await readFile(path.join(out, 'summary.md'), 'utf8')).toMatch(/taps-per-pixel: 36 depth taps/);
  }, 120_000);

  it('exits 2 with a one-line reason naming the field of an invalid manifest, and writes no bundle', async () => {
    const dir = await tmp('invalid');
    const m = await readJson('workloads/vfx/aurora-slab.json');
    (m.graph as Record<string, unknown>).steps = 5000;
    await mkdir(path.join(dir, 'in'));
    await writeFile(path.join(dir, 'in', 'bad.json'), JSON.stringify(m));
    const out = path.join(dir, 'out');
    const r = await runCli(['run', path.join(dir, 'in'), '--out', out]);
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/bad\.json: invalid manifest: graph\.steps: Too big/);
    expect((await readdir(out)).sort()).toEqual(['junit.xml', 'results.json', 'summary.md']);
  });

  it('exits 2 on a page call timeout, with the reason', async () => {
    const r = await runCli(['run', 'workloads/vfx/aurora-slab.json', '--out', await tmp('timeout')], {
      RENDER_EVIDENCE_PAGE_TIMEOUT_MS: '1',
    });
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/timeout/);
  }, 120_000);

  it('exits 2 when no browser can be started', async () => {
    const r = await runCli(['run', 'workloads/vfx', '--out', await tmp('nobrowser')], { CHROME_PATH: '/nonexistent/chromium' });
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/not measured/);
    expect(r.stderr).toContain(
      "no Chromium executable at /nonexistent/chromium: install Debian's chromium package (apt-get install chromium) or set CHROME_PATH",
    );
  });
});
