import { readFile } from 'node:fs/promises';
import { describe, expect, it } from 'vitest';
import { cli } from '../../server/cli/cli.js';
import { EXIT_CODE_MEANINGS } from '../../server/cli/exit-codes.js';
import { SUBCOMMANDS } from '../../server/cli/subcommands.js';
import { runCli } from '../helpers/cli.js';

/** The tool in this process, its output captured (the usage paths start no browser and no service). */
async function inProcess(args: string[]) {
  let stdout = '';
  let stderr = '';
  const code = await cli(args, { stdout: { write: (s: string) => (stdout += s) }, stderr: { write: (s: string) => (stderr += s) } });
  return { code, stdout, stderr };
}

describe('render-evidence CLI conventions', () => {
  it('--help, -h and help print the tool usage with every subcommand and the exit codes, exit 0', async () => {
    for (const flag of ['--help', '-h', 'help']) {
      const r = await inProcess([flag]);
      expect(r.code, flag).toBe(0);
      for (const c of SUBCOMMANDS) expect(r.stdout).toContain(`render-evidence ${c.name}`);
      for (const meaning of Object.values(EXIT_CODE_MEANINGS)) expect(r.stdout).toContain(meaning);
    }
  });

  it.each(SUBCOMMANDS.map((c) => c.name))('%s --help and -h print its usage and every flag it declares, exit 0', async (name) => {
    const c = SUBCOMMANDS.find((x) => x.name === name)!;
    for (const args of [
      [name, '--help'],
      [name, '-h'],
      ['help', name],
    ]) {
      const r = await inProcess(args);
      expect(r.code, args.join(' ')).toBe(0);
      expect(r.stdout).toContain(`usage: render-evidence ${name}`);
      for (const f of Object.keys(c.flags)) expect(r.stdout).toContain(`--${f}`);
      expect(r.stdout).toContain('exit codes:');
    }
  });

  it('a wrong flag is named and the subcommand usage follows, exit 2', async () => {
    const r = await inProcess(['run', 'workloads', '--out', 'x', '--frobnicate']);
    expect(r.code).toBe(2);
    expect(r.stderr).toContain('run: unknown flag --frobnicate');
    expect(r.stderr).toContain('usage: render-evidence run');
    expect(await inProcess(['upload', 'evidence', '--server'])).toMatchObject({
      code: 2,
      stderr: expect.stringContaining('upload: --server needs a value'),
    });
    expect(await inProcess(['verify', 'b', '--strict=yes'])).toMatchObject({
      code: 2,
      stderr: expect.stringContaining('verify: unknown flag --strict'),
    });
    expect(await inProcess(['run', 'w', '--out', 'x', '--report', 'pdf'])).toMatchObject({
      code: 2,
      stderr: expect.stringContaining('run: --report must be html, got pdf'),
    });
  });

  it('verify with no argument says so; run without --out says so; an unknown command is named', async () => {
    expect(await inProcess(['verify'])).toMatchObject({
      code: 2,
      stderr: expect.stringContaining('verify: needs at least one bundle or calibration folder'),
    });
    expect(await inProcess(['run', 'workloads'])).toMatchObject({ code: 2, stderr: expect.stringContaining('run needs --out <dir>') });
    const unknown = await inProcess(['frobnicate']);
    expect(unknown.code).toBe(2);
    expect(unknown.stderr).toContain('unknown command frobnicate');
    expect(unknown.stderr).toContain('usage: render-evidence <command>');
  });

  it('the installed bin: --version prints the package version, run -h its usage, a wrong flag exits 2', async () => {
    const { version } = JSON.parse(await readFile('package.json', 'utf8')) as { version: string };
    expect(await runCli(['--version'])).toMatchObject({ code: 0, stdout: `${version}\n` });
    expect(await runCli(['run', '-h'])).toMatchObject({ code: 0, stdout: expect.stringContaining('usage: render-evidence run') });
    expect(await runCli(['verify', '--nope'])).toMatchObject({ code: 2, stderr: expect.stringContaining('verify: unknown flag --nope') });
  });
});
