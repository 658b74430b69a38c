import { mkdir, writeFile } from 'node:fs/promises';
import path from 'node:path';
import { loadLedgers } from '../claims/claims-ledgers.js';
import { configFromEnv, type ServiceConfig } from '../config.js';
import { baselineRegressions, gatePoint } from '../gates/baseline-regressions.js';
import { runDecisions } from '../gates/decisions.js';
import { wantsBaselineGoldens, withBaselineGoldens } from '../module/baseline-golden.js';
import { packageVersion } from '../package-info.js';
import { type BaselineSource, baselineBundle, baselineSource } from './baseline-source.js';
import { EXIT, type ExitCode } from './exit-codes.js';
import { reportToGitHub } from './github-actions.js';
import { writeHtmlReport } from './html-report.js';
import { collectManifestFiles, loadManifest } from './manifest-files.js';
import { junitXml, runResults, summaryMarkdown, type WorkloadOutcome } from './reports.js';
import { defineSubcommand, UsageError } from './subcommand.js';

/** `--runtime`: Chromium (the default) or the same page in Node on dawn.node. */
const RUN_RUNTIMES = ['chromium', 'dawn'] as const;
export type RunRuntime = (typeof RUN_RUNTIMES)[number];
export const isRunRuntime = (v: unknown): v is RunRuntime => (RUN_RUNTIMES as readonly unknown[]).includes(v);

export const runSubcommand = defineSubcommand({
  name: 'run',
  summary: 'run workload manifests in headless Chromium: a bundle each, junit.xml, summary.md and results.json in --out',
  positionals: {
    usage: '<manifest-or-folder>...',
    min: 1,
    missing: 'needs at least one manifest file or folder (a folder means every .json under it)',
  },
  flags: {
    out: { type: 'string', value: '<dir>', required: true, description: 'where the bundles and the run reports are written' },
    strict: { type: 'boolean', description: 'INSUFFICIENT_EVIDENCE fails the job too' },
    baseline: {
      type: 'string',
      value: '<dir|http://server>',
      description: "compare each workload with its baseline: the newest of its bundles in a folder, or a server's approved one",
    },
    report: { type: 'string', value: 'html', description: 'also write <out>/report/index.html: a static HTML report, images inlined' },
    'hardware-gpu': { type: 'boolean', description: 'use the real GPU adapter instead of SwiftShader (or RENDER_EVIDENCE_GPU=hardware)' },
    runtime: {
      type: 'string',
      value: 'chromium|dawn',
      description: 'where the page runs: headless Chromium (default), or Node on dawn.node',
    },
  },
  notes: [
    "CHROME_PATH: the Chromium to drive (default /usr/bin/chromium, Debian's chromium package).",
    'RENDER_EVIDENCE_TOKEN: bearer token for a --baseline server that needs one.',
    'GITHUB_STEP_SUMMARY set: the summary is appended to it. GITHUB_ACTIONS=true: failed gates and regressions are printed as ::error annotations.',
  ],
  async run({ flags, positionals }) {
    if (flags.report !== undefined && flags.report !== 'html') throw new UsageError(`run: --report must be html, got ${flags.report}`);
    const runtime = flags.runtime ?? 'chromium';
    if (!isRunRuntime(runtime)) throw new UsageError(`run: --runtime must be chromium or dawn, got ${runtime}`);
    const config = configFromEnv(flags['hardware-gpu'] ? { hardwareGpu: true } : {});
    return runCommand(positionals, {
      out: path.resolve(flags.out),
      strict: flags.strict,
      baseline: flags.baseline,
      report: flags.report === 'html',
      runtime,
      config,
    });
  },
});

