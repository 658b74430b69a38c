import { mkdir, mkdtemp, symlink, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { Readable } from 'node:stream';
import sharp from 'sharp';
import * as tar from 'tar';
import { describe, expect, it } from 'vitest';
import type { DecodedTarget } from '../../mechanisms/shared/decoded-target.js';
import { MetricSet } from '../../mechanisms/shared/metric-set.js';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { decodePngLinear, srgbToLinear } from '../../server/image/png-decode.js';
import { scanValues } from '../../server/image/readback.js';
import { viewStatistic } from '../../server/image/view-statistics.js';
import { genericMetrics } from '../../server/metrics/generic-metrics.js';
import { readWorkloadArchive } from '../../server/module/workload-archive.js';
import { attachFiles, readFromFolder } from '../../server/module/workload-files.js';

const image = (width: number, height: number, rgba: (x: number, y: number) => number[]) => {
  const data = new Float32Array(width * height * 4);
  for (let y = 0; y < height; y++) for (let x = 0; x < width; x++) data.set(rgba(x, y), (y * width + x) * 4);
  return { width, height, channels: 4, data };
};
/** A module workload gating `gates` (metric keys) at <= 0. */
const moduleManifest = (entry: string, gates = ['view.main.color.non-finite'], extra: Record<string, unknown> = {}) =>
  WorkloadManifest.parse({
    manifestVersion: 1,
    id: 'generic',
    skill: 'threejs-procedural-materials',
    title: 'generic metrics',
    route: { scenario: null, mechanism: null, mode: null, tier: null, camera: null },
    seed: 1,
    resolution: { width: 16, height: 16, dpr: 1 },
    graph: { kind: 'module', entry, params: {} },
    features: [],
    framePolicy: { mode: 'quick' },
    gates: gates.map((metric, i) => ({
      id: `g${i}`,
      claim: 'visualCorrectness',
      metric,
      comparison: '<=',
      threshold: { value: 0, unit: 'x', label: 'Gated', source: 'test' },
    })),
    ...extra,
  });
const target = (arm: string, view: string, img: ReturnType<typeof image>): DecodedTarget => ({
  ...img,
  name: `${arm}.${view}`,
  arm,
  role: 'final-linear',
});

describe('view statistics', () => {
  // A 4x2 ramp: red = x, so the row means are 1.5 and the p50 of 0,1,2,3,0,1,2,3 is 1.5.
  const ramp = image(4, 2, (x) => [x, 0, 0, 1]);
  it('takes mean, min, max and quantiles of a channel over the view', () => {
    expect(viewStatistic(ramp, 'r', 'mean').value).toBe(1.5);
    expect(viewStatistic(ramp, 'r', 'min').value).toBe(0);
    expect(viewStatistic(ramp, 'r', 'max').value).toBe(3);
    expect(viewStatistic(ramp, 'r', { quantile: 0.5 }).value).toBe(1.5);
    expect(viewStatistic(ramp, 'luminance', 'max').value).toBeCloseTo(0.2126 * 3, 12);
  });
  it('restricts to a mask view or a rectangle, and leaves non-finite values out', () => {
    const mask = image(4, 2, (x) => [x >= 2 ? 1 : 0, 0, 0, 1]);
    expect(viewStatistic(ramp, 'r', 'mean', { kind: 'mask', mask })).toEqual({ value: 2.5, pixels: 4, excludedNonFinite: 0 });
    expect(viewStatistic(ramp, 'r', 'mean', { kind: 'rect', x: 1, y: 1, width: 2, height: 1 }).value).toBe(1.5);
    const holed = image(2, 1, (x) => [x === 0 ? NaN : 4, 0, 0, 1]);
    expect(viewStatistic(holed, 'r', 'mean')).toEqual({ value: 4, pixels: 1, excludedNonFinite: 1 });
    expect(viewStatistic(holed, 'r', 'mean', { kind: 'rect', x: 0, y: 0, width: 1, height: 1 })).toEqual({
      value: NaN,
      pixels: 0,
      excludedNonFinite: 1,
    });
    expect(() => viewStatistic(ramp, 'r', 'mean', { kind: 'rect', x: 3, y: 0, width: 2, height: 1 })).toThrow(/outside/);
  });
});

describe('golden PNG decoding', () => {
  it('decodes 8-bit grey, RGB and RGBA PNGs to linear light through the sRGB EOTF, as sharp reads them', async () => {
    const w = 13;
    const h = 7;
    for (const channels of [1, 3, 4] as const) {
      const raw = Buffer.from(Array.from({ length: w * h * channels }, (_, i) => (i * 37 + (i >> 3) * 11) % 256));
      const png = await sharp(raw, { raw: { width: w, height: h, channels } })
        .png({ adaptiveFiltering: true })
        .toBuffer();
      const img = decodePngLinear(png);
      expect([img.width, img.height, img.channels]).toEqual([w, h, 4]);
      for (let i = 0; i < w * h; i++) {
        const px = raw.subarray(i * channels, (i + 1) * channels);
        expect(img.data[i * 4]).toBeCloseTo(srgbToLinear(px[0]! / 255), 6);
        expect(img.data[i * 4 + 2]).toBeCloseTo(srgbToLinear(px[channels === 1 ? 0 : 2]! / 255), 6);
        expect(img.data[i * 4 + 3]).toBeCloseTo(channels === 4 ? px[3]! / 255 : 1, 6);
      }
    }
    expect(() => decodePngLinear(Buffer.from('not a png'))).toThrow(/not a PNG/);
  });
});

describe('generic metrics', () => {
  const manifestWith = (gates: string[], extra: Record<string, unknown> = {}) => moduleManifest('./m.ts', gates, extra);
  const compute = (manifest: WorkloadManifest, targets: DecodedTarget[], facts: Record<string, number> = {}) => {
    const set = new MetricSet();
    const scans = new Map(targets.map((t) => [t.name, scanValues(t.data, 4, { type: 'float32' })]));
    genericMetrics(
      {
        manifest,
        build: { arms: [{ name: 'main', features: [], passes: [], nodeCounts: {}, facts, views: [], compileMs: 0 }], compileMs: 0 },
        targets: new Map(targets.map((t) => [t.name, t])),
        adapter: 'test',
        primary: 'main',
        scans,
        requested: manifest.gates.map((g) => g.metric),
      },
      set,
    );
    return set;
  };
  const checker = image(16, 16, (x, y) => [(x + y) % 2, 0.5, 0, 1]);

  it('counts non-finite and half-float overflow values of a view, and reads facts by arm', () => {
    const bad = image(16, 16, (x) => [x === 0 ? NaN : x === 1 ? 70000 : 0, 0, 0, 1]);
    const set = compute(
      manifestWith(['view.main.color.non-finite', 'view.main.color.half-overflow', 'facts.main.wgsl.derivative-ops']),
      [target('main', 'color', bad)],
      { 'wgsl.derivative-ops': 2 },
    );
    expect(set.metrics['view.main.color.non-finite']?.value).toBe(16);
    expect(set.metrics['view.main.color.half-overflow']?.value).toBe(16);
    expect(set.metrics['facts.main.wgsl.derivative-ops']?.value).toBe(2);
  });

  it('reads an effect without and with its bloom against the view without it, and names a malformed key', () => {
    // Base 1; the effect adds 1 on the checker's white texels without bloom and 3 with: same structure, peaks ln 2 and ln 4.
    const base = image(16, 16, () => [1, 1, 1, 1]);
    const raw = image(16, 16, (x, y) =>
      Array(3)
        .fill(1 + ((x + y) % 2))
        .concat(1),
    );
    const bloomed = image(16, 16, (x, y) =>
      Array(3)
        .fill(1 + 3 * ((x + y) % 2))
        .concat(1),
    );
    const keys = [
      'legibility.main.raw.bloomed.base.structure',
      'legibility.main.raw.bloomed.base.peak-ratio',
      'legibility.main.raw.bloomed.ssim',
    ];
    const set = compute(manifestWith(keys), [target('main', 'raw', raw), target('main', 'bloomed', bloomed), target('main', 'base', base)]);
    expect(set.metrics[keys[0]!]?.value).toBeCloseTo(1, 9);
    expect(set.metrics[keys[1]!]?.value).toBeCloseTo(Math.log(2) / Math.log(4), 6);
    expect(set.unavailable.find((u) => u.metric === keys[2])?.reason).toMatch(/expected legibility\.<arm>\.<raw>\.<bloomed>\.<base>/);
  });

  it('compares a view with another arm, box-filtering a reference rendered at an integer multiple', () => {
    // The 2x reference holds each checker texel as a 2x2 block, so its box filter is the view itself.
    const reference = image(
      32,
      32,
      (x, y) => checker.data.slice(((y >> 1) * 16 + (x >> 1)) * 4, ((y >> 1) * 16 + (x >> 1)) * 4 + 4) as unknown as number[],
    );
    const shifted = image(16, 16, (x, y) => [(x + y + 1) % 2, 0.5, 0, 1]);
    const metrics = [
      'compare.main.color.ref.rmse',
      'compare.main.color.ref.flip-ldr',
      'compare.other.color.main.rmse',
      'compare.main.color.missing.ssim',
    ];
    const set = compute(manifestWith(metrics), [
      target('main', 'color', checker),
      target('ref', 'color', reference),
      target('other', 'color', shifted),
    ]);
    expect(set.metrics['compare.main.color.ref.rmse']?.value).toBe(0);
    expect(set.metrics['compare.main.color.ref.flip-ldr']?.value).toBe(0);
    // Red differs by 1 everywhere, green and blue not: RMSE over RGB is sqrt(1/3).
    expect(set.metrics['compare.other.color.main.rmse']?.value).toBeCloseTo(Math.sqrt(1 / 3), 6);
    expect(set.unavailable).toEqual([
      { metric: 'compare.main.color.missing.ssim', reason: expect.stringMatching(/no readback missing\.color/) },
    ]);
  });

  it('compares a view with a golden image beside the manifest: zero against itself, more against a changed one', () => {
    const f32 = (img: ReturnType<typeof image>) => Buffer.from(img.data.buffer).toString('base64');
    const changed = image(16, 16, (x, y) => (x < 8 ? [(x + y) % 2, 0.5, 0, 1] : [0, 0, 0, 1]));
    const goldens = { same: { view: 'color', file: 'golden/same.f32' }, changed: { view: 'color', file: 'golden/changed.f32' } };
    const files = {
      'm.ts': Buffer.from('export default 1').toString('base64'),
      'golden/same.f32': f32(checker),
      'golden/changed.f32': f32(changed),
    };
    const set = compute(manifestWith(['golden.same.flip-ldr', 'golden.changed.flip-ldr', 'golden.absent.rmse'], { goldens, files }), [
      target('main', 'color', checker),
    ]);
    expect(set.metrics['golden.same.flip-ldr']?.value).toBe(0);
    expect(set.metrics['golden.changed.flip-ldr']?.value).toBeGreaterThan(0.1);
    expect(set.unavailable.map((u) => u.reason)).toEqual([expect.stringMatching(/no golden image absent/)]);
  });

  it('says why a key it cannot parse has no value', () => {
    const set = compute(manifestWith(['view.main.color.luma.mean', 'view.main.color.r.p101']), [target('main', 'color', checker)]);
    expect(set.unavailable.map((u) => u.reason)).toEqual([
      expect.stringMatching(/unknown channel luma/),
      expect.stringMatching(/unknown statistic p101/),
    ]);
  });
});

describe("a module's files", () => {
  it('carries exactly the source closure, and refuses imports from outside the folder or of other packages', async () => {
    const root = await mkdtemp(path.join(os.tmpdir(), 're-files-'));
    const dir = path.join(root, 'project');
    await mkdir(path.join(dir, 'lib'), { recursive: true });
    await writeFile(path.join(root, 'secret.ts'), 'export const secret = 1;\n');
    await writeFile(path.join(dir, 'lib/util.ts'), 'export const k = 2;\n');
    await writeFile(path.join(dir, 'unused.ts'), 'export const u = 3;\n');
    await symlink(path.join(root, 'secret.ts'), path.join(dir, 'linked.ts'));
    await writeFile(
      path.join(dir, 'ok.ts'),
      "import * as THREE from 'three/webgpu';\nimport { k } from './lib/util';\nexport default () => ({ k, THREE });\n",
    );
    await writeFile(path.join(dir, 'up.ts'), "import { secret } from '../secret';\nexport default () => secret;\n");
    await writeFile(path.join(dir, 'link.ts'), "import { secret } from './linked';\nexport default () => secret;\n");
    await writeFile(path.join(dir, 'bare.ts'), "import x from 'lodash';\nexport default () => x;\n");
    const attached = await attachFiles(moduleManifest('./ok.ts'), readFromFolder(dir));
    expect(Object.keys(attached.files ?? {}).sort()).toEqual(['lib/util.ts', 'ok.ts']);
    await expect(attachFiles(moduleManifest('up.ts'), readFromFolder(dir))).rejects.toThrow(
      /up\.ts:1:\d+: cannot import "\.\.\/secret": it lies outside the workload's folder/,
    );
    await expect(attachFiles(moduleManifest('link.ts'), readFromFolder(dir))).rejects.toThrow(/cannot import "\.\/linked": no such file/);
    await expect(attachFiles(moduleManifest('bare.ts'), readFromFolder(dir))).rejects.toThrow(/cannot import "lodash"/);
  });

  it('reads an archive with the manifest at its root or under one folder, and refuses links and paths out of it', async () => {
    const root = await mkdtemp(path.join(os.tmpdir(), 're-archive-'));
    await mkdir(path.join(root, 'w'));
    await writeFile(path.join(root, 'w/manifest.json'), '{}');
    await writeFile(path.join(root, 'w/m.ts'), 'export default 1;\n');
    await symlink('/etc/passwd', path.join(root, 'w/passwd'));
    const archive = (cwd: string, entries: string[]) =>
      Readable.from(tar.create({ gzip: true, cwd, portable: true }, entries) as unknown as AsyncIterable<Buffer>);
    const rootLevel = await readWorkloadArchive(archive(path.join(root, 'w'), ['manifest.json', 'm.ts']));
    expect([rootLevel.manifest.toString(), [...rootLevel.files.keys()]]).toEqual(['{}', ['m.ts']]);
    expect([...(await readWorkloadArchive(archive(root, ['w/manifest.json', 'w/m.ts']))).files.keys()]).toEqual(['m.ts']);
    await expect(readWorkloadArchive(archive(path.join(root, 'w'), ['manifest.json', 'passwd']))).rejects.toThrow(
      /passwd: a SymbolicLink entry/,
    );
    await expect(readWorkloadArchive(archive(path.join(root, 'w'), ['m.ts']))).rejects.toThrow(/no manifest\.json/);
    await expect(readWorkloadArchive(Readable.from([Buffer.from('not gzip at all')]))).rejects.toThrow(/workload archive|manifest/);
  });
});

describe('module manifests', () => {
  const issuesOf = (extra: Record<string, unknown>, graph: Record<string, unknown> = {}) => {
    const base = moduleManifest('./m.ts');
    const r = WorkloadManifest.safeParse({ ...base, graph: { ...base.graph, params: { stripes: 4 }, ...graph }, ...extra });
    return r.success ? [] : r.error.issues.map((i) => `${i.path.join('.')}: ${i.message}`);
  };
  it('take any skill, override only the parameters the module declares, and name only files that travel with them', () => {
    expect(issuesOf({ skill: 'threejs-procedural-vfx' })).toEqual([]);
    expect(
      issuesOf({
        comparison: {
          metric: 'd',
          baseline: { name: 'a', features: [], params: { stripes: 8 } },
          candidate: { name: 'b', features: [], params: { stripe: 8 } },
        },
      }),
    ).toEqual(['comparison.candidate.params.stripe: module graphs have no parameter stripe']);
    expect(issuesOf({}, { entry: '../outside.ts' })[0]).toMatch(/^graph.entry: a relative path inside the manifest folder/);
    expect(issuesOf({ files: { 'other.ts': 'AA==' }, goldens: { g: { view: 'color', file: 'g.png' } } })).toEqual([
      "graph.entry: ./m.ts is not among the workload's files",
      "goldens.g.file: g.png is not among the workload's files",
    ]);
  });
});
