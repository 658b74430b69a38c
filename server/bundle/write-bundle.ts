import { mkdir, open, rename, rm } from 'node:fs/promises';
import path from 'node:path';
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

/**
 * Write into a temporary sibling folder, verify it there, then rename into place: a reader sees
 * either no bundle or a whole, verified one. Returns the final folder.
 */
export async function writeBundle(bundle: BuiltBundle, outDir: string): Promise<string> {
  const finalDir = path.join(outDir, bundle.bundleId);
  const tempDir = path.join(outDir, `.tmp-${bundle.bundleId}`);
  await mkdir(outDir, { recursive: true });
  try {
    for (const f of bundle.files) await writeDurably(path.join(tempDir, f.path), f.body);
    await writeDurably(path.join(tempDir, 'evidence-manifest.json'), Buffer.from(`${JSON.stringify(bundle.envelope, null, 2)}\n`));
    const check = await verifyBundle(tempDir);
    if (!check.ok) throw new Error(`bundle failed verification after writing: ${check.problems.join('; ')}`);
    await rename(tempDir, finalDir);
    return finalDir;
  } catch (err) {
    await rm(tempDir, { recursive: true, force: true });
    throw err;
  }
}
