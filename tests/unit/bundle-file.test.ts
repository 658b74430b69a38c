import { mkdtemp, rm, symlink, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { BundleFileError, parseBundleFile, readBundleFile } from '../../server/bundle/bundle-file.js';

let dir: string;
let outside: string;
beforeAll(async () => {
  dir = await mkdtemp(path.join(os.tmpdir(), 're-bundle-file-'));
  outside = await mkdtemp(path.join(os.tmpdir(), 're-bundle-file-outside-'));
});
afterAll(async () => {
  await rm(dir, { recursive: true, force: true });
  await rm(outside, { recursive: true, force: true });
});

const failure = async (read: Promise<unknown>) => {
  const err = await read.then(
    () => undefined,
    (e: unknown) => e,
  );
  expect(err).toBeInstanceOf(BundleFileError);
  return err as BundleFileError;
};

describe('readBundleFile', () => {
  it('returns the file parsed by the schema its name maps to', async () => {
    const gates = {
      schemaVersion: 2,
      bundleId: 'b',
      gates: [
        {
          id: 'g',
          claim: 'visualCorrectness',
          metric: 'm',
          value: null,
          comparison: '<=',
          threshold: { value: 1, unit: 'ratio', label: 'Authored', source: 'seed' },
          verdict: 'INSUFFICIENT_EVIDENCE',
          reason: 'not measured',
        },
      ],
      configuration: [],
    };
    await writeFile(path.join(dir, 'gates.json'), JSON.stringify(gates));
    expect(await readBundleFile(dir, 'gates.json')).toEqual(gates);
  });

  it('names the file and the zod path of each field that fails the schema', async () => {
    await writeFile(
      path.join(dir, 'render-targets.json'),
      JSON.stringify({ schemaVersion: 2, bundleId: 'b', targets: [{ name: 'NotAnArmView' }] }),
    );
    const err = await failure(readBundleFile(dir, 'render-targets.json'));
    expect(err.file).toBe('render-targets.json');
    expect(err.problems).toContainEqual(expect.stringMatching(/^render-targets\.json targets\.0\.name: /));
    expect(err.message).toContain('render-targets.json targets.0.name: ');
  });

  it('says when the file is missing, not JSON, or leads out of the folder', async () => {
    expect((await failure(readBundleFile(dir, 'frame-trace.json'))).problems).toEqual(['frame-trace.json: missing']);
    await writeFile(path.join(dir, 'renderer-info.json'), '{ "schemaVersion": 2,');
    expect((await failure(readBundleFile(dir, 'renderer-info.json'))).message).toMatch(/^renderer-info\.json: not JSON/);
    await writeFile(path.join(outside, 'write-ledger.json'), '{}');
    await symlink(path.join(outside, 'write-ledger.json'), path.join(dir, 'write-ledger.json'));
    expect((await failure(readBundleFile(dir, 'write-ledger.json'))).problems).toEqual(['write-ledger.json: escapes the bundle folder']);
  });
});

describe('parseBundleFile', () => {
  it('checks a body read elsewhere (an HTTP response) by the same schema', () => {
    expect(() => parseBundleFile('gates.json', JSON.stringify({ schemaVersion: 2, bundleId: 'b', gates: [], configuration: [] }))).toThrow(
      /^gates\.json gates: /,
    );
  });
});
