/**
 * The preallocated spark/debris pool of the procedural-vfx seed, without three: a seeded generator,
 * per-entity spawn attributes, a fixed-capacity dense pool with an entity-to-index map, and the
 * burst/removal schedule. The page drives its instanced mesh from it; the server replays it to
 * know which entity every live slot must hold.
 */
import { mulberry32 } from '../../server/stats/statistics.js';

/**
 * Per-instance state: the seed's spark attributes (startPosition, startVelocity, acceleration in
 * m, m/s, m/s^2; spawnTimeSeconds) and the seed's debris material data (isOrange 0/1,
 * removalTimeSeconds).
 */
export interface SparkAttributes {
  startPosition: [number, number, number];
  startVelocity: [number, number, number];
  acceleration: [number, number, number];
  spawnTimeSeconds: number;
  isOrange: number;
  removalTimeSeconds: number;
}

/** The audit views write signed values plus this, so they stay positive through a colour output clamped at 0. */
export const AUDIT_START_OFFSET = 8;

/** Float components per entity in the attribute slices, in this order; the dense swap copies every one. */
export const ATTRIBUTE_SLICES = {
  startPosition: 3,
  startVelocity: 3,
  acceleration: 3,
  spawnTimeSeconds: 1,
  isOrange: 1,
  removalTimeSeconds: 1,
} as const;
export type SliceName = keyof typeof ATTRIBUTE_SLICES;

/** The slices each kind of particle binds to its instanced mesh: sparks the seed's four, debris also its material data. */
export const BOUND_SLICES: Record<'sparks' | 'debris', SliceName[]> = {
  sparks: ['startPosition', 'startVelocity', 'acceleration', 'spawnTimeSeconds'],
  debris: ['startPosition', 'startVelocity', 'acceleration', 'spawnTimeSeconds', 'isOrange', 'removalTimeSeconds'],
};

/** What the spawn draws from the graph: particle kind, spark lifetime, the X/Z spawn speed bound and debris lifetimes. */
export interface SpawnParams {
  particles: 'sparks' | 'debris';
  lifetimeSeconds: number;
  spawnSpeedXZ: number;
  debrisLifetimeSeconds: readonly [number, number];
}

/**
 * An entity's attributes from its own generator alone, so any slot can be checked without
 * replaying the RNG order. Sparks: a fixed lifetime and the seed's random X/Z velocity in
 * [-s, s] on top of an upward burst; debris: a random lifetime in the graph's range.
 */
export function sparkAttributes(random: () => number, spawnTime: number, p: SpawnParams): SparkAttributes {
  const r = () => random() * 2 - 1;
  const startPosition: [number, number, number] = [r() * 0.1, 1.5 + r() * 0.05, r() * 0.1];
  const startVelocity: [number, number, number] = [r() * p.spawnSpeedXZ, 4 + random() * 4, r() * p.spawnSpeedXZ];
  const acceleration: [number, number, number] = [0, -1.5 - random() * 0.5, 0];
  const [lo, hi] = p.debrisLifetimeSeconds;
  const life = p.particles === 'debris' ? lo + random() * (hi - lo) : p.lifetimeSeconds;
  const isOrange = random() < 0.5 ? 1 : 0;
  return {
    startPosition,
    startVelocity,
    acceleration,
    spawnTimeSeconds: spawnTime,
    isOrange,
    removalTimeSeconds: spawnTime + life,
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
  readonly slices: { [K in SliceName]: Float32Array };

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
    for (const [k, w] of Object.entries(ATTRIBUTE_SLICES) as [SliceName, number][])
      this.slices[k].copyWithin(slot * w, last * w, last * w + w);
    const moved = this.slotEntity[last]!;
    this.slotEntity[slot] = moved;
    this.slotEntity[last] = -1;
    this.entitySlot.set(moved, slot);
  }

  private write(slot: number, a: SparkAttributes): void {
    for (const [k, w] of Object.entries(ATTRIBUTE_SLICES) as [SliceName, number][]) {
      const v = a[k];
      if (typeof v === 'number') this.slices[k][slot * w] = v;
      else this.slices[k].set(v, slot * w);
    }
  }
}

export interface PoolSchedule extends SpawnParams {
  bursts: number;
  burstSize: number;
  burstIntervalSeconds: number;
}

/** The time the final frame is drawn at: half an interval after the last burst. */
export const finalTimeOf = (s: Pick<PoolSchedule, 'bursts' | 'burstIntervalSeconds'>) =>
  (s.bursts - 1) * s.burstIntervalSeconds + s.burstIntervalSeconds / 2;

/**
 * Bursts at t = b * interval; before each burst, every live entity whose removal time has come is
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
      const a = sparkAttributes(random(entity), t, s);
      if (pool.spawn(entity, a)) ends.set(entity, a.removalTimeSeconds);
    }
    afterBurst(b);
  }
  return pool;
}
