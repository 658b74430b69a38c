import type { JobPhase } from '../../schemas/bundle-files.js';
import type { PhaseEntry } from '../measurement.js';

/** Wall time of a job's phases, on this process's monotonic clock, in the order they ran. */
export class PhaseClock {
  readonly entries: PhaseEntry[] = [];

  add(phase: JobPhase, ms: number, detail = ''): void {
    this.entries.push({ phase, ms, detail });
  }

  /** Time `work` as `phase`; a phase that throws is not recorded (its job writes no bundle). */
  async time<T>(phase: JobPhase, work: () => Promise<T>, detail: string | ((result: T) => string) = ''): Promise<T> {
    const started = performance.now();
    const result = await work();
    this.add(phase, performance.now() - started, typeof detail === 'function' ? detail(result) : detail);
    return result;
  }

  /** Total of the recorded phases. */
  totalMs(): number {
    return this.entries.reduce((s, e) => s + e.ms, 0);
  }
}
