import { describe, expect, it } from 'vitest';
import { memoized } from '../../mechanisms/shared/memo.js';

describe('memoized', () => {
  it('computes once per key object and keeps keys apart', () => {
    let calls = 0;
    const length = memoized((a: number[]) => {
      calls++;
      return a.length;
    });
    const a = [1, 2];
    const b = [1, 2, 3];
    expect([length(a), length(a), length(b), length(a)]).toEqual([2, 2, 3, 2]);
    expect(calls).toBe(2);
  });

  it('remembers a result that is undefined or falsy', () => {
    let calls = 0;
    const nothing = memoized((_: object) => {
      calls++;
      return undefined;
    });
    const key = {};
    nothing(key);
    nothing(key);
    expect(calls).toBe(1);
  });
});
