/**
 * The seed's analytic spark (procedural-vfx-system, instanced spark contract and observed
 * limitations), evaluated on the CPU from an instance's attributes: what each audited slot must hold.
 */

export interface SparkSample {
  start: number[];
  velocity: number[];
  acceleration: number[];
  age: number;
}

/**
 * start + v0 (1 - e^(-k age)) / k * age + a age^2: the integrated decayed velocity multiplied by
 * elapsed time again and a * t^2 rather than a * t^2 / 2, both as the seed states them.
 */
export function sparkPositionAt(s: SparkSample, decay: number): number[] {
  const integrated = (1 - Math.exp(-decay * s.age)) / decay;
  return [0, 1, 2].map((c) => s.start[c]! + s.velocity[c]! * integrated * s.age + s.acceleration[c]! * s.age * s.age);
}

/** max((lifetime - age) * maxScale / lifetime, 0): linear to zero over the lifetime. */
export const sparkScaleAt = (age: number, lifetime: number, maxScale: number) => Math.max(((lifetime - age) * maxScale) / lifetime, 0);

/** mix(core * multiplier, end, clamp(age / lifetime, 0, 1)) per channel. */
export function sparkColourAt(age: number, lifetime: number, core: number[], multiplier: number, end: readonly number[]): number[] {
  const u = Math.min(Math.max(age / lifetime, 0), 1);
  return [0, 1, 2].map((c) => core[c]! * multiplier * (1 - u) + end[c]! * u);
}
