import { packageVersion } from '../package-info.js';
import { EXIT, exitCodesText } from './exit-codes.js';
import { parseSubcommand, synopsis, UsageError, usageOf, wantsHelp } from './subcommand.js';
import { SUBCOMMANDS } from './subcommands.js';

function toolUsage(): string {
  const width = Math.max(...SUBCOMMANDS.map((c) => c.name.length));
  return [
    'usage: render-evidence <command> [flags]   (render-evidence <command> --help for its flags)',
    '',
    'commands:',
    ...SUBCOMMANDS.map((c) => `  ${c.name.padEnd(width)}  ${c.summary}`),
    '',
    ...SUBCOMMANDS.map((c) => `  ${synopsis(c)}`),
    '',
    '  render-evidence --version   print the version',
    '',
    exitCodesText(),
  ].join('\n');
}

interface Io {
  stdout: { write(s: string): unknown };
  stderr: { write(s: string): unknown };
}

async function dispatch(argv: string[], io: Io): Promise<number> {
  const [name, ...rest] = argv;
  if (name === '--version') {
    io.stdout.write(`${packageVersion()}\n`);
    return EXIT.ok;
  }
  if (name === '--help' || name === '-h' || name === 'help') {
    const about = name === 'help' ? SUBCOMMANDS.find((c) => c.name === rest[0]) : undefined;
    io.stdout.write(`${about ? usageOf(about) : toolUsage()}\n`);
    return EXIT.ok;
  }
  if (name === undefined) throw new UsageError('no command given');
  const command = SUBCOMMANDS.find((c) => c.name === name);
  if (!command) throw new UsageError(name.startsWith('-') ? `unknown flag ${name}` : `unknown command ${name}`);
  if (wantsHelp(rest)) {
    io.stdout.write(`${usageOf(command)}\n`);
    return EXIT.ok;
  }
  try {
    return await command.run(parseSubcommand(command, rest));
  } catch (err) {
    // A subcommand's own usage check (a flag's value out of range, say) prints that subcommand's usage.
    if (err instanceof UsageError && !err.command) throw new UsageError(err.message, command);
    throw err;
  }
}

/** The tool: runs one command line and returns its exit code; a refusal is one line to stderr (with the usage when it was wrong usage). */
export async function cli(argv: string[], io: Io = process): Promise<number> {
  try {
    return await dispatch(argv, io);
  } catch (err) {
    const usage = err instanceof UsageError ? `\n${err.command ? usageOf(err.command) : toolUsage()}\n` : '\n';
    io.stderr.write(`render-evidence: ${(err as Error).message}${usage}`);
    return EXIT.notDone;
  }
}
