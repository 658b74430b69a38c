import type { MetricSet } from '../../mechanisms/shared/metric-set.js';
import type { Measurement } from '../measurement.js';

type SamplingRecord = Pick<Measurement, 'warmup' | 'samples' | 'groups'>;

/** Warm-up frames the page drew of each sampled arm before sampling began (0 for an arm never warmed). */
export function warmupFramesPerArm(m: SamplingRecord): Map<string, number> {
  const counts = new Map(m.samples.map((f) => [f.arm, 0]));
  for (const arm of m.warmup.arms) if (counts.has(arm)) counts.set(arm, counts.get(arm)! + 1);
  return counts;
}

/**
 * Rounds of a paired group that are not one matched A/B unit: exactly four frames at places 0-3
 * in the order ABBA or BAAB of the group's own baseline and candidate (the counterbalanced order
 * that cancels linear drift; an equal count per arm follows from it).
 */
export function unmatchedRounds(m: SamplingRecord): { rounds: number; paired: number } {
  const byRound = new Map<string, { group: number; frames: { position: number; arm: string }[] }>();
  for (const f of m.samples) {
    if (m.groups[f.group]?.baseline == null) continue;
    const key = `${f.group}/${f.round}`;
    const unit = byRound.get(key) ?? { group: f.group, frames: [] };
    unit.frames.push({ position: f.position, arm: f.arm });
    byRound.set(key, unit);
  }
  let rounds = 0;
  for (const { group, frames } of byRound.values()) {
    const { baseline: a, candidate: b } = m.groups[group]!;
    const order = [...frames].sort((x, y) => x.position - y.position);
    const arms = order.map((f) => f.arm).join(',');
    const placed = order.every((f, i) => f.position === i);
    if (!placed || (arms !== [a, b, b, a].join(',') && arms !== [b, a, a, b].join(','))) rounds++;
  }
  return { rounds, paired: byRound.size };
}

/**
 * Whether the timing traces are matched and warmed, read from what the run recorded (the page's
 * warm-up frames and the sampled frames' arm, round and place), not from the frame policy asked for.
 */
export function samplingRecordMetrics(m: SamplingRecord, adapter: string, set: MetricSet): void {
  const warm = warmupFramesPerArm(m);
  if (warm.size === 0) {
    for (const k of ['warmup-frames-min', 'unmatched-rounds']) set.missing(`sampling.${k}`, 'no frame was sampled');
    return;
  }
  const least = Math.min(...warm.values());
  set.put(
    'sampling.warmup-frames-min',
    least,
    'frames',
    'Measured',
    `fewest warm-up frames drawn of one sampled arm before its first sampled frame (${[...warm].map(([a, n]) => `${a}: ${n}`).join(', ')}), ${adapter}`,
  );
  const { rounds, paired } = unmatchedRounds(m);
  if (paired === 0) set.missing('sampling.unmatched-rounds', 'no A/B pair was sampled');
  else
    set.put(
      'sampling.unmatched-rounds',
      rounds,
      'rounds',
      'Measured',
      `sampled rounds of an A/B pair not drawn as ABBA/BAAB of that pair, of ${paired}, ${adapter}`,
    );
}
