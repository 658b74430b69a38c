import { mkdir, writeFile } from 'node:fs/promises';
import path from 'node:path';
import { failureOf, leavesBrowserInDoubt } from '../run/failure.js';
import { DawnRuntime, dawnOptionsFrom } from '../dawn/dawn-runtime.js';
import { RenderRuntime, runtimeOptionsFrom } from '../run/render-runtime.js';
import { runWorkload } from '../run/run-workload.js';
import type { ServiceConfig } from '../config.js';
import { collectManifestFiles, loadManifest } from './manifest-files.js';
import { baselineRegressions, gatePoint } from '../gates/baseline-regressions.js';
import { baselineSource, type BaselineSource } from './baseline-source.js';
import { junitXml, summaryMarkdown, type WorkloadOutcome } from './reports.js';
import { loadLedgers } from '../claims/claims-ledgers.js';

export const EXIT = { ok: 0, gateFailed: 1, notMeasured: 2, regressed: 3 } as const;

/** `--runtime`: Chromium (the default) or the same page in Node on dawn.node. */
const RUN_RUNTIMES = ['chromium', 'dawn'] as const;
export type RunRuntime = (typeof RUN_RUNTIMES)[number];
export const isRunRuntime = (v: unknown): v is RunRuntime => (RUN_RUNTIMES as readonly unknown[]).includes(v);

/** `render-evidence run`: the CI evidence job. Same code path as the service, no server. */
export async function runCommand(inputs: string[], opts: { out: string; strict: boolean; baseline?: string | undefined; runtime?: RunRuntime; config: ServiceConfig }): Promise<number> {
  const files = await collectManifestFiles(inputs);
  if (files.length === 0) {
    process.stderr.write('render-evidence run: no manifest files found\n');
    return EXIT.notMeasured;
  }
  await mkdir(opts.out, { recursive: true });
  const runtime = opts.runtime === 'dawn' ? new DawnRuntime(dawnOptionsFrom(opts.config)) : new RenderRuntime(runtimeOptionsFrom(opts.config));
  const tty = process.stderr.isTTY === true;
  const outcomes: WorkloadOutcome[] = [];
  try {
    for (const [i, file] of files.entries()) {
      const started = performance.now();
      const seconds = () => (performance.now() - started) / 1000;
      const loaded = await loadManifest(file);
      const label = `[${i + 1}/${files.length}] ${file}`;
      if ('error' in loaded) {
        outcomes.push({ kind: 'error', file, workloadId: path.basename(file, '.json'), seconds: seconds(), reason: `invalid manifest: ${loaded.error}` });
        process.stderr.write(`${label}: invalid manifest: ${loaded.error}\n`);
        continue;
      }
      const { manifest } = loaded;
      try {
        const run = await runWorkload(runtime, manifest, opts.out, (fraction, message) => {
          if (tty) process.stderr.write(`\r\x1b[2K${label} ${Math.round(fraction * 100)}% ${message}`);
        });
        outcomes.push({ kind: 'bundle', file, workloadId: manifest.id, skill: manifest.skill, bundleId: run.bundleId, seconds: seconds(), gates: run.gates, verdicts: run.envelope.claimVerdicts });
        const failed = run.gates.filter((g) => g.verdict === 'FAIL').length;
        const ranOn = run.envelope.captureSessions[0]?.adapterClass;
        if (manifest.requires?.adapterClass && ranOn !== manifest.requires.adapterClass) {
          process.stderr.write(`${tty ? '\r\x1b[2K' : ''}${label}: requires a ${manifest.requires.adapterClass} adapter, ran on this ${ranOn} one: its timing gates are INSUFFICIENT_EVIDENCE\n`);
        }
        process.stderr.write(`${tty ? '\r\x1b[2K' : ''}${label}: ${run.bundleId} (${run.gates.length - failed}/${run.gates.length} gates not failed, ${seconds().toFixed(1)} s)\n`);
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
  const gateFailed = outcomes.some((o) => o.kind === 'bundle' && o.gates.some((g) => g.verdict === 'FAIL' || (opts.strict && g.verdict === 'INSUFFICIENT_EVIDENCE')));
  const code = notMeasured ? EXIT.notMeasured : gateFailed ? EXIT.gateFailed : regressed ? EXIT.regressed : EXIT.ok;
  await writeFile(path.join(opts.out, 'junit.xml'), junitXml(outcomes, opts.strict));
  await writeFile(path.join(opts.out, 'summary.md'), summaryMarkdown(outcomes, code, await loadLedgers()));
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
      continue;
    }
    const found = baselineRegressions(base.gates.map(gatePoint), o.gates.map(gatePoint));
    for (const r of found) process.stderr.write(`baseline: ${o.workloadId}: ${r.gate} regressed against ${base.bundleId}: ${r.reason}\n`);
    if (found.length === 0) process.stderr.write(`baseline: ${o.workloadId}: no gate regressed against ${base.bundleId}\n`);
    any ||= found.length > 0;
  }
  return any;
}
