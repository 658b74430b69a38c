import { describe, expect, it } from 'vitest';
import { materialLayersMetrics } from '../../mechanisms/material-layers/metrics.js';
import { causeField } from '../../mechanisms/material-leases/field.js';
import { materialLedgerMetrics } from '../../mechanisms/material-ledger/metrics.js';
import { materialSlotsMetrics } from '../../mechanisms/material-slots/metrics.js';
import type { DecodedTarget } from '../../mechanisms/shared/decoded-target.js';
import { MetricSet } from '../../mechanisms/shared/metric-set.js';
import { WorkloadManifest } from '../../schemas/manifest.js';

const FRAMES = { warmupFrames: 1, minSamples: 2, maxSamples: 4, maxSeconds: 5, targetRelativeHalfWidth: 0.5, confidence: 0.95 };
const manifest = (graph: Record<string, unknown>) =>
  WorkloadManifest.parse({
    manifestVersion: 1,
    id: 'synthetic',
    skill: 'threejs-procedural-materials',
    title: 'synthetic views',
    route: { scenario: 's', mechanism: 'm', mode: 'x', tier: 'full', camera: 'front' },
    seed: 1,
    resolution: { width: 16, height: 16, dpr: 1 },
    graph,
    features: [],
    framePolicy: FRAMES,
    gates: [
      {
        id: 'g',
        claim: 'mechanismCorrectness',
        metric: 'synthetic.metric',
        comparison: '<=',
        threshold: { value: 0, unit: 'u', label: 'Gated', source: 'synthetic' },
      },
    ],
  });

/** A 4 x 4 RGBA view of the main arm (stored as float32); `rgba(i)` gives pixel i's four values. */
const view = (name: string, rgba: (i: number) => number[]): DecodedTarget => ({
  name: `main.${name}`,
  role: 'channel',
  arm: 'main',
  width: 4,
  height: 4,
  channels: 4,
  data: Float32Array.from({ length: 64 }, (_, k) => rgba(Math.floor(k / 4))[k % 4]!),
});

function run(m: WorkloadManifest, views: DecodedTarget[], metrics: (i: never, o: MetricSet) => void): MetricSet {
  const out = new MetricSet();
  const inputs = {
    manifest: m,
    build: { arms: [{ name: 'main', facts: {}, nodeCounts: {}, passes: [] }], compileMs: 0 },
    targets: new Map(views.map((v) => [v.name, v])),
    adapter: 'synthetic',
    primary: 'main',
  };
  (metrics as (i: unknown, o: MetricSet) => void)(inputs, out);
  return out;
}

describe('node slots against the stock materials', () => {
  const slots = manifest({
    kind: 'material-slots',
    baseColor: [0.5, 0.5, 0.5],
    roughness: 0.5,
    metalness: 0,
    clearcoat: 1,
    clearcoatRoughness: 0.1,
    sheen: 1,
    sheenRoughness: 0.5,
    anisotropy: 0,
    environment: 0.3,
  });
  const flat = (v: number) => () => [v, v, v, 1];

  it('is the largest difference relative to max(1, |stock|), per region', () => {
    // Pixel 0 is shadowed (unshadowed stock 0.5 vs 0.2) and differs by 0.002 at 0.2: 0.002 / max(1, 0.2) = 0.002.
    // Pixel 5 is an HDR highlight changed by the lobes (4 vs 2): 4.004 against 4 is 0.004 / 4 = 0.001.
    const stock = view('stock', (i) => (i === 0 ? [0.2, 0.2, 0.2, 1] : i === 5 ? [4, 4, 4, 1] : [0.5, 0.5, 0.5, 1]));
    const hdr = view('hdr', (i) => (i === 0 ? [0.202, 0.2, 0.2, 1] : i === 5 ? [4.004, 4, 4, 1] : [0.5, 0.5, 0.5, 1]));
    const unshadowed = view('stock-unshadowed', (i) => (i === 0 ? [0.5, 0.5, 0.5, 1] : i === 5 ? [4, 4, 4, 1] : [0.5, 0.5, 0.5, 1]));
    const noLobes = view('stock-no-lobes', (i) => (i === 0 ? [0.2, 0.2, 0.2, 1] : i === 5 ? [2, 2, 2, 1] : [0.5, 0.5, 0.5, 1]));
    const out = run(slots, [hdr, stock, unshadowed, noLobes], materialSlotsMetrics);
    expect(out.metrics['slots.all.max-relative-difference']!.value).toBeCloseTo(0.002, 6);
    expect(out.metrics['slots.shadow.pixels']!.value).toBe(1);
    expect(out.metrics['slots.shadow.max-relative-difference']!.value).toBeCloseTo(0.002, 6);
    expect(out.metrics['slots.lobes.pixels']!.value).toBe(1);
    expect(out.metrics['slots.lobes.max-relative-difference']!.value).toBeCloseTo(0.001, 6);
  });

  it('says why when no pixel is shadowed instead of reporting 0', () => {
    const same = ['hdr', 'stock', 'stock-unshadowed', 'stock-no-lobes'].map((n) => view(n, flat(0.5)));
    const out = run(slots, same, materialSlotsMetrics);
    expect(out.metrics['slots.all.max-relative-difference']!.value).toBe(0);
    expect(out.metrics['slots.shadow.max-relative-difference']).toBeUndefined();
    expect(out.unavailable.map((u) => u.metric)).toEqual(['slots.shadow.max-relative-difference', 'slots.lobes.max-relative-difference']);
  });
});

