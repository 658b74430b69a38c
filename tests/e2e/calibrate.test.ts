import { mkdtemp, readdir, readFile, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { CalibrationReport } from '../../schemas/calibration.js';
import { cheapAurora } from '../helpers/cheap-workload.js';
import { type CliResult, runCli } from '../helpers/cli.js';

describe('render-evidence calibrate (real Chromium, SwiftShader)', () => {
  let out: string;
  let result: CliResult;
  let dir: string;

  beforeAll(async () => {
    out = await mkdtemp(path.join(os.tmpdir(), 're-calibrate-'));
    const manifest = path.join(out, 'aurora.json');
    // The cheapest real render, with the workload option asking for 3 runs; --runs overrides it.
    await writeFile(manifest, JSON.stringify({ ...cheapAurora({ minSamples: 4, maxSamples: 8 }), calibration: { runs: 3 } }));
    result = await runCli(['calibrate', manifest, '--runs', '2', '--out', out]);
    dir = path.join(out, (await readdir(out)).find((d) => d.includes('-aa-calibration.'))!);
  }, 240_000);

  it('runs identical arms N times and writes a calibration that validates and verifies', async () => {
    expect(result.stderr).toBe('');
    expect(result.code).toBe(0);
    expect(result.stdout).toMatch(/^A\/A self-check of aurora-slab on .+ \(software\)/);
    expect(result.stdout).toMatch(/false decisions: \d of 2 runs/);
    expect(result.stdout).toMatch(/minimum detectable effect \(80\.0% power, 95\.0% confidence\): 4 frames\/arm /);
    const report = CalibrationReport.parse(JSON.parse(await readFile(path.join(dir, 'calibration.json'), 'utf8')));
    expect(report.runs.value).toBe(2);
    expect(report.runBundles).toHaveLength(2);
    expect(report.falseDecisions.count.value).toBe(report.runBundles.filter((r) => r.decided).length);
    expect(report.positionEffect.length).toBeGreaterThan(0);
    const verified = await runCli(['verify', dir]);
    expect(verified.stdout).toContain('verified');
    expect(verified.code).toBe(0);
  });

  it('fails verification when the report no longer matches its run bundles', async () => {
    const file = path.join(dir, 'calibration.json');
    const report = JSON.parse(await readFile(file, 'utf8')) as CalibrationReport;
    report.runBundles[0]!.decided = !report.runBundles[0]!.decided;
    await writeFile(file, JSON.stringify(report, null, 2));
    const verified = await runCli(['verify', dir]);
    expect(verified.code).toBe(1);
    expect(verified.stdout).toMatch(/decided is (true|false) in its performance envelope/);
  });
});
