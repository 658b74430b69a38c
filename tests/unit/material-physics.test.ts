import { describe, expect, it } from 'vitest';
import {
  type BoundRecord,
  combine,
  declaredFields,
  pairKey,
  pairRestitution,
  resolveImpact,
} from '../../mechanisms/material-physics/pair-law.js';
import type { PhysicsRecord } from '../../mechanisms/material-physics/params.js';

const record = (id: string, version: number, restitution?: number): PhysicsRecord => ({
  id,
  version,
  model: 'rigid',
  units: 'SI',
  validImpactSpeedMps: [0, 5],
  uncertainty: 0.1,
  provenance: 'test',
  combineRule: 'min',
  properties: restitution === undefined ? {} : { restitution },
  omitted: restitution === undefined ? ['restitution'] : [],
});
const sand = record('pm-sand', 3, 0.2);
const rock = record('pm-rock', 1, 0.45);
const glass = record('pm-glass', 1);
const registry = [sand, rock, glass];
const laws = [{ a: 'pm-sand', b: 'pm-rock', law: 'restitution' as const, restitution: 0.35 }];

describe('material-physics pair law', () => {
  it('keys a pair by its sorted id@version states in canonical mode, in contact order otherwise', () => {
    expect(pairKey(sand, rock, 'canonical')).toBe('pm-rock@1|pm-sand@3');
    expect(pairKey(rock, sand, 'canonical')).toBe('pm-rock@1|pm-sand@3');
    expect(pairKey(sand, rock, 'contact-order')).toBe('pm-sand@3|pm-rock@1');
    expect(pairKey({ ...sand, version: 4 }, rock, 'canonical')).toBe('pm-rock@1|pm-sand@4');
  });

  it('selects the explicit law in either order, else the combine rule, else nothing', () => {
    expect(pairRestitution(sand, rock, laws, registry, 'canonical')).toBe(0.35);
    expect(pairRestitution(rock, sand, laws, registry, 'canonical')).toBe(0.35);
    // Contact order finds the law only in the order it was written; the other order falls back to min(0.45, 0.2).
    expect(pairRestitution(sand, rock, laws, registry, 'contact-order')).toBe(0.35);
    expect(pairRestitution(rock, sand, laws, registry, 'contact-order')).toBe(0.2);
    expect(pairRestitution(rock, rock, laws, registry, 'canonical')).toBe(0.45);
    // A record that omits restitution and has no pair law leaves the contact unresolved: no invented constant.
    expect(pairRestitution(glass, rock, laws, registry, 'canonical')).toBeUndefined();
  });

  it('combines by the named rule', () => {
    expect([combine('min', 0.2, 0.5), combine('max', 0.2, 0.5), combine('average', 0.2, 0.5), combine('multiply', 0.2, 0.5)]).toEqual([
      0.2, 0.5, 0.35, 0.1,
    ]);
  });

  it("resolves Newton's restitution: rebound e v, dissipated work m v^2 (1 - e^2) / 2", () => {
    // m = 0.5 kg, v = 2 m/s, e = 0.35: rebound 0.7 m/s, W = 0.25 * 4 * (1 - 0.1225) = 0.8775 J.
    const r = resolveImpact(0.35, 2, 0.5);
    expect(r.reboundMps).toBeCloseTo(0.7, 15);
    expect(r.dissipatedJ).toBeCloseTo(0.8775, 15);
    expect(resolveImpact(1, 2, 0.5).dissipatedJ).toBe(0);
    expect(resolveImpact(0, 2, 0.5).dissipatedJ).toBe(1);
    // Stacked damping (the mistake) lowers the rebound below e v: exp(-2000 * 1e-3 / 0.5) = exp(-4).
    expect(resolveImpact(0.35, 2, 0.5, 2000).reboundMps).toBeCloseTo(0.7 * Math.exp(-4), 15);
  });

  it('counts the declarations a bound record carries', () => {
    expect(declaredFields(sand)).toBe(7);
    const bare: BoundRecord = { id: 'pm-sand', properties: { restitution: 0.2 } };
    expect(declaredFields(bare)).toBe(0);
  });
});
