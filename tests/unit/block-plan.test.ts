import { describe, expect, it } from 'vitest';
import { nextBlockRounds } from '../../server/run/block-plan.js';

const base = { roundsDone: 0, minRounds: 4, maxRounds: 100, msPerRound: 10, secondsLeft: 60 };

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
});
