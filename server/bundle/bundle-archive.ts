import { readdir } from 'node:fs/promises';
import path from 'node:path';
import { type Readable, Transform } from 'node:stream';
import * as tar from 'tar';
import type { BundleFileName } from '../../schemas/bundle-layout.js';
import type { EvidenceManifest } from '../../schemas/evidence-manifest.js';

export const ENVELOPE = 'evidence-manifest.json' satisfies BundleFileName;

/** What an archive of a bundle holds: the envelope and every file it lists as captured. */
export function archivedFiles(envelope: EvidenceManifest): string[] {
  return [ENVELOPE, ...envelope.files.filter((f) => f.status === 'captured').map((f) => f.path)];
}

/** A bundle folder as a .tar.gz: one folder named after the bundle, holding only the files its envelope lists. */
export function bundleArchive(dir: string, envelope: EvidenceManifest): Readable {
  const folder = path.basename(dir);
  return tar.create(
    { gzip: true, cwd: path.dirname(dir), portable: true },
    archivedFiles(envelope).map((f) => path.join(folder, f)),
  ) as unknown as Readable;
}

export interface UnpackLimits {
  /** Compressed bytes read from the source before it is refused. */
  maxBytes: number;
  /** Bytes of all files together once unpacked (an archive that inflates far beyond its size is refused). */
  maxUnpackedBytes: number;
  maxEntries: number;
}

export class ArchiveRefused extends Error {
  constructor(
    message: string,
    /** 413 when a size limit was passed, else 400. */
    readonly tooLarge = false,
  ) {
    super(message);
  }
}

const SAFE_SEGMENT = /^[A-Za-z0-9][A-Za-z0-9._:-]*$/;

/**
 * Unpack an uploaded bundle archive into `stagingDir` and return the one folder it holds. Only plain
 * files and folders under a single top folder are written: links, devices, absolute paths, `..` and
 * unusual names are refused, as are archives past the limits. Throws ArchiveRefused with the reason.
 */
export async function unpackBundleArchive(source: Readable, stagingDir: string, limits: UnpackLimits): Promise<string> {
  const folders = new Set<string>();
  let refusal: ArchiveRefused | undefined;
  let entries = 0;
  let unpacked = 0;
  const refuse = (r: ArchiveRefused) => {
    refusal ??= r;
    return false;
  };
  const unpack = tar.x({
    cwd: stagingDir,
    strict: true,
    preserveOwner: false,
    filter: (p, entry) => {
      if (refusal) return false;
      if (!('type' in entry)) return refuse(new ArchiveRefused(`${p}: not an archive entry`));
      if (++entries > limits.maxEntries) return refuse(new ArchiveRefused(`more than ${limits.maxEntries} entries`, true));
      if (entry.type !== 'File' && entry.type !== 'OldFile' && entry.type !== 'Directory')
        return refuse(new ArchiveRefused(`${p}: a ${entry.type} entry; a bundle archive holds plain files and folders only`));
      const segments = p.replace(/\/+$/, '').split('/');
      if (p.startsWith('/') || !segments.every((s) => SAFE_SEGMENT.test(s)))
        return refuse(new ArchiveRefused(`${p}: not a plain relative path inside the bundle folder`));
      folders.add(segments[0]!);
      if (folders.size > 1)
        return refuse(new ArchiveRefused(`holds more than one top folder (${[...folders].join(', ')}); upload one bundle per archive`));
      unpacked += entry.size;
      if (unpacked > limits.maxUnpackedBytes)
        return refuse(new ArchiveRefused(`unpacks to more than ${limits.maxUnpackedBytes} bytes`, true));
      return true;
    },
  });
  await pipeWithin(
    source,
    unpack as unknown as NodeJS.WritableStream,
    limits.maxBytes,
    (message, tooLarge) => new ArchiveRefused(tooLarge ? message : `not a readable .tar.gz bundle archive: ${message}`, tooLarge),
  );
  if (refusal) throw refusal;
  const [folder] = folders;
  if (!folder) throw new ArchiveRefused('the archive is empty');
  return folder;
}

/**
 * Pipe an uploaded archive into `sink` (a tar parser), reading at most `maxBytes` from `source`.
 * Whatever stops it (the limit, the source, the sink) rejects with `refusal(message, tooLarge)`;
 * the rest of the upload is drained so the request can still be answered.
 */
export async function pipeWithin(
  source: Readable,
  sink: NodeJS.WritableStream,
  maxBytes: number,
  refusal: (message: string, tooLarge: boolean) => Error,
): Promise<void> {
  let read = 0;
  const limit = new Error(`archive larger than ${maxBytes} bytes`);
  const counter = new Transform({
    transform(chunk: Buffer, _enc, done) {
      read += chunk.byteLength;
      if (read > maxBytes) done(limit);
      else done(null, chunk);
    },
  });
  await new Promise<void>((resolve, reject) => {
    const fail = (err: unknown) => {
      source.unpipe(counter);
      counter.unpipe(sink);
      source.resume();
      reject(err === limit ? refusal(limit.message, true) : refusal((err as Error).message, false));
    };
    source.on('error', fail);
    counter.on('error', fail);
    sink.on('error', fail);
    sink.on('close', () => resolve());
    source.pipe(counter).pipe(sink);
  });
}

/** Every file under a folder, as relative POSIX paths. */
export async function filesUnder(dir: string): Promise<string[]> {
  const entries = await readdir(dir, { recursive: true, withFileTypes: true });
  return entries.filter((e) => e.isFile()).map((e) => path.relative(dir, path.join(e.parentPath, e.name)).split(path.sep).join('/'));
}
