import type { Readable } from 'node:stream';
import * as tar from 'tar';
import { MODULE_LIMITS } from '../../schemas/workload-files.js';
import { pipeWithin } from '../bundle/bundle-archive.js';

/**
 * A workload uploaded with its files: a .tar.gz holding `manifest.json` and the files beside it (at
 * the archive's root, or under one top folder), read into memory. Only plain files and folders with
 * plain relative names are accepted: links, devices, absolute paths and `..` are refused, as are
 * archives past the limits.
 */

export const ARCHIVE_LIMITS = {
  maxBytes: 8 * 1024 * 1024,
  maxEntries: 2 * MODULE_LIMITS.maxFiles,
  maxUnpackedBytes: MODULE_LIMITS.maxTotalBytes + 1024 * 1024,
} as const;
export const ARCHIVE_MANIFEST = 'manifest.json';

export class WorkloadArchiveRefused extends Error {
  constructor(
    message: string,
    /** 413 when a size limit was passed, else 400. */
    readonly tooLarge = false,
  ) {
    super(message);
  }
}

const SEGMENT = /^[A-Za-z0-9_][A-Za-z0-9_.-]*$/;

export interface WorkloadArchive {
  manifest: Buffer;
  /** Every file beside the manifest, by path relative to it. */
  files: Map<string, Buffer>;
}

export async function readWorkloadArchive(source: Readable, limits: typeof ARCHIVE_LIMITS = ARCHIVE_LIMITS): Promise<WorkloadArchive> {
  const files = new Map<string, Buffer>();
  let refusal: WorkloadArchiveRefused | undefined;
  let entries = 0;
  let unpacked = 0;
  const refuse = (r: WorkloadArchiveRefused) => (refusal ??= r);
  const parser = new tar.Parser({
    strict: true,
    onReadEntry: (entry) => {
      const name = entry.path.replace(/^(\.\/)+/, '').replace(/\/+$/, '');
      const segments = name.split('/');
      if (refusal) return entry.resume();
      if (++entries > limits.maxEntries) refuse(new WorkloadArchiveRefused(`more than ${limits.maxEntries} entries`, true));
      else if (entry.type !== 'File' && entry.type !== 'OldFile' && entry.type !== 'Directory')
        refuse(new WorkloadArchiveRefused(`${entry.path}: a ${entry.type} entry; a workload archive holds plain files and folders only`));
      else if (entry.path.startsWith('/') || (name !== '' && !segments.every((s) => SEGMENT.test(s))))
        refuse(new WorkloadArchiveRefused(`${entry.path}: not a plain relative path inside the archive (no absolute path, no ..)`));
      else if (unpacked + entry.size > limits.maxUnpackedBytes)
        refuse(new WorkloadArchiveRefused(`unpacks to more than ${limits.maxUnpackedBytes} bytes`, true));
      unpacked += entry.size;
      if (refusal || entry.type === 'Directory') return entry.resume();
      const chunks: Buffer[] = [];
      entry.on('data', (c: Buffer) => chunks.push(c));
      entry.on('end', () => files.set(name, Buffer.concat(chunks)));
    },
  });
  await pipeWithin(
    source,
    parser as unknown as NodeJS.WritableStream,
    limits.maxBytes,
    (message, tooLarge) => new WorkloadArchiveRefused(tooLarge ? message : `not a readable .tar.gz workload archive: ${message}`, tooLarge),
  );
  if (refusal) throw refusal;
  return rooted(files);
}

/** The manifest at the root, or in the one top folder everything lies under; paths become relative to it. */
function rooted(files: Map<string, Buffer>): WorkloadArchive {
  const tops = new Set([...files.keys()].map((p) => p.split('/')[0]!));
  const root = files.has(ARCHIVE_MANIFEST)
    ? ''
    : tops.size === 1 && files.has(`${[...tops][0]}/${ARCHIVE_MANIFEST}`)
      ? `${[...tops][0]}/`
      : undefined;
  if (root === undefined)
    throw new WorkloadArchiveRefused(`the archive holds no ${ARCHIVE_MANIFEST} at its root (or under its one top folder)`);
  const inside = new Map([...files].filter(([p]) => p.startsWith(root)).map(([p, b]) => [p.slice(root.length), b]));
  const manifest = inside.get(ARCHIVE_MANIFEST)!;
  inside.delete(ARCHIVE_MANIFEST);
  return { manifest, files: inside };
}
