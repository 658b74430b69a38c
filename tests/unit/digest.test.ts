import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { Sha256 } from '../../schemas/labelled.js';
import { canonicalJson, digestOf, sha256 } from '../../server/bundle/digest.js';

/** The same JSON value with every object's keys inserted in reverse order. */
function reverseKeys(v: unknown): unknown {
  if (Array.isArray(v)) return v.map(reverseKeys);
  if (v && typeof v === 'object')
    return Object.fromEntries(
      Object.entries(v)
        .reverse()
        .map(([k, x]) => [k, reverseKeys(x)]),
    );
  return v;
}

describe('canonicalJson', () => {
  it('sorts keys at every depth and keeps array order', () => {
    const v = { b: 1, a: { d: [{ z: 1, y: 2 }, 3, [{ q: 0, p: 1 }]], c: 2 } };
    expect(canonicalJson(v)).toBe('{"a":{"c":2,"d":[{"y":2,"z":1},3,[{"p":1,"q":0}]]},"b":1}');
    expect(canonicalJson([3, 1, 2])).toBe('[3,1,2]');
  });

  it('writes scalars as JSON does and drops undefined members', () => {
    expect(canonicalJson('x')).toBe('"x"');
    expect(canonicalJson(null)).toBe('null');
    expect(canonicalJson({ b: undefined, a: 1 })).toBe('{"a":1}');
  });

  it('is key-order independent and idempotent through a parse (property)', () => {
    fc.assert(
      fc.property(fc.jsonValue(), (v) => {
        const s = canonicalJson(v);
        return canonicalJson(reverseKeys(v)) === s && canonicalJson(JSON.parse(s)) === s;
      }),
    );
  });
});

describe('sha256 and digestOf', () => {
  it('matches the FIPS 180-2 test vectors', () => {
    expect(sha256('abc')).toBe('sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad');
    expect(sha256(new TextEncoder().encode('abc'))).toBe('sha256:ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad');
    expect(sha256('')).toBe('sha256:e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855');
  });

  it('is sha256: + 64 lower-case hex digits, the bundle Sha256 format', () => {
    const d = digestOf({ a: 1 });
    expect(d).toMatch(/^sha256:[0-9a-f]{64}$/);
    expect(Sha256.safeParse(d).success).toBe(true);
  });

  it('digests the canonical form, so key order does not matter but array order does', () => {
    expect(digestOf({ a: 1, b: [1, 2] })).toBe(sha256('{"a":1,"b":[1,2]}'));
    expect(digestOf({ b: [1, 2], a: 1 })).toBe(digestOf({ a: 1, b: [1, 2] }));
    expect(digestOf({ a: 1, b: [2, 1] })).not.toBe(digestOf({ a: 1, b: [1, 2] }));
    expect(digestOf({})).toBe(sha256('{}'));
  });
});

describe('canonicalJson with integer-like keys', () => {
  it('sorts them as strings, like JCS', () => {
    // Object.fromEntries would put '2' and '10' first in numeric order; code-unit order is '10' < '2' < 'b'.
    expect(canonicalJson({ b: 1, '10': 2, '2': 3 })).toBe('{"10":2,"2":3,"b":1}');
  });
});
