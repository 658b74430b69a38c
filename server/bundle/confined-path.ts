import { realpath } from 'node:fs/promises';
import path from 'node:path';

export type Confined = { file: string } | { refused: 'escapes' | 'missing' };

/**
 * Resolve `relative` inside `root`, refusing what would leave it: absolute paths, `..` segments, NUL
 * bytes, and symlinks (anywhere on the way) whose target lies outside `root`. Only an existing file
 * has a real location to check, so a missing one is refused too.
 */
export async function resolveInside(root: string, relative: string): Promise<Confined> {
  if (relative === '' || relative.includes('\0') || path.isAbsolute(relative)) return { refused: 'escapes' };
  if (relative.split(/[\\/]/).some((segment) => segment === '..')) return { refused: 'escapes' };
  let realRoot: string;
  let realFile: string;
  try {
    realRoot = await realpath(root);
    realFile = await realpath(path.join(realRoot, relative));
  } catch {
    return { refused: 'missing' };
  }
  return isWithin(realRoot, realFile) ? { file: realFile } : { refused: 'escapes' };
}

function isWithin(root: string, candidate: string): boolean {
  const rel = path.relative(root, candidate);
  return rel !== '' && rel !== '..' && !rel.startsWith(`..${path.sep}`) && !path.isAbsolute(rel);
}
