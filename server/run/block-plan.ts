/**
 * How many sampling rounds the next page call renders. The stopping rule is only consulted at a
 * look, between blocks, so a block runs from one look to the next: the first look once every
 * group can have its minimum samples, later looks geometrically spaced (each block half the rounds
 * done so far, so a run that needs n rounds makes O(log n) calls and overshoots its stopping point
 * by at most half), never past the frame cap, and short enough to end near the time cap at the pace
 * measured so far. Without a pace (no warm-up, nothing sampled yet) one round measures it first.
 *
 * Blocks are drawn one ahead: the GPU stays busy across a look only while the block in flight
 * outlasts the look's round trip (the last block returned to the driver, the stopping rule, the
 * next block sent). On a loaded 2-core machine a page call costs 14-39 ms beyond its frames (the
 * bench's one-round-per-call method, load 7), as long as a round of four 10 ms frames, so no
 * block is shorter than MIN_BLOCK_MS at the pace so far (unless the frame cap or the time left
 * says less). A block longer than its look needs only
 * costs frames past the stopping point: the confidence sequence holds at any stopping time.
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

/** The shortest block, in wall milliseconds at the pace so far (see above). */
export const MIN_BLOCK_MS = 100;

export function nextBlockRounds(b: BlockInput): number {
  if (!Number.isFinite(b.msPerRound)) return 1;
  const left = Math.max(1, b.maxRounds - b.roundsDone);
  const toLook = b.roundsDone < b.minRounds ? b.minRounds - b.roundsDone : Math.ceil(b.roundsDone * (LOOK_GROWTH - 1));
  const inTime = b.msPerRound > 0 ? Math.floor((Math.max(0, b.secondsLeft) * 1000) / b.msPerRound) : Infinity;
  const outlastsLook = b.msPerRound > 0 ? Math.ceil(MIN_BLOCK_MS / b.msPerRound) : 1;
  return Math.max(1, Math.min(left, Math.max(toLook, outlastsLook), inTime));
}
