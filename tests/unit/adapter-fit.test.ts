import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { resolutionProblem } from '../../server/run/adapter-fit.js';

const aurora = WorkloadManifest.parse(JSON.parse(readFileSync('workloads/vfx/aurora-slab.json', 'utf8')));
const at = (width: number, height: number, dpr: number) => WorkloadManifest.parse({ ...aurora, resolution: { width, height, dpr } });

describe('resolutionProblem', () => {
  it('accepts a render target within the limit, edge included', () => {
    expect(resolutionProblem(at(128, 72, 1), 128)).toBeUndefined();
  });

  it('names resolution and the device-pixel size (dpr applied) past the limit', () => {
    expect(resolutionProblem(at(100, 50, 2), 128)).toEqual({ path: ['resolution'], message: "resolution 200x100 exceeds this adapter's maxTextureDimension2D 128" });
    expect(resolutionProblem(at(16, 200, 1), 128)?.message).toMatch(/16x200/);
  });
});
