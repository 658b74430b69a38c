import type { PairLaw, PhysicsProperty, PhysicsRecord } from './params.js';

/**
 * The physics side of the material boundary, pure: the canonical pair key, the one admissible pair
 * law it selects, and the impact it resolves. Shared by the page's contact solve and the metrics'
 * Derived reference over the Authored registry.
 */

/** A physics record as a collider carries it; the declaration fields may be missing (a known mistake). */
export interface BoundRecord {
  id: string;
  version?: number;
  model?: string;
  units?: string;
  validImpactSpeedMps?: readonly [number, number];
  uncertainty?: number;
  provenance?: string;
  combineRule?: PhysicsRecord['combineRule'];
  properties: Partial<Record<PhysicsProperty, number>>;
  omitted?: readonly PhysicsProperty[];
}

/** What every record declares beside its properties (seed: model, SI units, validity, uncertainty, provenance, version, combine rule). */
export const DECLARATION_FIELDS = ['model', 'units', 'validImpactSpeedMps', 'uncertainty', 'provenance', 'version', 'combineRule'] as const;

/** Fields of `r` among DECLARATION_FIELDS that are present. */
export const declaredFields = (r: BoundRecord): number => DECLARATION_FIELDS.filter((f) => r[f] !== undefined).length;

export function combine(rule: PhysicsRecord['combineRule'], a: number, b: number): number {
  switch (rule) {
    case 'min':
      return Math.min(a, b);
    case 'max':
      return Math.max(a, b);
    case 'average':
      return (a + b) / 2;
    case 'multiply':
      return a * b;
  }
}

/** A material and its state revision, latched together. */
const stateOf = (r: { id: string; version?: number }) => `${r.id}@${r.version ?? 0}`;

/**
 * The pair key: `canonical` sorts the two id@version states, so (a, b) and (b, a) are one key;
 * `contact-order` keeps the order the contact reported them in (the known mistake).
 */
export function pairKey(a: BoundRecord, b: BoundRecord, mode: 'canonical' | 'contact-order'): string {
  const [x, y] = [stateOf(a), stateOf(b)];
  return mode === 'canonical' && y < x ? `${y}|${x}` : `${x}|${y}`;
}

/**
 * The restitution of one admissible law for the pair: its explicit pair law when the table has one
 * under the key, else both records' restitution combined by the first record's rule (in key order);
 * undefined when neither exists (no constant is invented). The table is keyed as the laws are written,
 * canonicalised only in `canonical` mode.
 */
export function pairRestitution(
  a: BoundRecord,
  b: BoundRecord,
  laws: readonly PairLaw[],
  registry: readonly PhysicsRecord[],
  mode: 'canonical' | 'contact-order',
): number | undefined {
  const rec = (id: string): BoundRecord => registry.find((r) => r.id === id) ?? { id, properties: {} };
  const table = new Map(laws.map((l) => [pairKey(rec(l.a), rec(l.b), mode), l.restitution]));
  const explicit = table.get(pairKey(a, b, mode));
  if (explicit !== undefined) return explicit;
  const [first, second] = pairKey(a, b, mode) === `${stateOf(a)}|${stateOf(b)}` ? [a, b] : [b, a];
  const [ea, eb] = [first.properties.restitution, second.properties.restitution];
  if (ea === undefined || eb === undefined || !first.combineRule) return undefined;
  return combine(first.combineRule, ea, eb);
}

/** Contact duration over which a stacked damping law acts (the known mistake only), s. */
export const CONTACT_TIME_S = 1e-3;

/**
 * A normal impact at speed v of a probe of mass m under restitution e (Newton's law of restitution):
 * rebound e v, dissipated work W = m v^2 (1 - e^2) / 2. `stackedDampingNsPerM` is the known mistake of
 * applying a Kelvin-Voigt damping law on top (the velocity decays by exp(-c t / m) over the contact).
 */
export function resolveImpact(e: number, v: number, m: number, stackedDampingNsPerM = 0): { reboundMps: number; dissipatedJ: number } {
  const reboundMps = e * v * Math.exp((-stackedDampingNsPerM * CONTACT_TIME_S) / m);
  return { reboundMps, dissipatedJ: (m * (v * v - reboundMps * reboundMps)) / 2 };
}
