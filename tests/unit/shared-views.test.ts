import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { WorkloadManifest } from '../../schemas/manifest.js';
import { planArms } from '../../server/run/arm-plan.js';

const wall = JSON.parse(readFileSync('workloads/ao/gtao-wall-receiver.json', 'utf8')) as Record<string, unknown>;
const plan = (extremes: unknown[], graph: Record<string, unknown> = {}) =>
  planArms(WorkloadManifest.parse({ ...wall, graph: { ...(wall.graph as object), ...graph }, extremes }));
const extreme = (p: ReturnType<typeof plan>, id: string) => p.arms.find((a) => a.name === `x-${id}`)!;

describe('views an extreme takes from the primary arm', () => {
  it("is GTAO's geometry view when only AO parameters change, at the primary's size and features", () => {
    const p = plan([
      { id: 'one-sample', params: { samples: 1 } },
      { id: 'thick', params: { thickness: 10, radius: 10 } },
    ]);
    expect(extreme(p, 'one-sample').viewsFrom).toEqual({ arm: 'ao', views: ['geometry'] });
    expect(extreme(p, 'thick').viewsFrom).toEqual({ arm: 'ao', views: ['geometry'] });
  });

  it('is nothing when the scene, camera, clip planes, size or features change', () => {
    const p = plan([
      { id: 'grazing', params: { camera: 'grazing' } },
      { id: 'near-far', params: { near: 0.001, far: 100000 } },
      { id: 'portrait', params: {}, resolution: 'transpose' },
      { id: 'tiny', params: {}, resolution: { width: 7, height: 5 } },
      { id: 'depth-normals', params: { 'features.normal-mrt': false } },
      { id: 'rebased', params: { originOffset: 100 } },
    ]);
    for (const id of ['grazing', 'near-far', 'portrait', 'tiny', 'depth-normals', 'rebased'])
      expect(extreme(p, id).viewsFrom, id).toBeUndefined();
  });

  it('is nothing when the scene moves from frame to frame, even for an AO parameter', () => {
    const p = plan([{ id: 'one-sample', params: { samples: 1 } }], { boxSpeed: 2 });
    expect(extreme(p, 'one-sample').viewsFrom).toBeUndefined();
  });
});
