import type { Subcommand } from './subcommand.js';
import { runSubcommand } from './run-command.js';
import { serveSubcommand, workerSubcommand } from './serve-command.js';
import { uploadSubcommand } from './upload-command.js';
import { verifySubcommand } from './verify-command.js';

/** Every subcommand of the tool, in the order help lists them: a new one is one entry here. */
export const SUBCOMMANDS: Subcommand[] = [serveSubcommand, workerSubcommand, runSubcommand, verifySubcommand, uploadSubcommand] as unknown as Subcommand[];
