/**
 * How many sampling rounds the next page call renders. The stopping rule is only consulted at a
 * look, between blocks, so a block runs from one look to the next: the first look once every
 * group can have its minimum samples, later looks geometrically spaced (each block half the rounds
 * done so far, so a run that needs n rounds makes O(log n) calls and overshoots its stopping point
 * by at most half), never past the frame cap, and short enough to end near the time cap at the pace
 * measured so far. Without a pace (no warm-up, nothing sampled yet) one round measures it first.
 */
export interface BlockInput {
  roundsDone: number;
  /** Rounds until every active group has its minimum samples. */
  minRounds: number;
  /** Rounds until the active group with the largest cap reaches it. */
  maxRounds: number;
  /** Wall milliseconds per round so far (NaN when nothing has measured it yet). */
  msPerRound: number;
  /** Seconds left before the time cap. */
  secondsLeft: number;
}

/** Growth of the look schedule: each look at 1.5x the rounds of the previous one. */
const LOOK_GROWTH = 1.5;

export function nextBlockRounds(b: BlockInput): number {
  if (!Number.isFinite(b.msPerRound)) return 1;
  const left = Math.max(1, b.maxRounds - b.roundsDone);
  const toLook = b.roundsDone < b.minRounds ? b.minRounds - b.roundsDone : Math.ceil(b.roundsDone * (LOOK_GROWTH - 1));
  const inTime = b.msPerRound > 0 ? Math.floor((Math.max(0, b.secondsLeft) * 1000) / b.msPerRound) : Infinity;
  return Math.max(1, Math.min(left, toLook, inTime));
}
