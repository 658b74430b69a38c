import { readFile } from 'node:fs/promises';
import { BUNDLE_FILES, type BundleFile, type BundleFileName } from '../../schemas/bundle-layout.js';
import { resolveInside } from './confined-path.js';

/** A bundle file that is missing, outside its folder, not JSON, or not what its schema says; `problems` name the file and each zod path. */
export class BundleFileError extends Error {
  constructor(
    readonly file: BundleFileName,
    readonly problems: string[],
  ) {
    super(problems.join('; '));
  }
}

/** Parse the body of the bundle file `name` with its schema. */
export function parseBundleFile<N extends BundleFileName>(name: N, body: string | Buffer): BundleFile<N> {
  let json: unknown;
  try {
    json = JSON.parse(body.toString());
  } catch (err) {
    throw new BundleFileError(name, [`${name}: not JSON (${(err as Error).message})`]);
  }
  const parsed = BUNDLE_FILES[name].safeParse(json);
  if (!parsed.success)
    throw new BundleFileError(
      name,
      parsed.error.issues.map((i) => `${name} ${i.path.map(String).join('.') || '(root)'}: ${i.message}`),
    );
  return parsed.data as BundleFile<N>;
}

/** Read the bundle file `name` from `dir` (only where it really lies inside it) and parse it with its schema. */
export async function readBundleFile<N extends BundleFileName>(dir: string, name: N): Promise<BundleFile<N>> {
  const located = await resolveInside(dir, name);
  if ('refused' in located)
    throw new BundleFileError(name, [`${name}: ${located.refused === 'missing' ? 'missing' : 'escapes the bundle folder'}`]);
  let body: Buffer;
  try {
    body = await readFile(located.file);
  } catch (err) {
    throw new BundleFileError(name, [`${name}: unreadable (${(err as Error).message})`]);
  }
  return parseBundleFile(name, body);
}
