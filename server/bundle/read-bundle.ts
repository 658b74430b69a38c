import type { BundleFile } from '../../schemas/bundle-layout.js';
import { readBundleFile } from './bundle-file.js';
import { verifyBundle } from './verify-bundle.js';

/** A bundle folder read back: its integrity (re-hashed now) and the files its pages and summary show. */
export interface BundleContents {
  dir: string;
  integrity: { ok: boolean; problems: string[] };
  envelope: BundleFile<'evidence-manifest.json'>;
  /** The workload manifest as the run recorded it. */
  workload: BundleFile<'workload-manifest.json'>;
  gates: BundleFile<'gates.json'>;
  performance: BundleFile<'performance-envelope.json'>;
  sweep: BundleFile<'sweep-results.json'> | null;
  renderer: BundleFile<'renderer-info.json'>;
  trace: BundleFile<'frame-trace.json'>;
  session: BundleFile<'capture-session.json'>;
}

/** Verify a bundle folder and read it; throws when its envelope or a file the pages need is missing or fails its schema. */
export async function readBundle(dir: string): Promise<BundleContents> {
  const check = await verifyBundle(dir);
  if (!check.envelope) throw new Error(`${dir} is no readable bundle: ${check.problems.join('; ')}`);
  const envelope = check.envelope;
  return {
    dir,
    integrity: { ok: check.ok, problems: check.problems },
    envelope,
    workload: await readBundleFile(dir, 'workload-manifest.json'),
    gates: await readBundleFile(dir, 'gates.json'),
    performance: await readBundleFile(dir, 'performance-envelope.json'),
    sweep: envelope.files.some((f) => f.path === 'sweep-results.json' && f.status === 'captured')
      ? await readBundleFile(dir, 'sweep-results.json')
      : null,
    renderer: await readBundleFile(dir, 'renderer-info.json'),
    trace: await readBundleFile(dir, 'frame-trace.json'),
    session: await readBundleFile(dir, 'capture-session.json'),
  };
}
