import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { RenderTargets } from '../../schemas/bundle-files.js';
import type { WorkloadManifest } from '../../schemas/manifest.js';
import { MODULE_LIMITS } from '../../schemas/module-graph.js';
import { readStoredTexels } from '../bundle/render-target-files.js';

/**
 * Golden images taken from the workload's approved baseline: each `baseline: true` golden becomes
 * the baseline bundle's readback of that view, carried as a raw `.f32` file named after the bundle,
 * so the evidence says which approved run the image came from.
 */

/** The linear RGBA texels of `<arm>.<view>` in a bundle folder, or why there are none. */
export async function bundleViewTexels(bundleDir: string, arm: string, view: string): Promise<Float32Array | string> {
  const targets = RenderTargets.parse(JSON.parse(await readFile(path.join(bundleDir, 'render-targets.json'), 'utf8')));
  const record = targets.targets.find((t) => t.name === `${arm}.${view}`);
  if (!record) return `the baseline ${path.basename(bundleDir)} has no readback ${arm}.${view}`;
  if (record.channels.value !== 4) return `the baseline's ${arm}.${view} has ${record.channels.value} channels, 4 expected`;
  return (await readStoredTexels(bundleDir, record)).data;
}

export class BaselineGoldenError extends Error {}

/** Resolve every baseline golden against `baseline` (the approved bundle's id and folder), or leave the manifest as it is when there is none. */
export async function withBaselineGoldens(manifest: WorkloadManifest, baseline: { bundleId: string; dir: string } | undefined): Promise<WorkloadManifest> {
  const wanted = Object.entries(manifest.goldens ?? {}).filter(([, g]) => !('file' in g));
  if (wanted.length === 0 || !baseline) return manifest;
  const goldens = { ...manifest.goldens };
  const files = { ...manifest.files };
  for (const [name, g] of wanted) {
    const texels = await bundleViewTexels(baseline.dir, g.arm, g.view);
    if (typeof texels === 'string') throw new BaselineGoldenError(`goldens.${name}: ${texels}`);
    if (texels.byteLength > MODULE_LIMITS.maxFileBytes) throw new BaselineGoldenError(`goldens.${name}: the baseline's ${g.arm}.${g.view} holds ${texels.byteLength} bytes of float32 texels, more than a workload file may (${MODULE_LIMITS.maxFileBytes})`);
    const file = `baseline/${baseline.bundleId}/${g.arm}.${g.view}.f32`;
    files[file] = Buffer.from(texels.buffer, texels.byteOffset, texels.byteLength).toString('base64');
    goldens[name] = { arm: g.arm, view: g.view, file };
  }
  return { ...manifest, goldens, files };
}
