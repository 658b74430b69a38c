import { readFile } from 'node:fs/promises';
import type { z } from 'zod';
import * as Files from '../../schemas/bundle-files.js';
import { EvidenceManifest } from '../../schemas/evidence-manifest.js';
import { claimVerdicts } from '../gates/claim-verdicts.js';
import { resolveInside } from './confined-path.js';
import { sha256 } from './digest.js';

const NORMATIVE: Record<string, z.ZodType> = {
  'renderer-info.json': Files.RendererInfo,
  'pipeline-graph.json': Files.PipelineGraph,
  'performance-envelope.json': Files.PerformanceEnvelope,
  'frame-trace.json': Files.FrameTrace,
  'render-targets.json': Files.RenderTargets,
  'visual-errors.json': Files.VisualErrors,
  'mechanism-metrics.json': Files.MechanismMetrics,
  'gates.json': Files.GatesFile,
  'capture-session.json': Files.CaptureSessionDocument,
  'write-ledger.json': Files.WriteLedger,
};

export interface Verification {
  ok: boolean;
  problems: string[];
  envelope?: EvidenceManifest;
}

/**
 * Claim verdicts are rolled up from gates, never written by hand: roll gates.json up again, with
 * the adapter renderer-info.json records, and name every claim whose verdict differs.
 */
function claimMismatches(envelope: EvidenceManifest, parsed: Map<string, unknown>): string[] {
  const gates = parsed.get('gates.json') as Files.GatesFile | undefined;
  const info = parsed.get('renderer-info.json') as Files.RendererInfo | undefined;
  if (!gates || !info) return [];
  const derived = claimVerdicts(gates.gates, { adapterClass: info.adapterClass, timestampQuerySupported: info.timestampQuerySupported });
  const claims = new Set([...Object.keys(derived), ...Object.keys(envelope.claimVerdicts)]) as Set<keyof typeof derived>;
  return [...claims]
    .filter((c) => derived[c] !== envelope.claimVerdicts[c])
    .map((c) => `claimVerdicts.${c}: the envelope says ${envelope.claimVerdicts[c] ?? 'nothing'}, gates.json rolls up to ${derived[c] ?? 'nothing'}`);
}

/** Re-read every listed file, re-hash it, validate the envelope and normative files, and re-derive the claim verdicts. */
export async function verifyBundle(dir: string): Promise<Verification> {
  const problems: string[] = [];
  let envelope: EvidenceManifest;
  const envelopeFile = await resolveInside(dir, 'evidence-manifest.json');
  if ('refused' in envelopeFile) return { ok: false, problems: [`evidence-manifest.json ${envelopeFile.refused === 'missing' ? 'missing' : 'escapes the bundle folder'}`] };
  try {
    const parsed = EvidenceManifest.safeParse(JSON.parse(await readFile(envelopeFile.file, 'utf8')));
    if (!parsed.success) return { ok: false, problems: parsed.error.issues.map((i) => `evidence-manifest.json ${i.path.join('.')}: ${i.message}`) };
    envelope = parsed.data;
  } catch (err) {
    return { ok: false, problems: [`evidence-manifest.json unreadable: ${(err as Error).message}`] };
  }
  const parsed = new Map<string, unknown>();
  for (const f of envelope.files) {
    if (f.status !== 'captured') continue;
    // A listed path or symlink that leads out of the folder is reported, never followed.
    const located = await resolveInside(dir, f.path);
    if ('refused' in located) {
      problems.push(located.refused === 'missing' ? `${f.path}: missing` : `${f.path}: escapes the bundle folder`);
      continue;
    }
    let body: Buffer;
    try {
      body = await readFile(located.file);
    } catch {
      problems.push(`${f.path}: unreadable`);
      continue;
    }
    if (body.byteLength !== f.byteLength) problems.push(`${f.path}: ${body.byteLength} bytes, envelope says ${f.byteLength}`);
    if (sha256(body) !== f.sha256) problems.push(`${f.path}: sha256 differs from the envelope`);
    const schema = NORMATIVE[f.path];
    if (schema) {
      try {
        const r = schema.safeParse(JSON.parse(body.toString('utf8')));
        if (!r.success) problems.push(`${f.path}: ${r.error.issues[0]?.path.join('.')}: ${r.error.issues[0]?.message}`);
        else parsed.set(f.path, r.data);
      } catch {
        problems.push(`${f.path}: not JSON`);
      }
    }
  }
  problems.push(...claimMismatches(envelope, parsed));
  return { ok: problems.length === 0, problems, envelope };
}
