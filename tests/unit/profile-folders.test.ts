import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { describe, expect, it } from 'vitest';
import { createProfile, MAX_TEMP_DIR_BYTES, removeOrphanProfiles, tempDirProblem } from '../../server/browser/profile-folders.js';

/** A pid no process has any more: a child that has exited and been reaped. */
const exitedPid = () => spawnSync(process.execPath, ['-e', '']).pid;

/** A profile folder under `root` as another launcher left it. */
function leftProfile(root: string, name: string, owner?: unknown): string {
  const dir = path.join(root, `re-chromium-profile-${name}`);
  mkdirSync(path.join(dir, 'Default'), { recursive: true });
  if (owner !== undefined) writeFileSync(path.join(dir, 'render-evidence-owner.json'), JSON.stringify(owner));
  return dir;
}

describe('Chromium profile folders', () => {
  it('names this process as the owner of a profile it creates, with network prediction off', async () => {
    const root = mkdtempSync(path.join(os.tmpdir(), 're-profiles-'));
    const dir = await createProfile(root);
    expect(path.basename(dir)).toMatch(/^re-chromium-profile-/);
    expect(JSON.parse(readFileSync(path.join(dir, 'render-evidence-owner.json'), 'utf8'))).toEqual({
      pid: process.pid,
      host: os.hostname(),
    });
    // Network prediction off: no preconnect to a navigation's target (tests/e2e/security.test.ts).
    expect(JSON.parse(readFileSync(path.join(dir, 'Default', 'Preferences'), 'utf8'))).toEqual({ net: { network_prediction_options: 2 } });
  });

  it('removes only the profiles whose launcher on this host has exited', async () => {
    const root = mkdtempSync(path.join(os.tmpdir(), 're-profiles-'));
    const host = os.hostname();
    const dead = leftProfile(root, 'dead', { pid: exitedPid(), host });
    const live = await createProfile(root);
    const elsewhere = leftProfile(root, 'elsewhere', { pid: exitedPid(), host: `${host}-other` });
    const creating = leftProfile(root, 'creating');
    const garbled = leftProfile(root, 'garbled', { pid: 'x', host });
    const unrelated = path.join(root, 're-data-dead');
    mkdirSync(unrelated);
    writeFileSync(path.join(unrelated, 'render-evidence-owner.json'), JSON.stringify({ pid: exitedPid(), host }));

    expect(await removeOrphanProfiles(root)).toEqual([dead]);
    expect([dead, live, elsewhere, creating, garbled, unrelated].map(existsSync)).toEqual([false, true, true, true, true, true]);
    expect(await removeOrphanProfiles(root)).toEqual([]);
  });

  it('finds nothing under a folder that does not exist', async () => {
    expect(await removeOrphanProfiles(path.join(os.tmpdir(), 're-profiles-none', 'missing'))).toEqual([]);
  });

  it("refuses a temp dir too long for Chromium's singleton socket, naming TMPDIR and the limit", () => {
    expect(MAX_TEMP_DIR_BYTES).toBe(62);
    const at = (bytes: number) => `/${'x'.repeat(bytes - 1)}`;
    expect(tempDirProblem('/tmp')).toBeUndefined();
    expect(tempDirProblem(at(62))).toBeUndefined();
    expect(tempDirProblem(at(63))).toMatch(/63 bytes long .* at most 62: set TMPDIR/);
    // Bytes, not characters: 31 two-byte characters are 62 bytes plus the slash.
    expect(tempDirProblem(`/${'é'.repeat(31)}`)).toMatch(/63 bytes/);
  });
});
