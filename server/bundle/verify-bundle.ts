import { readFile } from 'node:fs/promises';
import { type BundleFile, type BundleFileName, isBundleFileName } from '../../schemas/bundle-layout.js';
import type { EvidenceManifest } from '../../schemas/evidence-manifest.js';
import { claimVerdicts } from '../gates/claim-verdicts.js';
import { BundleFileError, parseBundleFile, readBundleFile } from './bundle-file.js';
import { resolveInside } from './confined-path.js';
import { sha256 } from './digest.js';

export interface Verification {
  ok: boolean;
  problems: string[];
  envelope?: EvidenceManifest;
}

/**
 * Claim verdicts are rolled up from gates, never written by hand: roll gates.json up again, with
 * the adapter renderer-info.json records, and name every claim whose verdict differs.
 */
function claimMismatches(
  envelope: EvidenceManifest,
  gates: BundleFile<'gates.json'> | undefined,
  info: BundleFile<'renderer-info.json'> | undefined,
): string[] {
  if (!gates || !info) return [];
  const derived = claimVerdicts(gates.gates, { adapterClass: info.adapterClass, timestampQuerySupported: info.timestampQuerySupported });
  const claims = new Set([...Object.keys(derived), ...Object.keys(envelope.claimVerdicts)]) as Set<keyof typeof derived>;
  return [...claims]
    .filter((c) => derived[c] !== envelope.claimVerdicts[c])
    .map(
      (c) =>
        `claimVerdicts.${c}: the envelope says ${envelope.claimVerdicts[c] ?? 'nothing'}, gates.json rolls up to ${derived[c] ?? 'nothing'}`,
    );
}

/** Re-read every listed file, re-hash it, validate the envelope and every file of a known schema, and re-derive the claim verdicts. */
export async function verifyBundle(dir: string): Promise<Verification> {
  const problems: string[] = [];
  let envelope: EvidenceManifest;
  try {
    envelope = await readBundleFile(dir, 'evidence-manifest.json');
  } catch (err) {
    if (err instanceof BundleFileError) return { ok: false, problems: err.problems };
    throw err;
  }
  const parsed: { [N in BundleFileName]?: BundleFile<N> } = {};
  // Every file is read and checked at once; its problems are reported in the envelope's order.
  const checks = envelope.files.map(async (f): Promise<string[]> => {
    if (f.status !== 'captured') return [];
    // A listed path or symlink that leads out of the folder is reported, never followed.
    const located = await resolveInside(dir, f.path);
    if ('refused' in located) return [located.refused === 'missing' ? `${f.path}: missing` : `${f.path}: escapes the bundle folder`];
    let body: Buffer;
    try {
      body = await readFile(located.file);
    } catch {
      return [`${f.path}: unreadable`];
    }
    const found: string[] = [];
    if (body.byteLength !== f.byteLength) found.push(`${f.path}: ${body.byteLength} bytes, envelope says ${f.byteLength}`);
    if (sha256(body) !== f.sha256) found.push(`${f.path}: sha256 differs from the envelope`);
    if (!isBundleFileName(f.path)) return found;
    try {
      (parsed as Record<string, unknown>)[f.path] = parseBundleFile(f.path, body);
    } catch (err) {
      if (!(err instanceof BundleFileError)) throw err;
      found.push(...err.problems);
    }
    return found;
  });
  for (const found of await Promise.all(checks)) problems.push(...found);
  problems.push(...claimMismatches(envelope, parsed['gates.json'], parsed['renderer-info.json']));
  return { ok: problems.length === 0, problems, envelope };
}
