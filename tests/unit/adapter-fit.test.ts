import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { resolutionProblem } from '../../server/run/adapter-fit.js';

const aurora = WorkloadManifest.parse(JSON.parse(readFileSync('workloads/vfx/aurora-slab.json', 'utf8')));
const sweep = WorkloadManifest.parse(JSON.parse(readFileSync('workloads/materials/antique-gold-quality-sweep.json', 'utf8')));
const dissolve = WorkloadManifest.parse(JSON.parse(readFileSync('workloads/materials/instanced-dissolve.json', 'utf8')));
const at = (width: number, height: number, dpr: number) => WorkloadManifest.parse({ ...aurora, resolution: { width, height, dpr } });

describe('resolutionProblem', () => {
  it('accepts a render target within the limit, edge included', () => {
    expect(resolutionProblem(at(128, 72, 1), 128)).toBeUndefined();
  });

  it('names resolution and the device-pixel size (dpr applied) past the limit', () => {
    expect(resolutionProblem(at(100, 50, 2), 128)).toEqual({
      path: ['resolution'],
      message: "resolution 200x100 exceeds this adapter's maxTextureDimension2D 128",
    });
    expect(resolutionProblem(at(16, 200, 1), 128)?.message).toMatch(/16x200/);
  });

  it('checks the supersampled sweep reference at its own size (96 x 4 = 384)', () => {
    expect(resolutionProblem(sweep, 384)).toBeUndefined();
    expect(resolutionProblem(sweep, 383)).toEqual({
      path: ['sweep', 'reference', 'supersample'],
      message: "the supersampled sweep reference at 384x384 exceeds this adapter's maxTextureDimension2D 383",
    });
  });

  it('names the extreme whose own resolution does not fit', () => {
    const sized = WorkloadManifest.parse({
      ...dissolve,
      extremes: [dissolve.extremes![0], { ...dissolve.extremes![1], resolution: { width: 16, height: 300 } }],
    });
    expect(resolutionProblem(sized, 256)).toEqual({
      path: ['extremes', 1, 'resolution'],
      message: "extreme dissolve-1 at 16x300 exceeds this adapter's maxTextureDimension2D 256",
    });
  });
});
