import { mkdir, open, rename, rm, stat } from 'node:fs/promises';
import path from 'node:path';
import { crashPoint } from '../fault-injection.js';
import type { BuiltBundle } from './build-bundle.js';
import { verifyBundle } from './verify-bundle.js';

async function writeDurably(file: string, body: Buffer): Promise<void> {
  await mkdir(path.dirname(file), { recursive: true });
  const handle = await open(file, 'wx');
  try {
    await handle.writeFile(body);
    await handle.sync();
  } finally {
    await handle.close();
  }
}

/** A rename is durable once the folder holding the entry is synced (POSIX leaves it to the caller). */
async function syncFolder(dir: string): Promise<void> {
  const handle = await open(dir, 'r');
  try {
    await handle.sync();
  } finally {
    await handle.close();
  }
}

const tempDirOf = (outDir: string, bundleId: string) => path.join(outDir, `.tmp-${bundleId}`);

/**
 * Write into a temporary sibling folder, verify it there, then rename into place: a reader sees
 * either no bundle or a whole, verified one. Returns the final folder. On any failure (a full disk
 * included) the temporary folder is removed before the error is rethrown.
 */
export async function writeBundle(bundle: BuiltBundle, outDir: string): Promise<string> {
  const finalDir = path.join(outDir, bundle.bundleId);
  const tempDir = tempDirOf(outDir, bundle.bundleId);
  await mkdir(outDir, { recursive: true });
  try {
    // Files are independent until the envelope, which lists them: written and synced all at once, then the envelope.
    await Promise.all(bundle.files.map((f) => writeDurably(path.join(tempDir, f.path), f.body)));
    await writeDurably(path.join(tempDir, 'evidence-manifest.json'), Buffer.from(`${JSON.stringify(bundle.envelope, null, 2)}\n`));
    const check = await verifyBundle(tempDir);
    if (!check.ok) throw new Error(`bundle failed verification after writing: ${check.problems.join('; ')}`);
    crashPoint('bundle-temp');
    await rename(tempDir, finalDir);
    await syncFolder(outDir);
  } catch (err) {
    await rm(tempDir, { recursive: true, force: true });
    throw err;
  }
  crashPoint('bundle-renamed');
  return finalDir;
}

/**
 * Remove what an attempt that never committed left of a bundle: the folder renamed into place and
 * the temporary one, whichever exists (a process can die before, during or after the rename).
 * True when there was something to remove.
 */
export async function removeUncommittedBundle(outDir: string, bundleId: string): Promise<boolean> {
  const dirs = [path.join(outDir, bundleId), tempDirOf(outDir, bundleId)];
  const found = await Promise.all(
    dirs.map((d) =>
      stat(d).then(
        () => true,
        () => false,
      ),
    ),
  );
  for (const d of dirs) await rm(d, { recursive: true, force: true });
  return found.some(Boolean);
}
