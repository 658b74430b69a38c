import { describe, expect, it } from 'vitest';
import { MIN_BLOCK_MS, nextBlockRounds } from '../../server/run/block-plan.js';

// A round as long as the shortest block: the floor is one round, and the look schedule decides.
const base = { roundsDone: 0, minRounds: 4, maxRounds: 100, msPerRound: MIN_BLOCK_MS, secondsLeft: 60 };

describe('rounds per sampling block (one block from look to look)', () => {
  it('first block reaches the minimum samples in one call', () => {
    expect(nextBlockRounds(base)).toBe(4);
  });

  it('measures the pace with one round when nothing has yet', () => {
    expect(nextBlockRounds({ ...base, msPerRound: NaN })).toBe(1);
  });

  it('later looks are 1.5x apart: half the rounds done so far, rounded up', () => {
    expect(nextBlockRounds({ ...base, roundsDone: 4 })).toBe(2);
    expect(nextBlockRounds({ ...base, roundsDone: 6 })).toBe(3);
    expect(nextBlockRounds({ ...base, roundsDone: 9 })).toBe(5);
  });

  it('never passes the frame cap', () => {
    expect(nextBlockRounds({ ...base, roundsDone: 90, maxRounds: 95 })).toBe(5);
    expect(nextBlockRounds({ ...base, minRounds: 50, maxRounds: 10 })).toBe(10);
  });

  it('fits the time left at the pace so far, yet renders at least one round', () => {
    // 2 s left at 250 ms a round: 8 rounds, fewer than the 20 the look schedule asks for.
    expect(nextBlockRounds({ ...base, roundsDone: 40, msPerRound: 250, secondsLeft: 2 })).toBe(8);
    expect(nextBlockRounds({ ...base, roundsDone: 40, msPerRound: 250, secondsLeft: -1 })).toBe(1);
    expect(nextBlockRounds({ ...base, roundsDone: 40, msPerRound: 0, secondsLeft: 1 })).toBe(20);
  });

  it('draws no block shorter than MIN_BLOCK_MS at the pace so far, within the frame cap and the time left', () => {
    const fast = { ...base, msPerRound: MIN_BLOCK_MS / 10 };
    // The schedule asks for 4 rounds, then 2: each would end before a look's round trip.
    expect(nextBlockRounds(fast)).toBe(10);
    expect(nextBlockRounds({ ...fast, roundsDone: 4 })).toBe(10);
    // Past the floor the schedule decides again: half of 40 rounds done.
    expect(nextBlockRounds({ ...fast, roundsDone: 40 })).toBe(20);
    expect(nextBlockRounds({ ...fast, roundsDone: 4, maxRounds: 7 })).toBe(3);
    // 50 ms left at 10 ms a round: 5 rounds, below the floor.
    expect(nextBlockRounds({ ...fast, roundsDone: 4, secondsLeft: 0.05 })).toBe(5);
  });
});
