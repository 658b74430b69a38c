import { build } from 'esbuild';
import { describe, expect, it } from 'vitest';

/**
 * The harness page runs under a CSP without 'unsafe-eval' (a user's module is confined by it). zod
 * probes `new Function` when it loads, which the CSP reports as a refused inline script and the job
 * fails, so nothing the page reaches at run time may import zod: schemas reach the page as types only.
 */
describe('the page bundle', () => {
  it('carries no zod', async () => {
    const result = await build({
      entryPoints: ['renderer-page/src/harness.ts'],
      bundle: true,
      format: 'esm',
      write: false,
      metafile: true,
      external: ['three', 'three/*'],
      logLevel: 'silent',
    });
    const importers = Object.entries(result.metafile.inputs)
      .filter(([, input]) => input.imports.some((i) => i.path.includes('node_modules/zod/')))
      .map(([file]) => file)
      .filter((file) => !file.includes('node_modules/'));
    expect(importers).toEqual([]);
  });
});
