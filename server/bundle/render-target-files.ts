import { readFile } from 'node:fs/promises';
import path from 'node:path';
import type { RenderTargetRecord } from '../../schemas/bundle-files.js';
import type { FileEntry, ImageEntry } from '../../schemas/evidence-manifest.js';
import { bytesPerChannel, toFloat32, unpadRows } from '../image/readback.js';
import { decodeReadback, encodeReadback, READBACK_ENCODING } from '../image/readback-codec.js';
import type { Measurement } from '../measurement.js';
import type { ComputedMetrics } from '../metrics/compute-metrics.js';
import { digestOf, sha256 } from './digest.js';
import { measured as M, num } from './labels.js';
import { PREVIEW_METHOD, previewPng } from './preview-png.js';

export interface BundleFile {
  path: string;
  kind: FileEntry['kind'];
  body: Buffer;
}

/**
 * A person looks at the final images (the bundle and compare pages show them); intermediate views
 * (AO, normals, masks, diagnostics) are measured from their readbacks and get no preview.
 */
export const hasPreview = (role: string) => role.startsWith('final');

/** A readback as the bundle stores it: its tightly packed texels, and those encoded. */
export interface StoredReadback {
  packedByteLength: number;
  body: Buffer;
}

/**
 * Every readback as stored: as the page encoded it, or (a cached reference) unpadded and encoded
 * here, all at once on zlib's thread pool, started as soon as the run has the readbacks so the
 * encoding overlaps the metrics computed meanwhile.
 */
export function storeReadbacks(m: Measurement): Promise<StoredReadback[]> {
  return Promise.all(
    m.readbacks.map(async (r) => {
      const texel = r.channels * bytesPerChannel(r.texelType);
      const packed = unpadRows(r.bytes, r.width, r.height, texel, r.bytesPerRow);
      // The page encodes what it reads back; a reference loaded from the cache is encoded here.
      const body = r.stored
        ? Buffer.from(r.stored.buffer, r.stored.byteOffset, r.stored.byteLength)
        : await encodeReadback(packed, r.width, r.height, texel);
      return { packedByteLength: packed.byteLength, body };
    }),
  );
}

/** Readbacks (tightly packed rows, stored encoded), sRGB previews of final images, and render-targets.json records. */
export async function renderTargetFiles(
  m: Measurement,
  computed: ComputedMetrics,
  adapter: string,
  stored: StoredReadback[],
): Promise<{ files: BundleFile[]; images: ImageEntry[]; records: RenderTargetRecord[] }> {
  const files: BundleFile[] = [];
  const images: ImageEntry[] = [];
  const records: RenderTargetRecord[] = [];
  // Previews are encoded by sharp on its own threads: all of them at once.
  const previews = m.readbacks.map((r) => (hasPreview(r.role) ? previewPng(r) : null));
  for (const [i, r] of m.readbacks.entries()) {
    const t = computed.targets[i]!;
    const scan = computed.scans.get(t.name)!;
    const raw = `readbacks/${r.name}.${r.texelType}.planes.deflate`;
    const png = hasPreview(r.role) ? `images/${r.name}.png` : undefined;
    const texel = r.channels * bytesPerChannel(r.texelType);
    const { packedByteLength, body: rawBody } = stored[i]!;
    files.push({ path: raw, kind: 'raw-readback', body: rawBody });
    if (png) {
      const pngBody = await previews[i]!;
      files.push({ path: png, kind: 'binary-artifact', body: pngBody });
      images.push({
        path: png,
        status: 'captured',
        kind: 'derived-image',
        role: r.role,
        mediaType: 'image/png',
        sha256: sha256(pngBody),
        byteLength: pngBody.byteLength,
        derivation: {
          method: PREVIEW_METHOD,
          implementation: 'server/bundle/preview-png.ts',
          parametersDigest: digestOf({ method: PREVIEW_METHOD }),
        },
        sourceCaptures: [raw],
      });
    }
    const src = `readback of ${r.name} on ${adapter}`;
    records.push({
      name: r.name,
      arm: r.arm,
      role: r.role,
      width: M(r.width, 'px', src),
      height: M(r.height, 'px', src),
      channels: M(r.channels, 'channels', src),
      texelType: r.texelType,
      bytesPerRow: num(
        r.width * texel,
        'bytes',
        'Derived',
        'width * channels * bytes per channel: the page removes the 256-byte row alignment of the GPU copy before it encodes',
      ),
      byteLength: M(packedByteLength, 'bytes', src),
      readbackPath: raw,
      encoding: READBACK_ENCODING,
      storedByteLength: M(rawBody.byteLength, 'bytes', `${READBACK_ENCODING} of the packed texels`),
      ...(png ? { previewPath: png } : {}),
      scan: {
        pixels: M(scan.pixels, 'pixels', src),
        nan: M(scan.nan, 'values', src),
        posInf: M(scan.posInf, 'values', src),
        negInf: M(scan.negInf, 'values', src),
        halfOverflow: M(scan.halfOverflow, 'values', `finite values above 65504 (half-float max), ${src}`),
        outOfRange: M(scan.outOfRange, 'values', src),
      },
      perChannel: scan.perChannel.map((c) => ({
        ...(Number.isFinite(c.min) ? { min: M(c.min, 'linear', src) } : {}),
        ...(Number.isFinite(c.max) ? { max: M(c.max, 'linear', src) } : {}),
        ...(Number.isFinite(c.mean) ? { mean: M(c.mean, 'linear', src) } : {}),
      })),
    });
  }
  return { files, images, records };
}

/** The packed texel bytes of a bundle's readback (little-endian, rows tight), decoded from what the bundle stores. */
export async function readStoredReadback(bundleDir: string, t: RenderTargetRecord): Promise<Uint8Array> {
  const stored = await readFile(path.join(bundleDir, t.readbackPath));
  return decodeReadback(stored, t.width.value, t.height.value, t.channels.value * bytesPerChannel(t.texelType));
}

/** The linear texels of a bundle's readback. */
export async function readStoredTexels(
  bundleDir: string,
  t: RenderTargetRecord,
): Promise<{ width: number; height: number; channels: number; data: Float32Array }> {
  return {
    width: t.width.value,
    height: t.height.value,
    channels: t.channels.value,
    data: toFloat32(await readStoredReadback(bundleDir, t), t.texelType),
  };
}
