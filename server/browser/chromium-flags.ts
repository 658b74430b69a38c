/** Chromium flags for headless WebGPU on this kind of machine (see docs in the README). */

const COMMON = [
  '--enable-unsafe-webgpu',
  // Timestamps are otherwise quantized to 100 µs.
  '--enable-webgpu-developer-features',
  '--enable-features=Vulkan',
  // The network is closed: background services only produce refused connections.
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--no-default-browser-check',
  // Headless Chromium still preloads the omnibox popups' WebUI pages and keeps a spare renderer for
  // the next navigation: three renderer processes no job uses. Without them a launch and one page
  // cost 2.6 instead of 3.8 CPU-seconds on a 2-core software-adapter machine.
  '--disable-features=WebUIOmniboxPopup,WebUIOmniboxAimPopup,SpareRendererForSitePerProcess',
];

/** SwiftShader's Vulkan; we render into render targets only, so no swap chain is needed. */
export const SOFTWARE_GPU_FLAGS = [...COMMON, '--use-webgpu-adapter=swiftshader'];

/** A real GPU through the system Vulkan loader. */
export const HARDWARE_GPU_FLAGS = [...COMMON, '--use-angle=vulkan', '--disable-vulkan-surface', '--ignore-gpu-blocklist'];

/** Chromium's sandbox cannot start as root; only then do we turn it off (and say so in /healthz). */
export function needsNoSandbox(): boolean {
  return typeof process.getuid === 'function' && process.getuid() === 0;
}

export function chromiumFlags(opts: { hardwareGpu: boolean; extra: string[] }): string[] {
  const base = opts.hardwareGpu ? HARDWARE_GPU_FLAGS : SOFTWARE_GPU_FLAGS;
  return [...base, ...(needsNoSandbox() ? ['--no-sandbox'] : []), ...opts.extra];
}
