import { readdir, readFile, stat } from 'node:fs/promises';
import path from 'node:path';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { attachFiles, needsFiles, readFromFolder } from '../module/workload-files.js';

export type LoadedManifest = { file: string; manifest: WorkloadManifest } | { file: string; error: string };

/** Every .json under the given files and folders (recursively), in a stable order. */
export async function collectManifestFiles(args: string[]): Promise<string[]> {
  const out: string[] = [];
  for (const arg of args) {
    const s = await stat(arg);
    if (s.isDirectory()) {
      const entries = await readdir(arg, { recursive: true });
      out.push(
        ...entries
          .filter((e) => e.endsWith('.json'))
          .map((e) => path.join(arg, e))
          .sort(),
      );
    } else out.push(arg);
  }
  return out;
}

/** Parse and validate one manifest; the error names the field path and the rule. */
export async function loadManifest(file: string): Promise<LoadedManifest> {
  let raw: unknown;
  try {
    raw = JSON.parse(await readFile(file, 'utf8'));
  } catch (err) {
    return { file, error: `not valid JSON: ${(err as Error).message}` };
  }
  const r = WorkloadManifest.safeParse(raw);
  if (r.success && !needsFiles(r.data)) return { file, manifest: r.data };
  // A module and golden images are read from the manifest's own folder, and nothing outside it.
  if (r.success)
    return attachFiles(r.data, readFromFolder(path.dirname(file))).then(
      (manifest) => ({ file, manifest }),
      (err: Error) => ({ file, error: err.message }),
    );
  return { file, error: r.error.issues.map((i) => `${i.path.join('.') || '(root)'}: ${i.message}`).join('; ') };
}
