import { describe, expect, it } from 'vitest';
import { DensePool, entityRandom, runSchedule, sparkAttributes } from '../../mechanisms/spark-pool/effect-pool.js';
import { sparkColourAt, sparkPositionAt, sparkScaleAt } from '../../mechanisms/spark-pool/spark-formulas.js';
import { mulberry32 } from '../../server/stats/statistics.js';

const spawn = { particles: 'sparks', lifetimeSeconds: 1.3, spawnSpeedXZ: 2, debrisLifetimeSeconds: [2, 4] } as const;
const attrs = (e: number) => sparkAttributes(entityRandom(7, e), e, spawn);

/** Every live slot holds its own entity's attributes and the map points back at it. */
function invariantBroken(p: DensePool): number {
  let bad = 0;
  for (let s = 0; s < p.count; s++) {
    const e = p.slotEntity[s]!;
    if (
      p.entitySlot.get(e) !== s ||
      p.slices.spawnTimeSeconds[s] !== e ||
      p.slices.startPosition[s * 3] !== Math.fround(attrs(e).startPosition[0])
    )
      bad++;
  }
  return bad;
}

describe('seeded generator', () => {
  it('is deterministic per seed, in [0, 1), and differs between seeds and entities', () => {
    const a = mulberry32(42);
    const b = mulberry32(42);
    const xs = Array.from({ length: 100 }, () => a());
    expect(Array.from({ length: 100 }, () => b())).toEqual(xs);
    expect(xs.every((x) => x >= 0 && x < 1)).toBe(true);
    expect(mulberry32(43)()).not.toBe(xs[0]);
    expect(entityRandom(1, 0)()).not.toBe(entityRandom(1, 1)());
  });
});

describe('dense pool', () => {
  it('swaps the last slot into a removed one: attributes, and both map directions', () => {
    const p = new DensePool(8, 'dense');
    for (let e = 0; e < 5; e++) p.spawn(e, attrs(e));
    p.remove(1);
    p.remove(4);
    p.remove(0);
    expect(p.count).toBe(2);
    expect(invariantBroken(p)).toBe(0);
    expect([...p.slotEntity.slice(0, 2)].sort()).toEqual([2, 3]);
  });
  it("the 'count-only' mistake leaves a removed entity in a live slot", () => {
    const p = new DensePool(8, 'count-only');
    for (let e = 0; e < 5; e++) p.spawn(e, attrs(e));
    p.remove(1);
    expect(p.count).toBe(4);
    expect(p.slotEntity[1]).toBe(1);
    expect(p.entitySlot.has(1)).toBe(false);
  });
  it('drops and counts spawns past capacity, never writing past it', () => {
    const p = new DensePool(3, 'dense');
    const accepted = [0, 1, 2, 3, 4].map((e) => p.spawn(e, attrs(e)));
    expect(accepted).toEqual([true, true, true, false, false]);
    expect([p.count, p.maxOccupancy, p.dropped]).toEqual([3, 3, 2]);
    expect(() => p.remove(9)).toThrow(/not live/);
  });
  it('a schedule removes expired entities before each burst and replays identically', () => {
    const s = { bursts: 10, burstSize: 20, burstIntervalSeconds: 0.5, ...spawn };
    const run = () => runSchedule(s, new DensePool(64, 'dense'), (e) => entityRandom(3, e));
    const a = run();
    const b = run();
    expect(a.count).toBe(b.count);
    expect(a.slotEntity).toEqual(b.slotEntity);
    expect(a.count).toBeLessThan(200);
    expect(a.maxOccupancy).toBeLessThanOrEqual(64);
  });
});

describe('seed spark formulas', () => {
  it('position: start + v0 (1 - e^(-k t)) / k * t + a t^2, by hand at t = 0.5, k = 16', () => {
    const p = sparkPositionAt({ start: [1, 2, 3], velocity: [2, 0, -2], acceleration: [0, -2, 0], age: 0.5 }, 16);
    const integrated = (1 - Math.exp(-8)) / 16;
    expect(p[0]).toBeCloseTo(1 + 2 * integrated * 0.5, 12);
    expect(p[1]).toBeCloseTo(2 - 2 * 0.25, 12);
    expect(p[2]).toBeCloseTo(3 - 2 * integrated * 0.5, 12);
    expect(sparkPositionAt({ start: [0, 0, 0], velocity: [1, 1, 1], acceleration: [1, 1, 1], age: 0 }, 16)).toEqual([0, 0, 0]);
  });
  it('scale falls linearly from 0.4 to 0 over 1.3 s and stays 0 after', () => {
    expect(sparkScaleAt(0, 1.3, 0.4)).toBeCloseTo(0.4, 12);
    expect(sparkScaleAt(0.65, 1.3, 0.4)).toBeCloseTo(0.2, 12);
    expect(sparkScaleAt(1.3, 1.3, 0.4)).toBe(0);
    expect(sparkScaleAt(2, 1.3, 0.4)).toBe(0);
  });
  it('colour goes from core * 80 to the end colour over normalized age, clamped', () => {
    expect(sparkColourAt(0, 1.3, [1, 0.5, 0], 80, [0.3, 0, 0])).toEqual([80, 40, 0]);
    expect(sparkColourAt(0.65, 1.3, [1, 0.5, 0], 80, [0.3, 0, 0])[0]).toBeCloseTo(40.15, 12);
    expect(sparkColourAt(5, 1.3, [1, 0.5, 0], 80, [0.3, 0, 0])).toEqual([0.3, 0, 0]);
  });
});
