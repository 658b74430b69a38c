import { readFile } from 'node:fs/promises';
import path from 'node:path';
import type { CaptureSessionDocument, FrameTrace, GatesFile, PerformanceEnvelope, RendererInfo, SweepResults } from '../../schemas/bundle-files.js';
import type { EvidenceManifest } from '../../schemas/evidence-manifest.js';
import { verifyBundle } from './verify-bundle.js';

/** A bundle folder read back: its integrity (re-hashed now) and the files its pages and summary show. */
export interface BundleContents {
  dir: string;
  integrity: { ok: boolean; problems: string[] };
  envelope: EvidenceManifest;
  /** workload-manifest.json as recorded (hashed by the envelope, not parsed here). */
  workload: unknown;
  gates: GatesFile;
  performance: PerformanceEnvelope;
  sweep: SweepResults | null;
  renderer: RendererInfo;
  trace: FrameTrace;
  session: CaptureSessionDocument;
}

/** Verify a bundle folder and read it; throws when its envelope or a file the pages need cannot be read. */
export async function readBundle(dir: string): Promise<BundleContents> {
  const check = await verifyBundle(dir);
  if (!check.envelope) throw new Error(`${dir} is no readable bundle: ${check.problems.join('; ')}`);
  const envelope = check.envelope;
  const read = async <T>(file: string) => JSON.parse(await readFile(path.join(dir, file), 'utf8')) as T;
  return {
    dir,
    integrity: { ok: check.ok, problems: check.problems },
    envelope,
    workload: await read<unknown>('workload-manifest.json'),
    gates: await read<GatesFile>('gates.json'),
    performance: await read<PerformanceEnvelope>('performance-envelope.json'),
    sweep: envelope.files.some((f) => f.path === 'sweep-results.json' && f.status === 'captured') ? await read<SweepResults>('sweep-results.json') : null,
    renderer: await read<RendererInfo>('renderer-info.json'),
    trace: await read<FrameTrace>('frame-trace.json'),
    session: await read<CaptureSessionDocument>('capture-session.json'),
  };
}
