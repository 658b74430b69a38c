import { SourceMap } from 'node:module';
import path from 'node:path';
import type { Plugin } from 'esbuild';
import { type Sha256, sha256 } from '../bundle/digest.js';

/**
 * Bundle a user's module for the renderer page with esbuild: only the workload's own files (by
 * path relative to its manifest) and three's page copy (left as imports the page's import map
 * resolves) can be imported, so the bundle is a function of the files hashed into the evidence.
 */

export interface SourceFile {
  path: string;
  sha256: Sha256;
  bytes: number;
}

export interface ModuleBundle {
  /** ES module text with its source map inline. */
  code: string;
  /** sha256 of `code`: the URL the page imports it under. */
  codeSha256: Sha256;
  /** The files the bundle was built from, entry first then by path. */
  closure: SourceFile[];
  /** Their contents by path. */
  sources: Map<string, Uint8Array>;
  /** `<url>:line:col` positions in `text` rewritten to the module's own `file:line:col`. */
  mapPositions(text: string, url: string): string;
}

export class ModuleBuildError extends Error {}

/** What a module may import from three: the page's own copy, through its import map. */
const THREE_IMPORT = /^three(\/webgpu|\/tsl|\/addons\/.+)?$/;
const EXTENSIONS = ['', '.ts', '.mts', '.js', '.mjs', '.json', '/index.ts', '/index.js'];
const NAMESPACE = 'workload';

function loaderOf(file: string): 'ts' | 'js' | 'json' {
  return file.endsWith('.json') ? 'json' : /\.m?ts$/.test(file) ? 'ts' : 'js';
}

/** Reads a workload file by its path relative to the manifest; undefined when there is none. */
export type ReadWorkloadFile = (relative: string) => Uint8Array | undefined;

function workloadFiles(read: ReadWorkloadFile, used: Map<string, Uint8Array>): Plugin {
  const find = (p: string) => {
    for (const candidate of EXTENSIONS.map((e) => p + e)) {
      const bytes = used.get(candidate) ?? read(candidate);
      if (bytes) return { candidate, bytes };
    }
    return undefined;
  };
  return {
    name: 'workload-files',
    setup(build) {
      build.onResolve({ filter: /.*/ }, (args) => {
        if (THREE_IMPORT.test(args.path)) return { path: args.path, external: true };
        const fromDir = args.kind === 'entry-point' ? '' : path.posix.dirname(args.importer);
        if (args.kind !== 'entry-point' && !args.path.startsWith('./') && !args.path.startsWith('../')) {
          return {
            errors: [
              {
                text: `cannot import ${JSON.stringify(args.path)}: a module imports its own files (relative paths) and three, three/webgpu, three/tsl or three/addons/* only`,
              },
            ],
          };
        }
        const joined = path.posix.normalize(path.posix.join(fromDir, args.path));
        if (joined.startsWith('../') || joined === '..' || path.posix.isAbsolute(joined))
          return { errors: [{ text: `cannot import ${JSON.stringify(args.path)}: it lies outside the workload's folder` }] };
        const found = find(joined);
        if (!found) return { errors: [{ text: `cannot import ${JSON.stringify(args.path)}: no such file among the workload's files` }] };
        used.set(found.candidate, found.bytes);
        return { path: found.candidate, namespace: NAMESPACE };
      });
      build.onLoad({ filter: /.*/, namespace: NAMESPACE }, (args) => ({
        contents: used.get(args.path)!,
        loader: loaderOf(args.path),
        resolveDir: '/',
      }));
    },
  };
}

/** Bundle `entry`, reading the workload's files through `read`. Throws ModuleBuildError with esbuild's file:line messages. */
export async function bundleModule(entry: string, read: ReadWorkloadFile): Promise<ModuleBundle> {
  const { build } = await import('esbuild');
  const used = new Map<string, Uint8Array>();
  let result: Awaited<ReturnType<typeof build>>;
  try {
    result = await build({
      entryPoints: [entry],
      bundle: true,
      format: 'esm',
      target: 'es2022',
      platform: 'browser',
      write: false,
      outfile: 'module.js',
      sourcemap: 'both',
      sourcesContent: true,
      logLevel: 'silent',
      plugins: [workloadFiles(read, used)],
    });
  } catch (err) {
    const errors = (err as { errors?: { text: string; location?: { file: string; line: number; column: number } | null }[] }).errors ?? [];
    const lines = errors.map((e) =>
      e.location ? `${e.location.file.replace(`${NAMESPACE}:`, '')}:${e.location.line}:${e.location.column + 1}: ${e.text}` : e.text,
    );
    throw new ModuleBuildError(`the module did not build: ${lines.join('; ') || (err as Error).message}`);
  }
  const js = result.outputFiles!.find((f) => f.path.endsWith('.js'))!;
  const map = new SourceMap(JSON.parse(result.outputFiles!.find((f) => f.path.endsWith('.map'))!.text));
  const code = js.text;
  const closure = [...used.keys()]
    .sort((a, b) => (a === entry ? -1 : b === entry ? 1 : a.localeCompare(b)))
    .map((p) => ({ path: p, sha256: sha256(used.get(p)!), bytes: used.get(p)!.byteLength }));
  return {
    code,
    codeSha256: sha256(code),
    closure,
    sources: used,
    mapPositions(text, url) {
      const escaped = url.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');
      return text.replace(new RegExp(`${escaped}:(\\d+):(\\d+)`, 'g'), (whole, line: string, column: string) => {
        const hit = map.findEntry(Number(line) - 1, Number(column) - 1) as {
          originalSource?: string;
          originalLine?: number;
          originalColumn?: number;
        };
        if (hit.originalSource === undefined || hit.originalLine === undefined) return whole;
        return `${hit.originalSource.replace(/^.*workload:/, '')}:${hit.originalLine + 1}:${(hit.originalColumn ?? 0) + 1}`;
      });
    },
  };
}