/** `render-evidence run`: the CI evidence job. Same code path as the service, no server. */
export async function runCommand(
  inputs: string[],
  opts: { out: string; strict: boolean; baseline?: string | undefined; report: boolean; runtime?: RunRuntime; config: ServiceConfig },
): Promise<ExitCode> {
  const startedAt = new Date().toISOString();
  const files = await collectManifestFiles(inputs);
  if (files.length === 0) {
    process.stderr.write('render-evidence run: no manifest files found\n');
    return EXIT.notDone;
  }
  await mkdir(opts.out, { recursive: true });
  // The browser stack (or dawn.node) is loaded when a run starts: help and usage errors need none of it.
  const [{ failureOf, leavesBrowserInDoubt }, { runWorkload }] = await Promise.all([
    import('../run/failure.js'),
    import('../run/run-workload.js'),
  ]);
  const runtime =
    opts.runtime === 'dawn'
      ? await import('../dawn/dawn-runtime.js').then(({ DawnRuntime, dawnOptionsFrom }) => new DawnRuntime(dawnOptionsFrom(opts.config)))
      : await import('../run/render-runtime.js').then(
          ({ RenderRuntime, runtimeOptionsFrom }) => new RenderRuntime(runtimeOptionsFrom(opts.config)),
        );
  const tty = process.stderr.isTTY === true;
  const outcomes: WorkloadOutcome[] = [];
  try {
    for (const [i, file] of files.entries()) {
      const started = performance.now();
      const seconds = () => (performance.now() - started) / 1000;
      const loaded = await loadManifest(file);
      const label = `[${i + 1}/${files.length}] ${file}`;
      if ('error' in loaded) {
        outcomes.push({
          kind: 'error',
          file,
          workloadId: path.basename(file, '.json'),
          seconds: seconds(),
          reason: `invalid manifest: ${loaded.error}`,
        });
        process.stderr.write(`${label}: invalid manifest: ${loaded.error}\n`);
        continue;
      }
      const { manifest } = loaded;
      try {
        // Golden images from the baseline: the same view of the bundle --baseline names for this workload.
        const measured =
          opts.baseline && wantsBaselineGoldens(manifest)
            ? await withBaselineGoldens(manifest, await baselineBundle(opts.baseline, opts.config.token)(manifest.id))
            : manifest;
        const run = await runWorkload(
          runtime,
          measured,
          opts.out,
          (fraction, message) => {
            if (tty) process.stderr.write(`\r\x1b[2K${label} ${Math.round(fraction * 100)}% ${message}`);
          },
          { jobMayFollow: i < files.length - 1 },
        );
        outcomes.push({
          kind: 'bundle',
          file,
          workloadId: manifest.id,
          skill: manifest.skill,
          bundleId: run.bundleId,
          dir: run.dir,
          seconds: seconds(),
          gates: run.gates,
          verdicts: run.envelope.claimVerdicts,
          baseline: { status: 'not-compared' },
        });
        const failed = run.gates.filter((g) => g.verdict === 'FAIL').length;
        const ranOn = run.envelope.captureSessions[0]?.adapterClass;
        if (manifest.requires?.adapterClass && ranOn !== manifest.requires.adapterClass) {
          process.stderr.write(
            `${tty ? '\r\x1b[2K' : ''}${label}: requires a ${manifest.requires.adapterClass} adapter, ran on this ${ranOn} one: its timing gates are INSUFFICIENT_EVIDENCE\n`,
          );
        }
        process.stderr.write(
          `${tty ? '\r\x1b[2K' : ''}${label}: ${run.bundleId} (${run.gates.length - failed}/${run.gates.length} gates not failed, ${seconds().toFixed(1)} s)\n`,
        );
      } catch (err) {
        const { kind, reason } = failureOf(err);
        if (leavesBrowserInDoubt(kind)) await runtime.restartBrowser();
        outcomes.push({ kind: 'error', file, workloadId: manifest.id, seconds: seconds(), reason: `${kind}: ${reason}` });
        process.stderr.write(`${tty ? '\r\x1b[2K' : ''}${label}: not measured (${kind}): ${reason}\n`);
      }
    }
  } finally {
    await runtime.close();
  }
  const regressed = opts.baseline ? await compareWithBaseline(outcomes, baselineSource(opts.baseline, opts.config.token)) : false;
  const notMeasured = outcomes.some((o) => o.kind === 'error');
  const ledgers = await loadLedgers();
  const decisions = runDecisions(
    ledgers,
    outcomes.flatMap((o) => (o.kind === 'bundle' ? [{ workloadId: o.workloadId, bundleId: o.bundleId, gates: o.gates }] : [])),
    outcomes.map((o) => o.workloadId),
  );
  const fails = (v: string) => v === 'FAIL' || (opts.strict && v === 'INSUFFICIENT_EVIDENCE');
  const gateFailed =
    outcomes.some((o) => o.kind === 'bundle' && o.gates.some((g) => fails(g.verdict))) || decisions.some((d) => fails(d.verdict));
  const code = notMeasured ? EXIT.notDone : gateFailed ? EXIT.failed : regressed ? EXIT.regressed : EXIT.ok;
  const summary = summaryMarkdown(outcomes, code, ledgers, decisions);
  const results = runResults(outcomes, {
    outDir: opts.out,
    version: packageVersion(),
    startedAt,
    finishedAt: new Date().toISOString(),
    exitCode: code,
    strict: opts.strict,
    baseline: opts.baseline,
    decisions,
  });
  await writeFile(path.join(opts.out, 'junit.xml'), junitXml(outcomes, opts.strict, decisions));
  await writeFile(path.join(opts.out, 'summary.md'), summary);
  await writeFile(path.join(opts.out, 'results.json'), `${JSON.stringify(results, null, 2)}\n`);
  if (opts.report) process.stderr.write(`report: ${await writeHtmlReport(opts.out, outcomes, code)}\n`);
  await reportToGitHub(process.env, summary, outcomes, opts.strict);
  for (const o of outcomes) if (o.kind === 'error') process.stderr.write(`not measured: ${o.file}: ${o.reason}\n`);
  return code;
}

/** Every measured workload against its baseline; prints each regression and says whether any gate regressed. */
async function compareWithBaseline(outcomes: WorkloadOutcome[], source: BaselineSource): Promise<boolean> {
  let any = false;
  for (const o of outcomes) {
    if (o.kind !== 'bundle') continue;
    const base = await source(o.workloadId);
    if (!base) {
      process.stderr.write(`baseline: ${o.workloadId} has none; not compared\n`);
      o.baseline = { status: 'no-baseline' };
      continue;
    }
    const found = baselineRegressions(base.gates.map(gatePoint), o.gates.map(gatePoint));
    o.baseline = { status: 'compared', baselineBundleId: base.bundleId, regressions: found };
    for (const r of found) process.stderr.write(`baseline: ${o.workloadId}: ${r.gate} regressed against ${base.bundleId}: ${r.reason}\n`);
    if (found.length === 0) process.stderr.write(`baseline: ${o.workloadId}: no gate regressed against ${base.bundleId}\n`);
    any ||= found.length > 0;
  }
  return any;
}
