import { mkdtempSync, rmSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';

/**
 * One temporary folder per test run (vitest globalSetup): the data folders, bundles, Chromium
 * profiles and packed tarballs the tests make go under it through TMPDIR, which os.tmpdir() and
 * every process a test starts read, and the run removes it at the end. Without it each run left
 * about 110 folders and 300 MB in the machine's temp dir.
 */
export default function setup(): (() => void) | undefined {
  // Every project runs the global setup again: the first one's folder serves them all. Nested, their
  // path outgrew what Chromium's singleton socket allows (MAX_TEMP_DIR_BYTES) and no browser started.
  if (process.env.RENDER_EVIDENCE_TEST_TMPDIR) return undefined;
  const root = mkdtempSync(path.join(os.tmpdir(), 're-tests-'));
  process.env.RENDER_EVIDENCE_TEST_TMPDIR = root;
  process.env.TMPDIR = root;
  return () => rmSync(root, { recursive: true, force: true });
}
