import path from 'node:path';
import { fileURLToPath } from 'node:url';

/** The project root, whether running from source (tests) or from dist/. */
export const PROJECT_ROOT = (() => {
  const here = path.dirname(fileURLToPath(import.meta.url));
  return here.includes(`${path.sep}dist${path.sep}`) ? path.resolve(here, '..', '..') : path.resolve(here, '..');
})();

export const RENDERER_PAGE_DIR = path.join(PROJECT_ROOT, 'renderer-page');
export const THREE_DIR = path.join(PROJECT_ROOT, 'node_modules', 'three');

export interface ServiceConfig {
  port: number;
  host: string;
  dataDir: string;
  chromePath: string;
  /** Extra Chromium flags, e.g. the hardware-GPU set. */
  extraChromeFlags: string[];
  /** Drop SwiftShader selection so a real adapter is used. */
  hardwareGpu: boolean;
  pageCallTimeoutMs: number;
  token: string | undefined;
}

export function configFromEnv(overrides: Partial<ServiceConfig> = {}): ServiceConfig {
  const env = process.env;
  return {
    port: Number(env.PORT ?? 8080),
    host: env.HOST ?? '127.0.0.1',
    dataDir: path.resolve(env.RENDER_EVIDENCE_DATA ?? 'data'),
    chromePath: env.CHROME_PATH ?? '/usr/bin/chromium',
    extraChromeFlags: (env.RENDER_EVIDENCE_CHROME_FLAGS ?? '').split(/\s+/).filter(Boolean),
    hardwareGpu: env.RENDER_EVIDENCE_GPU === 'hardware',
    pageCallTimeoutMs: Number(env.RENDER_EVIDENCE_PAGE_TIMEOUT_MS ?? 120_000),
    token: env.RENDER_EVIDENCE_TOKEN || undefined,
    ...overrides,
  };
}
