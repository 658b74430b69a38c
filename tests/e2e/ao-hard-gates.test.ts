import { readFile } from 'node:fs/promises';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { z } from 'zod';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { PageBuildResult, PageRendererInfo } from '../../schemas/page-protocol.js';
import type { PageSession } from '../../server/browser/browser-driver.js';
import { configFromEnv } from '../../server/config.js';
import { planArms } from '../../server/run/arm-plan.js';
import { RenderRuntime, runtimeOptionsFrom } from '../../server/run/render-runtime.js';

/**
 * The ambient-contact-shading seed's hard gates, before any graph is built: a renderer on another
 * backend than WebGPU is refused, and stock GTAO refuses a reversed depth buffer. Both are refused
 * with an error that says why, in the real page.
 */
describe('AO hard gates in the real page', () => {
  let runtime: RenderRuntime;
  const session = async (): Promise<PageSession> => {
    const { harness, driver } = await runtime.acquire();
    return driver.openSession(harness);
  };

  beforeAll(() => {
    runtime = new RenderRuntime(runtimeOptionsFrom(configFromEnv()));
  });
  afterAll(async () => {
    await runtime?.close();
  });

  it('refuses a renderer that fell back to the WebGL backend', async () => {
    const page = await session();
    try {
      await expect(page.call('init', [{ backend: 'webgl' }], PageRendererInfo)).rejects.toThrow('WebGPU backend required');
      expect(await page.call('init', [], PageRendererInfo)).toMatchObject({ isWebGPUBackend: true });
    } finally {
      await page.close();
    }
  });

  it('refuses to build stock GTAO on a reversed depth buffer, and builds it on a standard one', async () => {
    const manifest = WorkloadManifest.parse(JSON.parse(await readFile('workloads/ao/gtao-open-plane.json', 'utf8')));
    const plan = planArms(manifest);
    const page = await session();
    try {
      await page.call('init', [{ reversedDepth: true }], PageRendererInfo);
      await expect(page.call('build', [plan], PageBuildResult)).rejects.toThrow('r185 GTAONode is not validated for reversed depth');
    } finally {
      await page.close();
    }
    const standard = await session();
    try {
      await standard.call('init', [], PageRendererInfo);
      expect((await standard.call('build', [plan], PageBuildResult)).arms.length).toBe(plan.arms.length);
      await standard.call('dispose', [], z.unknown());
    } finally {
      await standard.close();
    }
  });
});
