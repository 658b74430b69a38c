import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { PROJECT_ROOT, RENDERER_PAGE_DIR, THREE_DIR } from '../config.js';
import { digestOf, type Sha256, sha256 } from './digest.js';

/** The renderer sources a run executes: our page bundles (browser and dawn.node) and the three.js modules they import. */
const CLOSURE = [
  path.join(RENDERER_PAGE_DIR, 'index.html'),
  path.join(RENDERER_PAGE_DIR, 'dist', 'harness.js'),
  path.join(RENDERER_PAGE_DIR, 'dist', 'dawn-page.js'),
  path.join(THREE_DIR, 'build', 'three.core.js'),
  path.join(THREE_DIR, 'build', 'three.webgpu.js'),
  path.join(THREE_DIR, 'build', 'three.tsl.js'),
  path.join(THREE_DIR, 'examples', 'jsm', 'tsl', 'display', 'GTAONode.js'),
  path.join(THREE_DIR, 'examples', 'jsm', 'tsl', 'display', 'DenoiseNode.js'),
  path.join(THREE_DIR, 'examples', 'jsm', 'tsl', 'display', 'BloomNode.js'),
];

let cached: Promise<{ sourceClosureHash: Sha256; buildRevision: Sha256; threeVersion: string }> | undefined;

export function buildIdentity() {
  cached ??= (async () => {
    // Paths as a checkout lays them out, so a checkout and an installed copy running the same sources hash alike.
    const named = (f: string) =>
      f.startsWith(THREE_DIR + path.sep) ? path.join('node_modules', 'three', path.relative(THREE_DIR, f)) : path.relative(PROJECT_ROOT, f);
    const entries = await Promise.all(CLOSURE.map(async (f) => ({ path: named(f), sha256: sha256(await readFile(f)) })));
    // npm never ships package-lock.json: an installed copy is identified by its package.json, which pins every direct dependency.
    const lock = await readFile(path.join(PROJECT_ROOT, 'package-lock.json')).catch(() =>
      readFile(path.join(PROJECT_ROOT, 'package.json')),
    );
    const threeVersion = (JSON.parse(await readFile(path.join(THREE_DIR, 'package.json'), 'utf8')) as { version: string }).version;
    return { sourceClosureHash: digestOf(entries), buildRevision: sha256(lock), threeVersion };
  })();
  return cached;
}

/**
 * The closure of a run that executed a user's module as well: the renderer's closure and the
 * module's own source files (path and hash each), so the envelope names all the code it measured.
 */
export function closureWithModule(
  rendererClosure: Sha256,
  module: { files: { path: string; sha256: string }[] } | null | undefined,
): Sha256 {
  return module
    ? digestOf({ renderer: rendererClosure, module: module.files.map((f) => ({ path: f.path, sha256: f.sha256 })) })
    : rendererClosure;
}
