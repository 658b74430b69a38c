import type { WorkloadManifest } from '../../schemas/manifest.js';
import { MODULE_LIMITS } from '../../schemas/workload-files.js';
import { parseBundleFile } from '../bundle/bundle-file.js';
import { bytesPerChannel, toFloat32 } from '../image/readback.js';
import { decodeReadback } from '../image/readback-codec.js';

/**
 * Golden images taken from the workload's approved baseline: each `baseline: true` golden becomes
 * the baseline bundle's readback of that view, carried as a raw `.f32` file named after the bundle,
 * so the evidence says which approved run the image came from.
 */

/** An approved bundle: its id, and its files by path inside it (from a folder or a server). */
export interface ApprovedBundle {
  bundleId: string;
  read(file: string): Promise<Buffer>;
}

/** The linear RGBA texels of `<arm>.<view>` in a bundle, or why there are none. */
async function bundleViewTexels(bundle: ApprovedBundle, arm: string, view: string): Promise<Float32Array | string> {
  const targets = parseBundleFile('render-targets.json', await bundle.read('render-targets.json'));
  const t = targets.targets.find((r) => r.name === `${arm}.${view}`);
  if (!t) return `the baseline ${bundle.bundleId} has no readback ${arm}.${view}`;
  if (t.channels.value !== 4) return `the baseline's ${arm}.${view} has ${t.channels.value} channels, 4 expected`;
  const packed = decodeReadback(
    await bundle.read(t.readbackPath),
    t.width.value,
    t.height.value,
    t.channels.value * bytesPerChannel(t.texelType),
  );
  return toFloat32(packed, t.texelType);
}

export class BaselineGoldenError extends Error {}

/** Whether the manifest has a golden to take from its approved baseline. */
export const wantsBaselineGoldens = (m: WorkloadManifest) => Object.values(m.goldens ?? {}).some((g) => !('file' in g));

/** Resolve every baseline golden against the approved bundle, or leave the manifest as it is when there is none. */
export async function withBaselineGoldens(manifest: WorkloadManifest, baseline: ApprovedBundle | undefined): Promise<WorkloadManifest> {
  const wanted = Object.entries(manifest.goldens ?? {}).filter(([, g]) => !('file' in g));
  if (wanted.length === 0 || !baseline) return manifest;
  const goldens = { ...manifest.goldens };
  const files = { ...manifest.files };
  for (const [name, g] of wanted) {
    const texels = await bundleViewTexels(baseline, g.arm, g.view);
    if (typeof texels === 'string') throw new BaselineGoldenError(`goldens.${name}: ${texels}`);
    if (texels.byteLength > MODULE_LIMITS.maxFileBytes)
      throw new BaselineGoldenError(
        `goldens.${name}: the baseline's ${g.arm}.${g.view} holds ${texels.byteLength} bytes of float32 texels, more than a workload file may (${MODULE_LIMITS.maxFileBytes})`,
      );
    const file = `baseline/${baseline.bundleId}/${g.arm}.${g.view}.f32`;
    files[file] = Buffer.from(texels.buffer, texels.byteOffset, texels.byteLength).toString('base64');
    goldens[name] = { arm: g.arm, view: g.view, file };
  }
  return { ...manifest, goldens, files };
}
