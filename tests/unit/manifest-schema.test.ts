import { readdirSync, readFileSync } from 'node:fs';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { SKILL_OF_GRAPH, WorkloadManifest } from '../../schemas/manifest.js';

/** Manifests are mutated freely here, so they are untyped JSON. */
// biome-ignore lint/suspicious/noExplicitAny: manifests are mutated freely here
type Json = any;

const files = readdirSync(new URL('../../workloads/', import.meta.url), { recursive: true, encoding: 'utf8' })
  .filter((f) => f.endsWith('.json'))
  .sort();
const load = (rel: string): Json => JSON.parse(readFileSync(new URL(`../../workloads/${rel}`, import.meta.url), 'utf8'));
const gtao = load('ao/gtao-wall-receiver.json');
const copy = (): Json => structuredClone(gtao);

/** The issues of a manifest that must not parse, as joined paths and messages. */
function issues(m: unknown): { path: string; message: string }[] {
  const r = WorkloadManifest.safeParse(m);
  expect(r.success).toBe(false);
  return r.success ? [] : r.error.issues.map((i) => ({ path: i.path.join('.'), message: i.message }));
}

describe('WorkloadManifest: the shipped workloads', () => {
  it.each(files)('%s parses and its skill matches its graph', (rel) => {
    const r = WorkloadManifest.safeParse(load(rel));
    expect(r.error?.issues).toBeUndefined();
    expect(r.success).toBe(true);
    expect(r.data!.skill).toBe(SKILL_OF_GRAPH[r.data!.graph.kind]);
  });
});

