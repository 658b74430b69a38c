import { mkdirSync, mkdtempSync, symlinkSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { describe, expect, it } from 'vitest';
import { resolveInside } from '../../server/bundle/confined-path.js';

describe('resolveInside', () => {
  const data = mkdtempSync(path.join(os.tmpdir(), 're-confine-'));
  const bundle = path.join(data, 'bundles', 'b1');
  mkdirSync(path.join(bundle, 'readbacks'), { recursive: true });
  writeFileSync(path.join(bundle, 'gates.json'), '{}');
  writeFileSync(path.join(bundle, 'readbacks', 'a.bin'), 'x');
  writeFileSync(path.join(data, 'secret.sqlite'), 'secret');
  symlinkSync(path.join(data, 'secret.sqlite'), path.join(bundle, 'linked-out.json'));
  symlinkSync(path.join(data), path.join(bundle, 'dir-out'));
  symlinkSync(path.join(bundle, 'gates.json'), path.join(bundle, 'linked-in.json'));

  it('resolves files that really lie inside, symlinks inside included', async () => {
    expect(await resolveInside(bundle, 'gates.json')).toHaveProperty('file');
    expect(await resolveInside(bundle, 'readbacks/a.bin')).toHaveProperty('file');
    expect(await resolveInside(bundle, 'linked-in.json')).toHaveProperty('file');
  });

  it.each([
    '../../secret.sqlite',
    'readbacks/../../../secret.sqlite',
    '..\\..\\secret.sqlite',
    '/etc/passwd',
    path.join(data, 'secret.sqlite'),
    'gates.json\0.png',
    '',
    '.',
  ])('refuses %j as escaping', async (rel) => {
    expect(await resolveInside(bundle, rel)).toEqual({ refused: 'escapes' });
  });

  it('refuses symlinks whose target lies outside', async () => {
    expect(await resolveInside(bundle, 'linked-out.json')).toEqual({ refused: 'escapes' });
    expect(await resolveInside(bundle, 'dir-out/secret.sqlite')).toEqual({ refused: 'escapes' });
  });

  it('refuses a missing file', async () => {
    expect(await resolveInside(bundle, 'nope.json')).toEqual({ refused: 'missing' });
  });
});
