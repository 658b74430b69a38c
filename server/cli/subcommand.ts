import { parseArgs } from 'node:util';
import { exitCodesText } from './exit-codes.js';

/** One flag of a subcommand; its usage line and the parser's option are both made from this. */
export interface Flag {
  type: 'string' | 'boolean';
  /** How usage shows a string flag's value: `--out <dir>`. */
  value?: string;
  description: string;
  /** A string flag the subcommand cannot run without. */
  required?: boolean;
}

export type FlagValues<F extends Record<string, Flag>> = {
  [K in keyof F]: F[K]['type'] extends 'boolean' ? boolean : F[K]['required'] extends true ? string : string | undefined;
};

/**
 * A subcommand declares its usage, positionals and flags; help, flag parsing and usage errors come
 * from the declaration, so adding one is one module and one entry in SUBCOMMANDS.
 */
export interface Subcommand<F extends Record<string, Flag> = Record<string, Flag>> {
  name: string;
  /** One line for the tool's help. */
  summary: string;
  /** Positional arguments as usage shows them (`<bundle-dir>...`), how many it needs, and what to say when fewer are given. */
  positionals?: { usage: string; min: number; missing: string };
  flags: F;
  /** Lines printed after the flags: environment variables, examples. */
  notes?: string[];
  /** `args` is the command line after the subcommand's name, for a subcommand that parses its own (once they passed the declared flags). */
  run(args: { flags: FlagValues<F>; positionals: string[]; args: string[] }): Promise<number>;
}

export function defineSubcommand<F extends Record<string, Flag>>(command: Subcommand<F>): Subcommand<F> {
  return command;
}

/** Wrong usage: the message names what was wrong, and the subcommand's usage follows it. */
export class UsageError extends Error {
  constructor(
    message: string,
    readonly command?: Subcommand,
  ) {
    super(message);
  }
}

const flagLabel = (name: string, f: Flag) => `--${name}${f.type === 'string' ? ` ${f.value ?? '<value>'}` : ''}`;

export function synopsis(c: Subcommand): string {
  const flags = Object.entries(c.flags).map(([name, f]) => (f.required ? flagLabel(name, f) : `[${flagLabel(name, f)}]`));
  return ['render-evidence', c.name, ...(c.positionals ? [c.positionals.usage] : []), ...flags].join(' ');
}

export function usageOf(c: Subcommand): string {
  const rows: [string, string][] = [
    ...Object.entries(c.flags).map(([name, f]): [string, string] => [
      flagLabel(name, f),
      `${f.description}${f.required ? ' (required)' : ''}`,
    ]),
    ['-h, --help', 'print this help'],
  ];
  const width = Math.max(...rows.map(([l]) => l.length));
  return [
    `usage: ${synopsis(c)}`,
    '',
    c.summary,
    '',
    'flags:',
    ...rows.map(([l, d]) => `  ${l.padEnd(width)}  ${d}`),
    ...(c.notes?.length ? ['', ...c.notes] : []),
    '',
    exitCodesText(),
  ].join('\n');
}

/** `--help` or `-h` before a `--` separator. */
export const wantsHelp = (args: string[]) => {
  const end = args.indexOf('--');
  return (end < 0 ? args : args.slice(0, end)).some((a) => a === '--help' || a === '-h');
};

/** Parse a subcommand's arguments against its declaration; every refusal is a UsageError naming the flag. */
export function parseSubcommand<F extends Record<string, Flag>>(
  c: Subcommand<F>,
  args: string[],
): { flags: FlagValues<F>; positionals: string[]; args: string[] } {
  const options = Object.fromEntries(Object.entries(c.flags).map(([name, f]) => [name, { type: f.type }]));
  let parsed: ReturnType<typeof parseArgs>;
  try {
    parsed = parseArgs({ args, options, allowPositionals: true, strict: true });
  } catch (err) {
    const e = err as Error & { code?: string };
    const flag = /'([^']+)'/.exec(e.message)?.[1]?.split(' ')[0] ?? '';
    if (e.code === 'ERR_PARSE_ARGS_UNKNOWN_OPTION') throw new UsageError(`${c.name}: unknown flag ${flag}`, c as unknown as Subcommand);
    if (e.code === 'ERR_PARSE_ARGS_INVALID_OPTION_VALUE')
      throw new UsageError(
        `${c.name}: ${flag} ${c.flags[flag.replace(/^--/, '')]?.type === 'boolean' ? 'takes no value' : 'needs a value'}`,
        c as unknown as Subcommand,
      );
    throw new UsageError(`${c.name}: ${e.message}`, c as unknown as Subcommand);
  }
  for (const [name, f] of Object.entries(c.flags)) {
    if (f.required && parsed.values[name] === undefined)
      throw new UsageError(`${c.name} needs ${flagLabel(name, f)}`, c as unknown as Subcommand);
  }
  if (c.positionals && parsed.positionals.length < c.positionals.min)
    throw new UsageError(`${c.name}: ${c.positionals.missing}`, c as unknown as Subcommand);
  if (!c.positionals && parsed.positionals.length > 0)
    throw new UsageError(`${c.name} takes no arguments, got ${parsed.positionals.join(' ')}`, c as unknown as Subcommand);
  const values = Object.fromEntries(
    Object.entries(c.flags).map(([name, f]) => [name, parsed.values[name] ?? (f.type === 'boolean' ? false : undefined)]),
  );
  return { flags: values as FlagValues<F>, positionals: parsed.positionals, args };
}
