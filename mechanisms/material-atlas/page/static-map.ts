import { float, texture, uv } from 'three/tsl';
import * as THREE from 'three/webgpu';
import { channelViews, packed } from '../../shared/page/material-views.js';
import type { ReadbackView } from '../../shared/page/types.js';
import type { StaticMapFormat } from '../block-compression.js';
import { encodeStaticMap } from '../block-compression.js';

/**
 * A static roughness / height map, quantized to 8 bits (the uncompressed source, RG8) and encoded
 * from those same bytes into the block format (so the difference is the compression alone). Both
 * are sampled nearest at level 0 across the full-screen plate, so each pixel shows one texel of
 * each, in two channel views whose difference is the per-channel compression error.
 */
export function staticMapViews(
  renderer: THREE.WebGPURenderer,
  map: { format: StaticMapFormat; texels: number },
  scene: THREE.Scene,
  camera: THREE.Camera,
  width: number,
  height: number,
): { views: ReadbackView[]; facts: Record<string, number>; textures: THREE.Texture[] } {
  const n = map.texels;
  // Roughness: broad variation; height: two sinusoids, periods 16 and 11 texels (detail within a 4x4 block).
  const bytes = new Uint8Array(n * n * 2);
  for (let y = 0; y < n; y++) {
    for (let x = 0; x < n; x++) {
      const roughness = 0.5 + 0.3 * Math.sin((2 * Math.PI * x) / 37) * Math.cos((2 * Math.PI * y) / 29);
      const h = 0.5 + 0.2 * Math.sin((2 * Math.PI * (x + 0.5 * y)) / 16) + 0.1 * Math.cos((2 * Math.PI * (y - 0.3 * x)) / 11);
      bytes.set([Math.round(roughness * 255), Math.round(h * 255)], (y * n + x) * 2);
    }
  }
  const source = new THREE.DataTexture(bytes, n, n, THREE.RGFormat, THREE.UnsignedByteType);
  const encoded = encodeStaticMap(
    map.format,
    Float32Array.from(bytes, (b) => b / 255),
    n,
    n,
  );
  const gpuFormat = map.format === 'bc5-rg' ? THREE.RED_GREEN_RGTC2_Format : THREE.RGB_S3TC_DXT1_Format;
  const compressed = new THREE.CompressedTexture([{ data: encoded, width: n, height: n }] as unknown as ImageData[], n, n, gpuFormat);
  for (const t of [source, compressed]) {
    t.colorSpace = THREE.NoColorSpace;
    t.magFilter = t.minFilter = THREE.NearestFilter;
    t.generateMipmaps = false;
    t.flipY = false;
    t.needsUpdate = true;
  }
  const channel = (name: string, t: THREE.Texture) => {
    const s = texture(t, uv()).level(float(0));
    return { name, role: `channel.${name}`, value: packed(s.r, s.g) };
  };
  return {
    views: channelViews(renderer, scene, camera, [channel('static-source', source), channel('static-decoded', compressed)], width, height),
    facts: {
      'built.static-map.texels': n,
      'built.static-map.bytes': encoded.byteLength,
      'built.static-map.source-bytes': bytes.byteLength,
    },
    textures: [source, compressed],
  };
}
