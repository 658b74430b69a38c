import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { gtaoShaderMetrics } from '../../mechanisms/gtao/gtao-shaders.js';
import { MetricSet } from '../../mechanisms/shared/metric-set.js';
import { WorkloadManifest } from '../../schemas/manifest.js';
import type { PageBuildResult } from '../../schemas/page-protocol.js';
import { evaluateGate } from '../../server/gates/evaluate-gates.js';

const manifest = WorkloadManifest.parse(
  JSON.parse(readFileSync(new URL('../../workloads/ao/gtao-shader-taps.json', import.meta.url), 'utf8')),
);
const arm = (name: string, facts: Record<string, number>): PageBuildResult['arms'][number] => ({
  name,
  features: [],
  passes: [],
  nodeCounts: {},
  facts,
  views: [],
  compileMs: 0,
});

/** The shipped gates of gtao-shader-taps over the metrics computed from these WGSL read counts. */
function verdicts(main: Record<string, number>, reconstructed: Record<string, number>): Record<string, string> {
  const out = new MetricSet();
  gtaoShaderMetrics(
    {
      manifest,
      build: { arms: [arm('main', main), arm('x-reconstructed-normals', reconstructed)], compileMs: 0 },
      targets: new Map(),
      adapter: 'test',
      primary: 'main',
    },
    out,
  );
  return Object.fromEntries(
    manifest.gates
      .filter((g) => g.metric.startsWith('wgsl.'))
      .map((g) => [g.id, evaluateGate(g, out.metrics[g.metric], { adapterClass: 'software', unavailable: out.unavailable }).verdict]),
  );
}

// Counts as r185 generates them: the denoise reads depth once per tap (1 + 16) with the normal
// attachment and 1 + 9 per tap with normals from depth; GTAO has 3 depth read sites, 12 from depth.
const MRT = { 'built.wgsl.denoise-depth-reads': 17, 'built.wgsl.gtao-depth-read-sites': 3 };
const FROM_DEPTH = {
  'built.wgsl.denoise-depth-reads': 170,
  'built.wgsl.denoise-filtered-samples': 17,
  'built.wgsl.gtao-depth-read-sites': 12,
};

describe('gtao-shader-taps gates over WGSL read counts', () => {
  it('pass on the counts r185 generates', () => {
    expect(verdicts(MRT, FROM_DEPTH)).toEqual({
      'denoise-taps-per-pixel': 'PASS',
      'depth-loads-per-normal': 'PASS',
      'denoise-depth-loads-per-normal': 'PASS',
      'denoise-reconstructs-no-normals': 'PASS',
    });
  });

  it('fail on a denoise of another tap count, or a normal reconstruction of another load count', () => {
    // 12 neighbour taps: 13 filtered samples, 13 and 130 depth reads.
    expect(
      verdicts(
        { ...MRT, 'built.wgsl.denoise-depth-reads': 13 },
        { ...FROM_DEPTH, 'built.wgsl.denoise-filtered-samples': 13, 'built.wgsl.denoise-depth-reads': 130 },
      )['denoise-taps-per-pixel'],
    ).toBe('FAIL');
    // A 5-load normal reconstruction: 17 * (1 + 5) denoise depth reads, 3 + 5 GTAO sites.
    const five = verdicts(MRT, { ...FROM_DEPTH, 'built.wgsl.denoise-depth-reads': 102, 'built.wgsl.gtao-depth-read-sites': 8 });
    expect([five['depth-loads-per-normal'], five['denoise-depth-loads-per-normal']]).toEqual(['FAIL', 'FAIL']);
  });

  it('are insufficient, not passed, when the reconstructed-normals arm is missing', () => {
    const out = new MetricSet();
    gtaoShaderMetrics(
      { manifest, build: { arms: [arm('main', MRT)], compileMs: 0 }, targets: new Map(), adapter: 'test', primary: 'main' },
      out,
    );
    expect(out.unavailable.map((u) => u.metric)).toEqual([
      'wgsl.denoise-taps-per-pixel',
      'wgsl.denoise-depth-loads-per-normal',
      'wgsl.gtao-depth-loads-per-normal',
    ]);
  });
});
