import { parseArgs } from 'node:util';
import path from 'node:path';
import { configFromEnv } from '../config.js';
import { verifyFolder } from '../bundle/calibration-bundle.js';
import { CALIBRATE_USAGE, calibrateCommand } from './calibrate-command.js';
import { isRunRuntime, runCommand } from './run-command.js';
import { serveCommand, workerCommand } from './serve-command.js';

const USAGE = `usage:
  render-evidence serve [--port 8080] [--host 127.0.0.1] [--data ./data] [--no-worker]
  render-evidence worker [--data ./data]
  render-evidence run <manifest-or-folder>... --out <dir> [--strict] [--hardware-gpu] [--runtime chromium|dawn] [--baseline <dir or http://server>]
  render-evidence verify <bundle-dir>...
  ${CALIBRATE_USAGE}
queue: RENDER_EVIDENCE_QUEUE=redis://host:6379 puts jobs on BullMQ (API tier and workers on many hosts);
       unset, the embedded SQLite queue in --data. RENDER_EVIDENCE_BUNDLES: the bundle path workers share.
exit codes (run): 0 no gate failed, 1 a gate failed, 2 something could not be measured, 3 a gate regressed against its baseline`;

async function main(argv: string[]): Promise<number> {
  const [command, ...rest] = argv;
  if (command === 'calibrate') return calibrateCommand(rest);
  const { values, positionals } = parseArgs({
    args: rest,
    allowPositionals: true,
    options: {
      port: { type: 'string' },
      host: { type: 'string' },
      data: { type: 'string' },
      out: { type: 'string' },
      strict: { type: 'boolean', default: false },
      baseline: { type: 'string' },
      runtime: { type: 'string', default: 'chromium' },
      'hardware-gpu': { type: 'boolean', default: false },
      'no-worker': { type: 'boolean', default: false },
    },
  });
  const config = configFromEnv({
    ...(values.port ? { port: Number(values.port) } : {}),
    ...(values.host ? { host: values.host } : {}),
    ...(values.data ? { dataDir: path.resolve(values.data) } : {}),
    ...(values['hardware-gpu'] ? { hardwareGpu: true } : {}),
    ...(values['no-worker'] ? { worker: false } : {}),
  });
  switch (command) {
    case 'serve':
      if (!Number.isInteger(config.port) || config.port < 0 || config.port > 65535) throw new UsageError(`--port must be an integer 0-65535, got ${values.port}`);
      await serveCommand(config);
      return 0;
    case 'worker':
      await workerCommand(config);
      return 0;
    case 'run':
      if (!values.out) throw new UsageError('run needs --out <dir>');
      if (positionals.length === 0) throw new UsageError('run needs at least one manifest file or folder');
      if (!isRunRuntime(values.runtime)) throw new UsageError(`--runtime must be chromium or dawn, got ${values.runtime}`);
      return runCommand(positionals, { out: path.resolve(values.out), strict: values.strict ?? false, baseline: values.baseline, runtime: values.runtime, config });
    case 'verify': {
      let bad = 0;
      for (const dir of positionals) {
        const r = await verifyFolder(dir);
        process.stdout.write(r.ok ? `${dir}: verified\n` : `${dir}: CORRUPT\n${r.problems.map((p) => `  ${p}`).join('\n')}\n`);
        if (!r.ok) bad++;
      }
      return positionals.length === 0 ? 2 : bad > 0 ? 1 : 0;
    }
    default:
      throw new UsageError(command ? `unknown command ${command}` : 'no command given');
  }
}

class UsageError extends Error {}

main(process.argv.slice(2)).then(
  (code) => {
    process.exitCode = code;
  },
  (err: unknown) => {
    process.stderr.write(`render-evidence: ${(err as Error).message}\n${err instanceof UsageError ? `${USAGE}\n` : ''}`);
    process.exitCode = 2;
  },
);
