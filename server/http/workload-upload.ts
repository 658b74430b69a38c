import { readFile } from 'node:fs/promises';
import path from 'node:path';
import type { Readable } from 'node:stream';
import type { FastifyRequest } from 'fastify';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { BaselineGoldenError, withBaselineGoldens } from '../module/baseline-golden.js';
import { ModuleBuildError } from '../module/bundle-module.js';
import { readWorkloadArchive, type WorkloadArchive, WorkloadArchiveRefused } from '../module/workload-archive.js';
import { attachFiles, WorkloadFilesError } from '../module/workload-files.js';
import type { BundleIndex } from '../store/bundle-index.js';

/**
 * Workloads that bring their own code. A module runs only where the operator allows it, and arrives
 * as a .tar.gz of its manifest and files: the archive is read here and replaced by the manifest with
 * its files attached, which is then validated and queued like any other.
 */

export interface Refusal {
  status: 400 | 403 | 413;
  body: { error: string; issues?: { path: string; message: string }[] };
}

const NOT_ALLOWED: Refusal = {
  status: 403,
  body: {
    error:
      'workloads with their own code (a module graph, a .tar.gz upload) are not accepted here: the operator enables them with RENDER_EVIDENCE_ALLOW_MODULES=1',
  },
};

const invalid = (path: string, message: string): Refusal => ({
  status: 400,
  body: { error: `invalid body: ${path}: ${message}`, issues: [{ path, message }] },
});

/** A JSON body naming a module: refused unless modules are allowed, and then only with its files attached. */
export function moduleRefusal(body: unknown, allowModules: boolean): Refusal | undefined {
  const graph = (body as { graph?: { kind?: unknown } } | null)?.graph;
  if (graph?.kind !== 'module') return undefined;
  if (!allowModules) return NOT_ALLOWED;
  if ((body as { files?: unknown }).files === undefined)
    return invalid('files', 'a module workload is uploaded as a .tar.gz of manifest.json and its files (content-type application/gzip)');
  return undefined;
}

/** Read the archive in `req.body` and put its manifest, files attached, in its place; or say why not. */
export async function manifestFromArchive(req: FastifyRequest, allowModules: boolean): Promise<Refusal | undefined> {
  if (!allowModules) {
    (req.body as Readable).resume();
    return NOT_ALLOWED;
  }
  let archive: WorkloadArchive;
  try {
    archive = await readWorkloadArchive(req.body as Readable);
  } catch (err) {
    if (err instanceof WorkloadArchiveRefused)
      return { status: err.tooLarge ? 413 : 400, body: { error: `workload archive refused: ${err.message}` } };
    throw err;
  }
  let raw: unknown;
  try {
    raw = JSON.parse(archive.manifest.toString('utf8'));
  } catch (err) {
    return invalid('manifest.json', `not valid JSON: ${(err as Error).message}`);
  }
  const parsed = WorkloadManifest.safeParse(raw);
  if (!parsed.success) {
    const issues = parsed.error.issues.map((i) => ({ path: i.path.join('.') || '(root)', message: i.message }));
    return { status: 400, body: { error: `invalid body: ${issues.map((i) => `${i.path}: ${i.message}`).join('; ')}`, issues } };
  }
  try {
    req.body = await attachFiles(parsed.data, (p) => archive.files.get(p));
  } catch (err) {
    if (err instanceof WorkloadFilesError) return invalid(err.field, err.message);
    if (err instanceof ModuleBuildError) return invalid('graph.entry', err.message);
    throw err;
  }
  return undefined;
}

/** The manifest with its `baseline: true` goldens taken from the workload's approved baseline (left unresolved when it has none). */
export async function resolveBaselineGoldens(
  manifest: WorkloadManifest,
  index: Pick<BundleIndex, 'baselineOf' | 'bundleDir'>,
): Promise<WorkloadManifest | Refusal> {
  const approved = index.baselineOf(manifest.id);
  try {
    return await withBaselineGoldens(
      manifest,
      approved && { bundleId: approved.id, read: (file) => readFile(path.join(index.bundleDir(approved.id), file)) },
    );
  } catch (err) {
    if (err instanceof BaselineGoldenError) return invalid('goldens', err.message);
    throw err;
  }
}
