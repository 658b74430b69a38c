import { readFileSync, realpathSync, statSync } from 'node:fs';
import path from 'node:path';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { MODULE_LIMITS, normalPath, type WorkloadFiles } from '../../schemas/workload-files.js';
import { bundleModule, type ModuleBundle, type ReadWorkloadFile } from './bundle-module.js';

/**
 * The files a workload reads beside its manifest (a module's source closure, golden images),
 * gathered once where the manifest is (the CLI's folder, an uploaded archive) and carried in the
 * manifest's `files`, so a worker anywhere bundles exactly these and the bundle hashes them.
 */

export class WorkloadFilesError extends Error {
  constructor(
    message: string,
    readonly field: string,
  ) {
    super(message);
  }
}

/** Whether the manifest names files beside it. */
export const needsFiles = (m: WorkloadManifest) => m.graph.kind === 'module' || Object.values(m.goldens ?? {}).some((g) => 'file' in g);

/** Files under `root` by relative path: plain files only, no path (or symlink) leading out of it. */
export function readFromFolder(root: string): ReadWorkloadFile {
  const realRoot = realpathSync(root);
  return (relative) => {
    if (relative.split('/').some((s) => s === '..' || s === '') || path.isAbsolute(relative)) return undefined;
    try {
      const real = realpathSync(path.join(realRoot, relative));
      const rel = path.relative(realRoot, real);
      if (rel === '' || rel.startsWith('..') || path.isAbsolute(rel) || !statSync(real).isFile()) return undefined;
      if (statSync(real).size > MODULE_LIMITS.maxFileBytes)
        throw new WorkloadFilesError(`${relative} is larger than ${MODULE_LIMITS.maxFileBytes} bytes`, 'files');
      return readFileSync(real);
    } catch (err) {
      if (err instanceof WorkloadFilesError) throw err;
      return undefined;
    }
  };
}

/** Files a manifest carries, by normalised path. */
export function readFromFiles(files: WorkloadFiles | undefined): ReadWorkloadFile {
  const byPath = new Map(Object.entries(files ?? {}).map(([p, b64]) => [normalPath(p), b64]));
  return (relative) => {
    const b64 = byPath.get(relative);
    return b64 === undefined ? undefined : Buffer.from(b64, 'base64');
  };
}

/** The module bundled from what `read` gives; the manifest's entry is relative to its folder. */
export function bundleOf(manifest: WorkloadManifest, read: ReadWorkloadFile): Promise<ModuleBundle> {
  if (manifest.graph.kind !== 'module') throw new Error(`a ${manifest.graph.kind} graph has no module`);
  return bundleModule(normalPath(manifest.graph.entry), read);
}

/**
 * The manifest with `files` holding what it reads: the module's source closure (found by bundling
 * it) and its golden images. Throws WorkloadFilesError (or the module's build error) naming the file.
 */
export async function attachFiles(manifest: WorkloadManifest, read: ReadWorkloadFile): Promise<WorkloadManifest> {
  const files = new Map<string, Uint8Array>();
  if (manifest.graph.kind === 'module') for (const [p, bytes] of (await bundleOf(manifest, read)).sources) files.set(p, bytes);
  for (const [name, golden] of Object.entries(manifest.goldens ?? {})) {
    if (!('file' in golden)) continue;
    const bytes = read(normalPath(golden.file));
    if (!bytes) throw new WorkloadFilesError(`golden image ${golden.file} not found beside the manifest`, `goldens.${name}.file`);
    files.set(normalPath(golden.file), bytes);
  }
  if (files.size > MODULE_LIMITS.maxFiles)
    throw new WorkloadFilesError(`the workload reads ${files.size} files, more than ${MODULE_LIMITS.maxFiles}`, 'files');
  const total = [...files.values()].reduce((n, b) => n + b.byteLength, 0);
  if (total > MODULE_LIMITS.maxTotalBytes)
    throw new WorkloadFilesError(`the workload's files hold ${total} bytes, more than ${MODULE_LIMITS.maxTotalBytes}`, 'files');
  const attached = WorkloadManifest.safeParse({
    ...manifest,
    files: Object.fromEntries([...files].map(([p, b]) => [p, Buffer.from(b).toString('base64')])),
  });
  if (!attached.success)
    throw new WorkloadFilesError(
      attached.error.issues.map((i) => `${i.path.join('.')}: ${i.message}`).join('; '),
      attached.error.issues[0]?.path.join('.') ?? 'files',
    );
  return attached.data;
}
