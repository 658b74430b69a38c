import type { AdapterClass } from '../../schemas/bundle-files.js';
import type { PageRendererInfo } from '../../schemas/page-protocol.js';

/**
 * Whole words only: a substring test would class "emulation" as hardware through "ati", or
 * "smartphone" through "arm". Vendor and driver names as GPUAdapterInfo and driver strings spell them.
 */
const SOFTWARE = /\b(swiftshader|llvmpipe|lavapipe|softpipe|software|warp|basic render)\b/i;
const HARDWARE =
  /\b(nvidia|geforce|quadro|amd|ati|radeon|intel|apple|qualcomm|adreno|arm|mali|imagination|powervr|samsung|xclipse|broadcom|videocore)\b/i;

/** SwiftShader, lavapipe and friends are software: their "GPU" time is CPU time. */
export function classifyAdapter(info: PageRendererInfo): AdapterClass {
  const a = info.adapter;
  const text = `${a.vendor} ${a.architecture} ${a.device} ${a.description}`;
  if (a.isFallbackAdapter || SOFTWARE.test(text)) return 'software';
  if (a.vendor === 'google' && a.architecture === '') return 'unknown';
  return HARDWARE.test(text) ? 'hardware' : 'unknown';
}

export function adapterLabel(info: { adapter: Pick<PageRendererInfo['adapter'], 'vendor' | 'architecture' | 'device'> }): string {
  const a = info.adapter;
  return `${[a.vendor, a.architecture, a.device].filter(Boolean).join(' ') || 'unnamed adapter'}`;
}