describe('oxide and dirt as separate masks and bundles', () => {
  const layers = manifest({
    kind: 'material-layers',
    substrate: { color: [0.9, 0.6, 0.5], roughness: 0.3, metalness: 1 },
    oxide: { color: [0.2, 0.4, 0.3], roughness: 0.8, metalness: 0 },
    dirt: { color: [0.25, 0.2, 0.15], roughness: 0.95, metalness: 0 },
    coatingClearcoat: 1,
  });
  // Columns 0-1 substrate, 2-3 oxide; no dirt; coating on column 0.
  const oxide = (i: number) => (i % 4 >= 2 ? 1 : 0);
  const masks = view('masks', (i) => [oxide(i), 0, i % 4 === 0 ? 1 : 0, 1]);
  const colour = (shift: number) => view('base-colour', (i) => (oxide(i) ? [0.2 + shift, 0.4, 0.3, 1] : [0.9, 0.6, 0.5, 1]));
  const response = view('response', (i) => (oxide(i) ? [0, 0.8, 0, 1] : [1, 0.3, i % 4 === 0 ? 1 : 0, 1]));

  it('measures each layer against its own bundle away from the other layer, the coating against its mask', () => {
    // The 3x3 rule leaves columns 1 and 2 out (their neighbours hold the other layer): 4 substrate pixels, 4 oxide pixels.
    const out = run(layers, [response, colour(0.01), masks], materialLayersMetrics);
    expect(out.metrics['layers.metalness-interior-mixture-fraction']!.value).toBe(0);
    expect(out.metrics['layers.substrate.bundle-max-error']!.value).toBeCloseTo(0, 6);
    expect(out.metrics['layers.oxide.bundle-max-error']!.value).toBeCloseTo(0.01, 6);
    expect(out.metrics['layers.coating.clearcoat-max-error']!.value).toBe(0);
    expect(out.unavailable.map((u) => u.metric)).toEqual(['layers.dirt.bundle-max-error']);
  });

  it('counts a broad fractional metalness as a mixture', () => {
    const tarnished = view('response', () => [0.6, 0.5, 0, 1]);
    const out = run(layers, [tarnished, colour(0), masks], materialLayersMetrics);
    expect(out.metrics['layers.metalness-interior-mixture-fraction']!.value).toBe(1);
  });
});

describe('the frame record of the ledger body', () => {
  const ledger = manifest({
    kind: 'material-ledger',
    normalTexture: false,
    textureScaleMeters: 0.5,
    metersPerWorldUnit: 1,
    bodyRadius: 0.5,
  });

  it('compares covered pixels with pi r^2 (W/2)(H/2) and counts fragments per covered pixel', () => {
    // r = 0.5 on 4 x 4: pi x 0.25 x 2 x 2 = pi; 4 covered pixels, one of them rasterized twice.
    const hdr = view('hdr', (i) => [0.5, 0.5, 0.5, [5, 6, 9, 10].includes(i) ? 1 : 0]);
    const count = view('fragment-count', (i) => [i === 5 ? 2 : [6, 9, 10].includes(i) ? 1 : 0, 0, 0, 1]);
    const out = run(ledger, [hdr, count], materialLedgerMetrics);
    expect(out.metrics['materials.record.covered-fragments']!.value).toBe(4);
    expect(out.metrics['materials.record.covered-fragments-relative-error']!.value).toBeCloseTo((4 - Math.PI) / Math.PI, 12);
    expect(out.metrics['materials.record.overdraw']!.value).toBe(5 / 4);
    expect(out.metrics['materials.record.max-fragments-per-pixel']!.value).toBe(2);
  });
});

describe('the leased cause map', () => {
  it('states the field f(u, g) = base + step g + amplitude sin(2 pi frequency u)', () => {
    const p = { base: 0.2, step: 0.3, amplitude: 0.1, frequency: 2 };
    expect(causeField(p, 0, 0)).toBe(0.2);
    // sin(2 pi 2 / 8) = sin(pi / 2) = 1
    expect(causeField(p, 1 / 8, 1)).toBeCloseTo(0.6, 12);
  });
});
