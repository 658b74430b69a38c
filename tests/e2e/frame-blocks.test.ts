import { mkdtemp, readFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { z } from 'zod';
import type { CaptureSessionDocument, PerformanceEnvelope, RenderTargets } from '../../schemas/bundle-files.js';
import type { EvidenceManifest } from '../../schemas/evidence-manifest.js';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { PageBuildResult, PageFrameBlock, PageRendererInfo, type PageSample } from '../../schemas/page-protocol.js';
import type { PageSession } from '../../server/browser/browser-driver.js';
import { readStoredTexels } from '../../server/bundle/render-target-files.js';
import { configFromEnv } from '../../server/config.js';
import { planArms } from '../../server/run/arm-plan.js';
import { RenderRuntime, runtimeOptionsFrom } from '../../server/run/render-runtime.js';
import { runWorkload } from '../../server/run/run-workload.js';
import { cheapAurora } from '../helpers/cheap-workload.js';

/** The frame id three keyed a pass's timestamp query by (`…:f<id>`). */
const frameIdOf = (uid: string) => /:f(\d+)$/.exec(uid)![1]!;
const idsOf = (samples: PageSample[]) => samples.map((s) => [...new Set(s.passes.map((p) => frameIdOf(p.uid)))]);

describe('sampling blocks in the page and what the bundle records of a job (real Chromium)', () => {
  let runtime: RenderRuntime;
  let session: PageSession;
  const manifest = WorkloadManifest.parse(cheapAurora());

  beforeAll(async () => {
    runtime = new RenderRuntime(runtimeOptionsFrom(configFromEnv()));
    const { harness, driver } = await runtime.acquire();
    session = await driver.openSession(harness);
    await session.call('init', [], PageRendererInfo);
    await session.call('build', [planArms(manifest)], PageBuildResult);
  });
  afterAll(async () => {
    await session?.close();
    await runtime?.close();
  });

  const block = (frames: number, mode: 'pipelined' | 'isolated') =>
    session.call('frames', [Array.from({ length: frames }, () => 'main'), mode], PageFrameBlock);

  it('times every frame of a pipelined block by its own id, rotating a query pool too small for the block', async () => {
    // Room for two passes' queries: the pool must be resolved again and again within one block.
    await session.call('limitTimestampQueries', [4], z.undefined());
    const b = await block(12, 'pipelined');
    expect(b.mode).toBe('pipelined');
    expect(b.samples).toHaveLength(12);
    expect(b.resolves).toBeGreaterThan(2);
    for (const s of b.samples) expect(s.gpuMs).toBeGreaterThan(0);
    const ids = idsOf(b.samples);
    // One id per frame, a different one for every frame.
    expect(ids.every((i) => i.length === 1)).toBe(true);
    expect(new Set(ids.flat()).size).toBe(12);
    // Pipelined frame slots add up to the block.
    expect(b.samples.reduce((s, f) => s + f.wallMs, 0)).toBeCloseTo(b.wallMs, 6);
    await session.call('limitTimestampQueries', [2048], z.undefined());
  });

  it('renders a block ahead: each call returns the block the call before drew, every frame by its own id, pools rotating meanwhile', async () => {
    // Too small for one block: the second block rotates the pools while the first one's resolve is pending.
    await session.call('limitTimestampQueries', [4], z.undefined());
    const ahead = (frames: number) =>
      session.call('framesAhead', [Array.from({ length: frames }, () => 'main'), 'pipelined'], PageFrameBlock.nullable());
    expect(await ahead(5)).toBeNull();
    const first = (await ahead(6))!;
    const second = (await ahead(0))!;
    expect(first.samples).toHaveLength(5);
    expect(second.samples).toHaveLength(6);
    expect(await ahead(0)).toBeNull();
    const samples = [...first.samples, ...second.samples];
    for (const s of samples) expect(s.gpuMs).toBeGreaterThan(0);
    const ids = idsOf(samples);
    expect(ids.every((i) => i.length === 1)).toBe(true);
    expect(new Set(ids.flat()).size).toBe(11);
    await session.call('limitTimestampQueries', [2048], z.undefined());
  });

  it('drains the queue after each frame when isolated, and reports a frame without its own query as missing', async () => {
    const isolated = await block(3, 'isolated');
    expect(isolated.mode).toBe('isolated');
    for (const s of isolated.samples) expect(s.gpuMs).toBeGreaterThan(0);
    await session.call('limitTimestampQueries', [0], z.undefined());
    const missing = await block(3, 'pipelined');
    expect(missing.samples.map((s) => s.gpuMs)).toEqual([null, null, null]);
    expect(missing.samples.flatMap((s) => s.passes)).toEqual([]);
    await session.call('limitTimestampQueries', [2048], z.undefined());
  });

  it('records the frame mode, the blocks and every phase, keeps a page warm for the next job of its graph, and stores readbacks the reader decodes', async () => {
    const out = await mkdtemp(path.join(os.tmpdir(), 're-blocks-'));
    const isolated = await runWorkload(
      runtime,
      WorkloadManifest.parse({ ...cheapAurora(), framePolicy: { ...(cheapAurora().framePolicy as object), frames: 'isolated' } }),
      out,
    );
    const pipelined = await runWorkload(runtime, manifest, out);
    const read = async <T>(dir: string, file: string) => JSON.parse(await readFile(path.join(dir, file), 'utf8')) as T;
    expect((await read<PerformanceEnvelope>(isolated.dir, 'performance-envelope.json')).harness.frameMode).toBe('isolated');
    const perf = await read<PerformanceEnvelope>(pipelined.dir, 'performance-envelope.json');
    expect(perf.harness.frameMode).toBe('pipelined');
    expect(perf.harness.blocks.value).toBeGreaterThanOrEqual(1);

    const session2 = await read<CaptureSessionDocument>(pipelined.dir, 'capture-session.json');
    expect(session2.phases.map((p) => p.phase)).toEqual([
      'browser-reuse',
      'page-load',
      'renderer-init',
      'graph-build',
      'warm-up',
      'sampling',
      'readback',
      'extremes',
      'metrics-and-gates',
      'bundle-build',
    ]);
    expect(session2.phases.every((p) => p.ms.label === 'Measured' && p.ms.value >= 0)).toBe(true);
    expect(session2.phases.find((p) => p.phase === 'page-load')!.detail).toMatch(/warm page/);
    expect(pipelined.phases.at(-1)!.phase).toBe('bundle-write');

    const targets = await read<RenderTargets>(pipelined.dir, 'render-targets.json');
    const envelope = await read<EvidenceManifest>(pipelined.dir, 'evidence-manifest.json');
    for (const t of targets.targets) {
      const texels = await readStoredTexels(pipelined.dir, t);
      expect(texels.data.length * (t.texelType === 'float32' ? 4 : t.texelType === 'float16' ? 2 : 1)).toBe(t.byteLength.value);
      expect(Math.min(...texels.data.filter(Number.isFinite))).toBeCloseTo(
        Math.min(...t.perChannel.flatMap((c) => (c.min ? [c.min.value] : []))),
        6,
      );
      // Previews only of final images.
      expect(t.previewPath !== undefined, t.name).toBe(t.role.startsWith('final'));
    }
    expect(envelope.images.every((i) => i.role.startsWith('final'))).toBe(true);
  });
});
