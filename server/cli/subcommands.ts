import { runSubcommand } from './run-command.js';
import { serveSubcommand, workerSubcommand } from './serve-command.js';
import { defineSubcommand, type Subcommand } from './subcommand.js';
import { uploadSubcommand } from './upload-command.js';
import { verifySubcommand } from './verify-command.js';

/** calibrate parses its own arguments; its flags are declared here so help and the flag check know them. */
const calibrateSubcommand = defineSubcommand({
  name: 'calibrate',
  summary:
    'A/A self-check: identical arms of a workload measured N times through the stop rule on this adapter, written as a folder verify checks',
  positionals: { usage: '[<manifest>]', min: 0, missing: '' },
  flags: {
    runs: { type: 'string', value: '<N>', description: "how many runs, 2-200 (default the manifest's calibration.runs, else 20)" },
    out: { type: 'string', value: '<dir>', description: 'where the calibration folder is written (default ./calibration)' },
    'hardware-gpu': { type: 'boolean', description: 'use the real GPU adapter instead of SwiftShader' },
  },
  // The run stack (Chromium driver, mechanisms, bundle writer) is loaded by the command that renders, not by the tool's table.
  run: async ({ args }) => (await import('./calibrate-command.js')).calibrateCommand(args),
});

/** Every subcommand of the tool, in the order help lists them: a new one is one entry here. */
export const SUBCOMMANDS: Subcommand[] = [
  serveSubcommand,
  workerSubcommand,
  runSubcommand,
  verifySubcommand,
  uploadSubcommand,
  calibrateSubcommand,
] as unknown as Subcommand[];
