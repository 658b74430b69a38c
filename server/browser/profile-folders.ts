import { mkdir, mkdtemp, readdir, readFile, rm, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';

/**
 * Chromium profile folders, one per launch under the OS temp dir (about 6 MB each). A process
 * killed outright (SIGKILL, the OOM killer) cannot remove its own, so each folder names the process
 * that launched it, and a launch removes the folders of launchers that are gone.
 */
const PREFIX = 're-chromium-profile-';
const OWNER_FILE = 'render-evidence-owner.json';

interface Owner {
  pid: number;
  host: string;
}

/**
 * Chromium makes its singleton socket at `<temp dir>/.org.chromium.Chromium.XXXXXX/SingletonSocket`,
 * and a Unix socket path holds at most 108 bytes (sun_path): under a longer temp dir Chromium exits as
 * it starts, and puppeteer reports only "Target closed". Here 62 bytes started and 63 did not.
 */
export const MAX_TEMP_DIR_BYTES = 108 - '/.org.chromium.Chromium.XXXXXX/SingletonSocket'.length;

/** Why Chromium cannot start under the temp dir `dir`, or undefined when it can. */
export function tempDirProblem(dir = os.tmpdir()): string | undefined {
  const bytes = Buffer.byteLength(dir);
  if (bytes <= MAX_TEMP_DIR_BYTES) return undefined;
  return `the temp dir ${dir} is ${bytes} bytes long and Chromium's singleton socket under it allows at most ${MAX_TEMP_DIR_BYTES}: set TMPDIR to a shorter folder`;
}

/**
 * The profile's Chromium preferences: network prediction off. With it on, a navigation the page
 * starts opens TCP connections to its target before request interception aborts the request (two
 * to a loopback server here, none with it off): a page could probe hosts and ports it may not reach.
 */
const PREFERENCES = { net: { network_prediction_options: 2 } };

/** A fresh profile folder under `root`, marked with this process as its owner. */
export async function createProfile(root = os.tmpdir()): Promise<string> {
  const dir = await mkdtemp(path.join(root, PREFIX));
  const owner: Owner = { pid: process.pid, host: os.hostname() };
  await writeFile(path.join(dir, OWNER_FILE), JSON.stringify(owner));
  await mkdir(path.join(dir, 'Default'));
  await writeFile(path.join(dir, 'Default', 'Preferences'), JSON.stringify(PREFERENCES));
  return dir;
}

/** Child processes may still be writing into the profile for a moment after the browser exits. */
export function removeProfile(dir: string): Promise<void> {
  return rm(dir, { recursive: true, force: true, maxRetries: 10, retryDelay: 100 });
}

/** Whether a process with this pid runs on this host (EPERM: it does, as another user). */
export function isRunning(pid: number): boolean {
  try {
    process.kill(pid, 0);
    return true;
  } catch (err) {
    return (err as NodeJS.ErrnoException).code === 'EPERM';
  }
}

async function ownerOf(dir: string): Promise<Owner | undefined> {
  try {
    const o = JSON.parse(await readFile(path.join(dir, OWNER_FILE), 'utf8')) as Partial<Owner>;
    return Number.isInteger(o.pid) && typeof o.host === 'string' ? (o as Owner) : undefined;
  } catch {
    return undefined;
  }
}

/**
 * Remove the profile folders under `root` whose launching process on this host has exited; returns
 * them. A folder without a readable owner (another process may be creating it) or launched on
 * another host (a shared temp dir) is kept.
 */
export async function removeOrphanProfiles(root = os.tmpdir()): Promise<string[]> {
  const host = os.hostname();
  const names = (await readdir(root).catch(() => [] as string[])).filter((n) => n.startsWith(PREFIX));
  const removed: string[] = [];
  for (const name of names) {
    const dir = path.join(root, name);
    const owner = await ownerOf(dir);
    if (!owner || owner.host !== host || isRunning(owner.pid)) continue;
    await removeProfile(dir);
    removed.push(dir);
  }
  return removed;
}
