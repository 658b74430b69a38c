import { readdir, stat } from 'node:fs/promises';
import path from 'node:path';
import { bundleArchive, ENVELOPE } from '../bundle/bundle-archive.js';
import { verifyBundle } from '../bundle/verify-bundle.js';
import { EXIT } from './exit-codes.js';
import { defineSubcommand, UsageError } from './subcommand.js';

/** The bundle folders of a run's output folder (or the folder itself when it is one bundle). */
async function bundleFolders(dir: string): Promise<string[]> {
  const isBundle = (d: string) =>
    stat(path.join(d, ENVELOPE)).then(
      (s) => s.isFile(),
      () => false,
    );
  if (await isBundle(dir)) return [dir];
  const names = (await readdir(dir, { withFileTypes: true }))
    .filter((d) => d.isDirectory() && !d.name.startsWith('.'))
    .map((d) => path.join(dir, d.name));
  const found: string[] = [];
  for (const d of names.sort()) if (await isBundle(d)) found.push(d);
  return found;
}

async function collect(stream: NodeJS.ReadableStream): Promise<Buffer> {
  const chunks: Buffer[] = [];
  for await (const c of stream) chunks.push(Buffer.from(c as Uint8Array));
  return Buffer.concat(chunks);
}

export const uploadSubcommand = defineSubcommand({
  name: 'upload',
  summary: "send a run's bundles to a service (POST /v1/bundles), which verifies and indexes each; a bundle already there is left as it is",
  positionals: { usage: '<out-dir>', min: 1, missing: 'needs the folder a run wrote (--out), or one bundle folder' },
  flags: {
    server: { type: 'string', value: '<url>', required: true, description: 'the service, e.g. http://render-evidence.internal:8080' },
    token: { type: 'string', value: '<token>', description: "the service's write token (default RENDER_EVIDENCE_TOKEN)" },
  },
  async run({ flags, positionals }) {
    if (positionals.length > 1) throw new UsageError(`upload takes one folder, got ${positionals.length}`);
    if (!/^https?:\/\//.test(flags.server))
      throw new UsageError(`upload: --server must be an http:// or https:// URL, got ${flags.server}`);
    const base = flags.server.replace(/\/+$/, '');
    const token = flags.token ?? process.env.RENDER_EVIDENCE_TOKEN;
    const dirs = await bundleFolders(positionals[0]!).catch((err: Error) => {
      throw new UsageError(`upload: cannot read ${positionals[0]}: ${err.message}`);
    });
    if (dirs.length === 0) {
      process.stderr.write(`upload: no bundle folders in ${positionals[0]}\n`);
      return EXIT.notDone;
    }
    let refused = 0;
    for (const dir of dirs) {
      const name = path.basename(dir);
      // The server is the judge of integrity; the envelope is read here only to know which files to send.
      const { envelope, problems } = await verifyBundle(dir);
      if (!envelope) {
        process.stderr.write(`${name}: not sent, its envelope is unreadable: ${problems.join('; ')}\n`);
        refused++;
        continue;
      }
      let res: Response;
      try {
        const body = await collect(bundleArchive(dir, envelope));
        res = await fetch(`${base}/v1/bundles`, {
          method: 'POST',
          body: new Uint8Array(body),
          headers: { 'content-type': 'application/gzip', ...(token ? { authorization: `Bearer ${token}` } : {}) },
        });
      } catch (err) {
        process.stderr.write(
          `${name}: not sent: ${(err as Error).message}${(err as { cause?: Error }).cause ? ` (${(err as { cause: Error }).cause.message})` : ''}\n`,
        );
        return EXIT.notDone;
      }
      const answer = (await res.json().catch(() => ({}))) as { created?: boolean; error?: string };
      if (res.status === 201 || res.status === 200)
        process.stdout.write(`${name}: ${answer.created ? 'uploaded and indexed' : 'already indexed, unchanged'}\n`);
      else if (res.status === 401 || res.status === 403 || res.status >= 500) {
        process.stderr.write(`${name}: HTTP ${res.status}: ${answer.error ?? res.statusText}\n`);
        return EXIT.notDone;
      } else {
        process.stderr.write(`${name}: refused (HTTP ${res.status}): ${answer.error ?? res.statusText}\n`);
        refused++;
      }
    }
    return refused > 0 ? EXIT.failed : EXIT.ok;
  },
});
