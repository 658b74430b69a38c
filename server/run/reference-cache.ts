import { mkdir, readFile, rename, rm, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { z } from 'zod';
import type { PlannedArm } from '../../schemas/arm-plan.js';
import { PageReadback, type PageRendererInfo } from '../../schemas/page-protocol.js';
import { digestOf } from '../bundle/digest.js';
import type { ReadbackBytes } from '../measurement.js';

/** Where references are kept between runs: RENDER_EVIDENCE_REFERENCE_CACHE, else the user cache. */
export function referenceCacheDir(): string {
  return (
    process.env.RENDER_EVIDENCE_REFERENCE_CACHE ??
    path.join(process.env.XDG_CACHE_HOME ?? path.join(os.homedir(), '.cache'), 'render-evidence', 'references')
  );
}

/**
 * A reference is identified by everything that determines its pixels: the arm's graph, features
 * and size, the views it reads back, the renderer sources, and the adapter that rendered it.
 */
export function referenceKey(
  arm: PlannedArm,
  info: Pick<PageRendererInfo, 'adapter' | 'threeRevision'>,
  sourceClosureHash: string,
): string {
  return digestOf({
    graph: arm.graph,
    features: arm.features,
    seed: arm.seed,
    width: arm.width,
    height: arm.height,
    // The views it reads back: a reference cached with fewer views does not serve a run that reads more.
    views: arm.readViews ?? 'all',
    sourceClosureHash,
    adapter: info.adapter,
    three: info.threeRevision,
  });
}

const folderOf = (key: string) => path.join(referenceCacheDir(), key.replace('sha256:', ''));
const Meta = z.array(PageReadback);

export async function loadReference(key: string): Promise<ReadbackBytes[] | null> {
  try {
    const dir = folderOf(key);
    const meta = Meta.parse(JSON.parse(await readFile(path.join(dir, 'readbacks.json'), 'utf8')));
    return await Promise.all(
      meta.map(async (m) => {
        const bytes = await readFile(path.join(dir, `${m.slot}.bin`));
        if (bytes.byteLength !== m.byteLength) throw new Error(`cached ${m.name} is truncated`);
        return { ...m, bytes: new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength) };
      }),
    );
  } catch {
    return null;
  }
}

/** Written to a temporary folder and renamed, so a reader never sees half a reference. */
export async function storeReference(key: string, readbacks: ReadbackBytes[]): Promise<void> {
  const dir = folderOf(key);
  const temp = `${dir}.tmp-${process.pid}-${Date.now()}`;
  await mkdir(temp, { recursive: true });
  try {
    for (const r of readbacks) await writeFile(path.join(temp, `${r.slot}.bin`), r.bytes);
    await writeFile(path.join(temp, 'readbacks.json'), JSON.stringify(readbacks.map(({ bytes: _bytes, stored: _stored, ...m }) => m)));
    await rename(temp, dir);
  } catch {
    // Another run stored the same reference first: theirs is as good as ours.
    await rm(temp, { recursive: true, force: true });
  }
}
