import { z } from 'zod';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import { type BlockedRequest, PageCallError } from '../browser/page-session.js';
import { ModuleBuildError, type ModuleBundle } from '../module/bundle-module.js';
import { bundleOf, readFromFiles } from '../module/workload-files.js';
import { MeasurementError } from './measure.js';
import type { ReadbackIngest, RenderSession } from './workload-runtime.js';

/** Where the harness serves a bundled module to its page, on its own origin. */
export interface ModuleHost {
  serveModule(code: string): { url: string; close(): void };
}

/** A module bundled, served and imported by the job's page. */
export interface LoadedModule {
  bundle: ModuleBundle;
  url: string;
  /** A failure of the job restated in the module's own terms: its file:line, and any request it tried off the harness origin. */
  explain(err: unknown, blocked: readonly BlockedRequest[]): unknown;
  /** Refuse the job when the module tried to reach anything off the harness origin. */
  checkConfined(blocked: readonly BlockedRequest[]): void;
  close(): void;
}

const hostOf = (harness: ReadbackIngest): ModuleHost | undefined =>
  'serveModule' in harness ? (harness as ReadbackIngest & ModuleHost) : undefined;

function blockedText(blocked: readonly BlockedRequest[]): string {
  const each = [...new Set(blocked.map((b) => `${b.url} (blocked by ${b.blockedBy})`))];
  return `the module's request${each.length > 1 ? 's' : ''} to ${each.join(', ')} ${each.length > 1 ? 'were' : 'was'} refused: a module runs confined to the harness origin`;
}

/** Bundle the manifest's module from the files it carries, serve it to the page and import it there. */
export async function loadModule(manifest: WorkloadManifest, harness: ReadbackIngest, session: RenderSession): Promise<LoadedModule> {
  const host = hostOf(harness);
  if (!host)
    throw new MeasurementError('a module graph runs in the Chromium page only (this runtime serves no modules)', ['graph', 'kind']);
  if (!manifest.files)
    throw new MeasurementError(
      "the module's files did not travel with the manifest: run it with `render-evidence run <manifest>` or upload the workload as a .tar.gz",
      ['files'],
    );
  let bundle: ModuleBundle;
  try {
    bundle = await bundleOf(manifest, readFromFiles(manifest.files));
  } catch (err) {
    if (err instanceof ModuleBuildError) throw new MeasurementError(err.message, ['graph', 'entry']);
    throw err;
  }
  const served = host.serveModule(bundle.code);
  const restate = (err: unknown, blocked: readonly BlockedRequest[]) => {
    if (!(err instanceof PageCallError) || err.kind !== 'page-error') return err;
    // The first line holds the module's own frames (the page's moduleError); the rest is the harness's stack.
    const own = bundle.mapPositions(err.message.split('\n')[0]!, served.url);
    return new PageCallError(blocked.length > 0 ? `${blockedText(blocked)}; ${own}` : own, 'page-error');
  };
  try {
    await session.call('loadModule', [served.url], z.null());
  } catch (err) {
    served.close();
    throw restate(err, session.blockedRequests);
  }
  return {
    bundle,
    url: served.url,
    explain: restate,
    checkConfined(blocked) {
      if (blocked.length > 0) throw new PageCallError(blockedText(blocked), 'page-error');
    },
    close: served.close,
  };
}
