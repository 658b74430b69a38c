/**
 * The preallocated spark/debris pool of the procedural-vfx seed, without three: a seeded generator,
 * per-entity spawn attributes, a fixed-capacity dense pool with an entity-to-index map, and the
 * burst/removal schedule. The page drives its instanced mesh from it; the server replays it to
 * know which entity every live slot must hold.
 */
import { mulberry32 } from '../../server/stats/statistics.js';

/** Per-instance spawn state: start position, velocity, acceleration (m, m/s, m/s^2), spawn time and lifetime (s). */
export interface SparkAttributes {
  start: [number, number, number];
  velocity: [number, number, number];
  acceleration: [number, number, number];
  spawnTime: number;
  lifetime: number;
}

/** The audit view writes start x plus this, so it stays positive through a colour output clamped at 0. */
export const AUDIT_START_OFFSET = 8;

/** Float components per entity in the attribute slices, in this order. */
export const ATTRIBUTE_SLICES = { start: 3, velocity: 3, acceleration: 3, spawnTime: 1, lifetime: 1 } as const;

/** An entity's attributes from the pool seed alone, so any slot can be checked without replaying the RNG order. */
export function sparkAttributes(random: () => number, spawnTime: number): SparkAttributes {
  const r = () => random() * 2 - 1;
  return {
    start: [r() * 0.2, r() * 0.1, r() * 0.2],
    velocity: [r() * 1.5, 1.5 + random() * 2.5, r() * 1.5],
    acceleration: [0, -1.2 - random() * 0.6, 0],
    spawnTime,
    lifetime: 0.6 + random() * 1.4,
  };
}

/** The entity's own generator: the pool seed mixed with the entity id (golden-ratio increment). */
export const entityRandom = (seed: number, entity: number) => mulberry32((seed + Math.imul(entity + 1, 0x9e3779b9)) >>> 0);

export type SwapPolicy = 'dense' | 'count-only';

/**
 * A fixed-capacity pool: live entities occupy slots 0..count-1. Removing one moves the last live
 * slot into the hole ('dense': matrix and every attribute slice and both map directions), or, the
 * known mistake, only decrements the count ('count-only').
 */
export class DensePool {
  count = 0;
  maxOccupancy = 0;
  dropped = 0;
  readonly slotEntity: Int32Array;
  readonly entitySlot = new Map<number, number>();
  /** Attribute slices, one Float32Array per slice name, capacity * width long. */
  readonly slices: { [K in keyof typeof ATTRIBUTE_SLICES]: Float32Array };

  constructor(
    readonly capacity: number,
    readonly swap: SwapPolicy,
  ) {
    this.slotEntity = new Int32Array(capacity).fill(-1);
    this.slices = Object.fromEntries(
      Object.entries(ATTRIBUTE_SLICES).map(([k, w]) => [k, new Float32Array(capacity * w)]),
    ) as DensePool['slices'];
  }

  /** Place an entity in the next free slot; false (and counted as dropped) when the pool is full. */
  spawn(entity: number, a: SparkAttributes): boolean {
    if (this.count >= this.capacity) {
      this.dropped++;
      return false;
    }
    const slot = this.count++;
    this.write(slot, a);
    this.slotEntity[slot] = entity;
    this.entitySlot.set(entity, slot);
    this.maxOccupancy = Math.max(this.maxOccupancy, this.count);
    return true;
  }

  remove(entity: number): void {
    const slot = this.entitySlot.get(entity);
    if (slot === undefined) throw new RangeError(`entity ${entity} is not live`);
    const last = this.count - 1;
    this.count--;
    this.entitySlot.delete(entity);
    if (this.swap === 'count-only' || slot === last) {
      if (slot === last) this.slotEntity[last] = -1;
      return;
    }
    for (const [k, w] of Object.entries(ATTRIBUTE_SLICES) as [keyof typeof ATTRIBUTE_SLICES, number][])
      this.slices[k].copyWithin(slot * w, last * w, last * w + w);
    const moved = this.slotEntity[last]!;
    this.slotEntity[slot] = moved;
    this.slotEntity[last] = -1;
    this.entitySlot.set(moved, slot);
  }

  private write(slot: number, a: SparkAttributes): void {
    this.slices.start.set(a.start, slot * 3);
    this.slices.velocity.set(a.velocity, slot * 3);
    this.slices.acceleration.set(a.acceleration, slot * 3);
    this.slices.spawnTime[slot] = a.spawnTime;
    this.slices.lifetime[slot] = a.lifetime;
  }
}

export interface PoolSchedule {
  bursts: number;
  burstSize: number;
  burstIntervalSeconds: number;
}

/**
 * Bursts at t = b * interval; before each burst, every live entity whose lifetime has ended is
 * removed (in entity order). `random(entity)` gives each entity its generator.
 */
export function runSchedule(
  s: PoolSchedule,
  pool: DensePool,
  random: (entity: number) => () => number,
  afterBurst: (burst: number) => void = () => undefined,
): DensePool {
  const ends = new Map<number, number>();
  let next = 0;
  for (let b = 0; b < s.bursts; b++) {
    const t = b * s.burstIntervalSeconds;
    for (const [entity, end] of [...ends].sort((x, y) => x[0] - y[0])) {
      if (end > t) continue;
      pool.remove(entity);
      ends.delete(entity);
    }
    for (let i = 0; i < s.burstSize; i++) {
      const entity = next++;
      const a = sparkAttributes(random(entity), t);
      if (pool.spawn(entity, a)) ends.set(entity, t + a.lifetime);
    }
    afterBurst(b);
  }
  return pool;
}
