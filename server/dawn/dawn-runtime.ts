import { existsSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { PageCallError } from '../browser/page-session.js';
import { PROJECT_ROOT, RENDERER_PAGE_DIR, type ServiceConfig } from '../config.js';
import type { RenderSession, RuntimeDriver, WorkloadRuntime } from '../run/workload-runtime.js';
import { DawnSession, IpcIngest } from './dawn-session.js';

/** The Node entry of the renderer page (built by `npm run build` from renderer-page/src/dawn-page.ts). */
export const DAWN_PAGE_SCRIPT = path.join(RENDERER_PAGE_DIR, 'dist', 'dawn-page.js');
const WEBGPU_PACKAGE = path.join(PROJECT_ROOT, 'node_modules', 'webgpu', 'package.json');

/**
 * dawn.node options, one per entry. Vulkan as in Chromium on Linux. Dawn rounds timestamps to
 * 2^16 ns unless told not to (seen here: every duration a multiple of 65,536 ns); Chromium's
 * --enable-webgpu-developer-features lifts the same quantization.
 */
export const DAWN_FLAGS = ['backend=vulkan', 'disable-dawn-features=timestamp_quantization'];

export interface DawnRuntimeOptions {
  /** Use the Vulkan drivers the environment names; otherwise SwiftShader's ICD. */
  hardwareGpu: boolean;
  swiftshaderIcd: string;
  pageCallTimeoutMs: number;
}

export function dawnOptionsFrom(config: ServiceConfig): DawnRuntimeOptions {
  return { hardwareGpu: config.hardwareGpu, swiftshaderIcd: config.swiftshaderIcd, pageCallTimeoutMs: config.pageCallTimeoutMs };
}

/**
 * The renderer page in Node on Dawn's own binding (npm `webgpu`), one page process per job. It runs
 * only the shipped page bundle: Node is no sandbox, so no code from a manifest or a request reaches it.
 */
export class DawnRuntime implements WorkloadRuntime, RuntimeDriver {
  readonly runtime = 'dawn-node' as const;
  readonly flags = DAWN_FLAGS;
  private readonly ingest = new IpcIngest();
  private webgpuVersion: string | undefined;

  constructor(readonly options: DawnRuntimeOptions) {}

  get version(): string {
    return `dawn.node (npm webgpu ${this.webgpuVersion ?? 'unknown'}) on Node ${process.versions.node}`;
  }

  get automationSurface(): string {
    return `${this.version}, renderer page in a child process over IPC`;
  }

  async acquire(): Promise<{ harness: IpcIngest; driver: DawnRuntime }> {
    this.webgpuVersion ??= webgpuVersion();
    return { harness: this.ingest, driver: this };
  }

  async openSession(ingest: IpcIngest): Promise<RenderSession> {
    if (!existsSync(DAWN_PAGE_SCRIPT))
      throw new PageCallError(`no WebGPU page for the dawn runtime: ${DAWN_PAGE_SCRIPT} is missing (npm run build)`, 'page-error');
    return DawnSession.open(ingest, { script: DAWN_PAGE_SCRIPT, env: this.pageEnv(), timeoutMs: this.options.pageCallTimeoutMs });
  }

  /** The page process's environment: Vulkan pointed at SwiftShader unless a hardware GPU was asked for. */
  private pageEnv(): NodeJS.ProcessEnv {
    const env: NodeJS.ProcessEnv = { ...process.env, RENDER_EVIDENCE_DAWN_FLAGS: DAWN_FLAGS.join('\n') };
    if (this.options.hardwareGpu) return env;
    const icd = this.options.swiftshaderIcd;
    if (!existsSync(icd)) {
      throw new PageCallError(
        `no WebGPU adapter for the dawn runtime: no SwiftShader Vulkan ICD at ${icd} (set RENDER_EVIDENCE_SWIFTSHADER_ICD, or --hardware-gpu for the system's Vulkan driver)`,
        'page-error',
      );
    }
    // The newer loader variable wins over the older one: drop it so only SwiftShader is seen.
    delete env.VK_DRIVER_FILES;
    env.VK_ICD_FILENAMES = icd;
    // Chromium ships its Vulkan loader beside the ICD; a system loader, where there is one, still works.
    env.LD_LIBRARY_PATH = [path.dirname(icd), env.LD_LIBRARY_PATH].filter(Boolean).join(':');
    return env;
  }

  /** No long-lived process: each page is its own, started by page() and ended with its job. */
  readonly launches = 0;

  async page(driver: RuntimeDriver, ingest: IpcIngest): Promise<{ session: RenderSession; opened: string }> {
    return { session: await driver.openSession(ingest), opened: 'a dawn.node page process started for this job' };
  }

  async release(session: RenderSession): Promise<void> {
    await session.close();
  }

  /** Every session is its own process, ended with its job: nothing outlives a job to restart. */
  async restartBrowser(): Promise<void> {}

  async close(): Promise<void> {}
}

function webgpuVersion(): string {
  try {
    return (JSON.parse(readFileSync(WEBGPU_PACKAGE, 'utf8')) as { version: string }).version;
  } catch {
    throw new PageCallError(
      `no WebGPU for the dawn runtime: npm package webgpu not found at ${path.dirname(WEBGPU_PACKAGE)} (npm install webgpu@0.6.2)`,
      'page-error',
    );
  }
}