describe('WorkloadManifest: rejections name the path', () => {
  it('rejects an unknown top-level field at the root, naming the key', () => {
    const m = copy();
    m.notes = 'hi';
    expect(issues(m)).toContainEqual({ path: '', message: expect.stringContaining('notes') });
  });

  it("refuses a lens flare outside the seed's configuration ranges (FOV 26-105, strength 0-2, effect mix 0 or 1)", () => {
    const flare = (over: Record<string, unknown>) => ({
      ...load('vfx/lens-flare.json'),
      graph: { ...load('vfx/lens-flare.json').graph, ...over },
    });
    expect(issues(flare({ fovDeg: 25 }))).toContainEqual({ path: 'graph.fovDeg', message: 'Too small: expected number to be >=26' });
    expect(issues(flare({ fovDeg: 106 }))).toContainEqual({ path: 'graph.fovDeg', message: 'Too big: expected number to be <=105' });
    expect(issues(flare({ strength: 2.5 }))).toContainEqual({ path: 'graph.strength', message: 'Too big: expected number to be <=2' });
    expect(issues(flare({ effectMix: 0.5 }))).toContainEqual({
      path: 'graph.effectMix',
      message: 'Invalid input: expected int, received number',
    });
  });

  it('rejects GTAO samples 65 at graph.samples', () => {
    const m = copy();
    m.graph.samples = 65;
    expect(issues(m)).toContainEqual({ path: 'graph.samples', message: expect.stringContaining('64') });
  });

  it("checks a comparison arm's own parameter overrides against the graph, at comparison.<arm>.params", () => {
    const m = copy();
    m.comparison.baseline.params = { drawUntil: 'visibility' };
    expect(WorkloadManifest.safeParse(m).success).toBe(true);
    m.comparison.baseline.params = { drawUntill: 'visibility' };
    expect(issues(m)).toContainEqual({
      path: 'comparison.baseline.params.drawUntill',
      message: 'gtao graphs have no parameter drawUntill',
    });
    m.comparison.baseline.params = { samples: 0 };
    expect(issues(m)).toContainEqual({ path: 'comparison.baseline.params.samples', message: expect.stringContaining('>=1') });
    m.comparison.baseline.params = { 'features.ao': true };
    expect(issues(m).map((i) => i.path)).toContain('comparison.baseline.params.features.ao');
  });

  it('rejects width 9000 at resolution.width', () => {
    const m = copy();
    m.resolution.width = 9000;
    expect(issues(m)).toContainEqual({ path: 'resolution.width', message: expect.stringContaining('8192') });
  });

  it('rejects 4096 x 4096 at dpr 1 as over the pixel budget, at resolution', () => {
    const m = copy();
    m.resolution = { width: 4096, height: 4096, dpr: 1 };
    // 4096 * 4096 = 16777216 > 8388608 (= 2^23); each side alone is within 8192
    expect(issues(m)).toEqual([{ path: 'resolution', message: 'device pixels 16777216 exceed the budget 8388608' }]);
  });

  it('rejects minSamples > maxSamples at framePolicy.minSamples', () => {
    const m = copy();
    m.framePolicy.minSamples = 81; // maxSamples is 80
    expect(issues(m)).toEqual([{ path: 'framePolicy.minSamples', message: 'minSamples must not exceed maxSamples' }]);
  });

  it('rejects a duplicate gate id at gates.1.id', () => {
    const m = copy();
    m.gates[1].id = m.gates[0].id;
    expect(issues(m)).toEqual([{ path: 'gates.1.id', message: 'duplicate gate id taps-per-pixel' }]);
  });

  it('rejects a configuration check that reuses a gate id, at configuration.0.id', () => {
    const m = copy();
    m.configuration = [{ ...m.gates[0], claim: undefined }].map(({ claim: _c, ...rest }: Json) => rest);
    expect(issues(m)).toContainEqual({ path: 'configuration.0.id', message: `duplicate gate id ${m.gates[0].id}` });
  });

  it('rejects a seed value that is not Authored, at seedValues.<key>.label', () => {
    const m = copy();
    m.seedValues = { 'probe-size': { values: [32, 16], unit: 'texels', label: 'Measured', source: 'seed' } };
    expect(issues(m).map((i) => i.path)).toContain('seedValues.probe-size.label');
  });

  it("accepts an extreme resolution 'transpose' and nothing else as a word", () => {
    const m = copy();
    m.extremes = [{ id: 'portrait', params: {}, resolution: 'transpose' }];
    expect(WorkloadManifest.safeParse(m).success).toBe(true);
    m.extremes = [{ id: 'portrait', params: {}, resolution: 'portrait' }];
    expect(issues(m).map((i) => i.path)).toContain('extremes.0.resolution');
  });

  it("rejects a '==' gate without tolerance at its tolerance", () => {
    const m = copy();
    delete m.gates[4].tolerance; // hdr-finite, '=='
    expect(issues(m)).toEqual([{ path: 'gates.4.tolerance', message: "a '==' gate needs a tolerance" }]);
  });

  it('rejects a skill that does not match the graph kind at skill', () => {
    const m = copy();
    m.skill = 'threejs-procedural-vfx';
    expect(issues(m)).toEqual([{ path: 'skill', message: 'graph gtao belongs to threejs-ambient-contact-shading' }]);
  });

  it('accepts seeds 0 .. 2^32 - 1 and rejects -1 and 2^32', () => {
    for (const seed of [0, 2 ** 32 - 1]) expect(WorkloadManifest.safeParse({ ...copy(), seed }).success).toBe(true);
    for (const seed of [-1, 2 ** 32, 1.5]) expect(issues({ ...copy(), seed }).map((i) => i.path)).toEqual(['seed']);
  });

  it('allows a URL-like title (free text) but rejects an unknown graph kind at graph.kind', () => {
    expect(WorkloadManifest.safeParse({ ...copy(), title: 'see https://example.com/gtao?x=1&y=<2>' }).success).toBe(true);
    const m = copy();
    m.graph.kind = 'ssao';
    expect(issues(m).map((i) => i.path)).toEqual(['graph.kind']);
  });
});

describe('WorkloadManifest: hostile input', () => {
  it('structurally broken near-valid manifests fail without throwing', () => {
    // each breaks a field the cross-field refinements read
    const breakers: ((m: Json) => void)[] = [
      (m) => delete m.resolution,
      (m) => (m.graph = null),
      (m) => (m.gates = [null]),
      (m) => (m.gates = 'x'),
      (m) => (m.comparison.baseline = null),
      (m) => (m.framePolicy.minSamples = null),
      (m) => (m.resolution.width = '160'),
    ];
    for (const brk of breakers) {
      const m = copy();
      brk(m);
      expect(() => WorkloadManifest.safeParse(m)).not.toThrow();
      expect(WorkloadManifest.safeParse(m).success).toBe(false);
    }
  });

  it('random JSON values never make safeParse throw (property)', () => {
    fc.assert(
      fc.property(fc.jsonValue(), (v) => {
        expect(WorkloadManifest.safeParse(v).success).toBe(false);
      }),
    );
  });

  it('replacing any top-level field with random JSON never throws (property)', () => {
    const keys = Object.keys(gtao);
    fc.assert(
      fc.property(fc.constantFrom(...keys), fc.jsonValue(), (key, v) => {
        const m = { ...copy(), [key]: v };
        expect(() => WorkloadManifest.safeParse(m)).not.toThrow();
      }),
    );
  });
});
