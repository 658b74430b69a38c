import type * as THREE from 'three/webgpu';
import type { ReadbackView } from '../../mechanisms/shared/page/types.js';

/** A view's texels as three reads them back: its own attachment of its target, rows padded to 256 bytes. */
export async function viewPixels(r: THREE.WebGPURenderer, view: ReadbackView): Promise<Uint8Array | Uint16Array | Float32Array> {
  const { width, height } = view.target;
  return (await r.readRenderTargetPixelsAsync(view.target, 0, 0, width, height, view.attachment ?? 0)) as
    | Uint8Array
    | Uint16Array
    | Float32Array;
}
