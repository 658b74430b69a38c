import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { armsReadByName } from '../../server/metrics/generic-metrics.js';
import { planArms } from '../../server/run/arm-plan.js';
import { referenceKey } from '../../server/run/reference-cache.js';

const raw = (file: string) => JSON.parse(readFileSync(`workloads/${file}.json`, 'utf8')) as Record<string, unknown> & { gates: object[] };
const readViews = (m: WorkloadManifest) => Object.fromEntries(planArms(m).arms.map((a) => [a.name, a.readViews]));

describe('views a sweep reads back', () => {
  it("reads every sweep arm on the sweep's error view alone, and every view of the other arms", () => {
    const views = readViews(WorkloadManifest.parse(raw('ao/gtao-sweep-reconstruction')));
    expect(views).toMatchObject({ main: undefined, 'sweep-no-ao': ['visibility'], v01: ['visibility'], reference: ['visibility'] });
    const aurora = readViews(WorkloadManifest.parse(raw('vfx/aurora-steps-sweep')));
    expect(aurora.main).toBeUndefined();
    expect(aurora['x-inside-slab']).toBeUndefined();
    for (const arm of ['sweep-steps-20', 'v01', 'v04', 'reference']) expect(aurora[arm], arm).toEqual(['hdr']);
  });

  it('keeps every view of an arm a gate or configuration check names', () => {
    const m = raw('vfx/aurora-steps-sweep');
    const gate = (metric: string) => ({
      id: metric.replace(/\./g, '-'),
      claim: 'visualCorrectness',
      metric,
      comparison: '<=',
      threshold: { value: 1, unit: 'linear', label: 'Gated', source: 'a test gate' },
      tolerance: 0,
    });
    const named = WorkloadManifest.parse({
      ...m,
      gates: [...m.gates, gate('view.v02.hit-mask.r.mean'), gate('compare.v03.hdr.reference.rmse')],
    });
    expect([...armsReadByName(named)].sort()).toEqual(['reference', 'v02', 'v03']);
    const views = readViews(named);
    expect([views.v01, views.v02, views.v03, views.v04, views.reference]).toEqual([['hdr'], undefined, undefined, ['hdr'], undefined]);
  });

  it('names no arm for mechanism metrics, and the arm a legibility metric reads', () => {
    expect(armsReadByName(WorkloadManifest.parse(raw('vfx/aurora-steps-sweep')))).toEqual(new Set());
    expect(armsReadByName(WorkloadManifest.parse(raw('vfx/lens-flare-bloom')))).toEqual(new Set(['main']));
  });

  it('keys a cached reference by the views it read back', () => {
    const reference = planArms(WorkloadManifest.parse(raw('vfx/aurora-steps-sweep'))).arms.find((a) => a.name === 'reference')!;
    const info = {
      adapter: { vendor: 'google', architecture: 'swiftshader', device: '', description: '', isFallbackAdapter: false },
      threeRevision: '185',
    };
    const { readViews: _read, ...every } = reference;
    expect(referenceKey(reference, info, 'sha256:src')).toBe(referenceKey({ ...reference }, info, 'sha256:src'));
    expect(referenceKey(reference, info, 'sha256:src')).not.toBe(referenceKey(every, info, 'sha256:src'));
    expect(referenceKey(reference, info, 'sha256:src')).not.toBe(
      referenceKey({ ...reference, readViews: ['hit-mask'] }, info, 'sha256:src'),
    );
  });
});
