import type { WebGPURenderer } from 'three/webgpu';
import * as THREE from 'three/webgpu';
import type { PageRendererInfo } from '../../schemas/page-protocol.js';

/** Adapter, features and limits of the device the renderer actually uses. */
export function rendererInfo(renderer: WebGPURenderer): PageRendererInfo {
  const backend = renderer.backend as unknown as { isWebGPUBackend?: boolean; device?: GPUDevice; adapter?: GPUAdapter };
  const device = backend.device;
  const adapterInfo = (device as unknown as { adapterInfo?: GPUAdapterInfo } | undefined)?.adapterInfo;
  const limits: Record<string, number> = {};
  if (device) {
    for (const key in device.limits) {
      const v = (device.limits as unknown as Record<string, unknown>)[key];
      if (typeof v === 'number') limits[key] = v;
    }
  }
  const features = device ? [...device.features].map(String).sort() : [];
  return {
    adapter: {
      vendor: adapterInfo?.vendor ?? '',
      architecture: adapterInfo?.architecture ?? '',
      device: adapterInfo?.device ?? '',
      description: adapterInfo?.description ?? '',
      isFallbackAdapter: (adapterInfo as unknown as { isFallbackAdapter?: boolean } | undefined)?.isFallbackAdapter ?? false,
    },
    features,
    limits,
    isWebGPUBackend: backend.isWebGPUBackend === true,
    timestampQuerySupported: features.includes('timestamp-query'),
    reversedDepthBuffer: (renderer as unknown as { reversedDepthBuffer?: boolean }).reversedDepthBuffer === true,
    threeRevision: THREE.REVISION,
    userAgent: navigator.userAgent,
  };
}
