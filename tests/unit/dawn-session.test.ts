import { mkdtemp, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { z } from 'zod';
import { PageCallError } from '../../server/browser/page-session.js';
import { DawnSession, IpcIngest } from '../../server/dawn/dawn-session.js';

/**
 * The session's side of the page protocol, against a stand-in page process that speaks it: no GPU
 * is needed to check replies, errors, readback delivery, timeouts and a page that dies.
 */
const PAGE = `
const calls = {
  echo: (x) => x,
  fail: () => { throw new Error('graph build failed'); },
  lost: () => { throw new Error('mapAsync failed'); },
  deviceLost: () => globalThis.lostReason ?? null,
  loseDevice: () => { globalThis.lostReason = 'destroyed: test'; },
  readback: (url) => { process.send({ ingest: url + '/r0', bytes: new Uint8Array([1, 2, 3]) }); return 3; },
  hang: () => new Promise(() => {}),
  exit: () => process.exit(7),
};
process.on('message', async (m) => {
  try { process.send({ id: m.id, value: await calls[m.name](...m.args) }); }
  catch (e) { process.send({ id: m.id, error: e.message }); }
});
process.send({ ready: true });
`;

describe('DawnSession (a stand-in page process)', () => {
  let script: string;
  const open = (ingest = new IpcIngest()) => DawnSession.open(ingest, { script, env: process.env, timeoutMs: 30_000 });

  beforeAll(async () => {
    script = path.join(await mkdtemp(path.join(os.tmpdir(), 're-dawn-session-')), 'page.cjs');
    await writeFile(script, PAGE);
  });

  it('returns validated replies and refuses malformed ones', async () => {
    const s = await open();
    try {
      expect(await s.call('echo', [{ a: 1 }], z.object({ a: z.number() }))).toEqual({ a: 1 });
      await expect(s.call('echo', ['x'], z.number())).rejects.toMatchObject({ kind: 'protocol' });
    } finally {
      await s.close();
    }
  });

  it('reports a page error, and blames a lost device when the page heard one', async () => {
    const s = await open();
    try {
      await expect(s.call('fail', [], z.unknown())).rejects.toMatchObject({
        kind: 'page-error',
        message: 'page call fail failed: graph build failed',
      });
      await s.call('loseDevice', [], z.unknown());
      await expect(s.call('lost', [], z.unknown())).rejects.toMatchObject({
        kind: 'device-lost',
        message: expect.stringContaining('device lost (destroyed: test)'),
      });
    } finally {
      await s.close();
    }
  });

  it('delivers readback bytes to the ingest slot the page was given', async () => {
    const ingest = new IpcIngest();
    const s = await open(ingest);
    const slot = ingest.openIngest();
    try {
      expect(await s.call('readback', [slot.url], z.number())).toBe(3);
      expect([...(slot.take('r0') ?? [])]).toEqual([1, 2, 3]);
    } finally {
      slot.close();
      await s.close();
    }
  });

  it('kills the page on a timeout, and later calls fail the same way', async () => {
    const s = await open();
    await expect(s.call('hang', [], z.unknown(), 300)).rejects.toMatchObject({
      kind: 'timeout',
      message: 'timeout: page call hang exceeded 300 ms',
    });
    await expect(s.call('echo', [1], z.number())).rejects.toMatchObject({ kind: 'timeout' });
  });

  it('fails a call whose page process died', async () => {
    const s = await open();
    const err = await s.call('exit', [], z.unknown()).catch((e: unknown) => e);
    expect(err).toBeInstanceOf(PageCallError);
    expect(err).toMatchObject({ kind: 'browser-gone', message: expect.stringContaining('code 7') });
  });
});
