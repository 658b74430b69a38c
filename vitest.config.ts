import os from 'node:os';
import path from 'node:path';
import { defineConfig } from 'vitest/config';
import { BaseSequencer, type TestSpecification } from 'vitest/node';

/**
 * Browser test files that assert behaviour under a deadline of the service itself (a 1.5 s lease
 * renewed by a heartbeat, a 1 s event-loop-delay limit under 200 concurrent POSTs): a second browser
 * test on the same two cores can starve them into a false failure, so they run alone, after the others.
 */
const ALONE = ['tests/e2e/load.test.ts', 'tests/e2e/durable-queue.test.ts', 'tests/e2e/scale-out.test.ts'];

/**
 * The longest browser files, longest first: started before the short ones, they do not leave one
 * worker running a long file alone at the end (longest-processing-time-first scheduling). Without
 * this a clean clone (no duration cache) orders files by size, which says nothing of their renders.
 */
const LONGEST_FIRST = [
  'tests/e2e/broken-variants.test.ts',
  'tests/e2e/crash-matrix.test.ts',
  'tests/e2e/faults.test.ts',
  'tests/e2e/accuracy.test.ts',
  'tests/e2e/cli-run.test.ts',
  'tests/e2e/gpu-kit.test.ts',
];

class LongestFirst extends BaseSequencer {
  override async sort(files: TestSpecification[]): Promise<TestSpecification[]> {
    const rank = (f: TestSpecification) => {
      const i = LONGEST_FIRST.indexOf(path.relative(process.cwd(), f.moduleId));
      return i === -1 ? LONGEST_FIRST.length : i;
    };
    const sorted = await super.sort(files);
    return sorted
      .map((f, i) => ({ f, i }))
      .sort((a, b) => a.f.project.config.sequence.groupOrder - b.f.project.config.sequence.groupOrder || rank(a.f) - rank(b.f) || a.i - b.i)
      .map(({ f }) => f);
  }
}

/**
 * Three groups, one after the other. Unit tests are pure and run in parallel, sharing their modules. Browser tests (every
 * other file under tests/e2e) each start their own Chromium, service or CLI process on free ports
 * and temporary folders, so two files run at once: on two cores one file's Chromium renders while
 * the other's Node side builds, checks or waits. No test asserts a duration, so sharing the cores
 * slows a bundle's timings without changing what a test checks. Each starts and closes what it uses,
 * so the files of a worker share its modules (isolate: false): imported once per worker, not per file
 * (31 s to 9 s of import over the group). Then the ALONE files, one at a time.
 */
export default defineConfig({
  test: {
    globalSetup: ['tests/temp-root.ts'],
    testTimeout: 120_000,
    hookTimeout: 180_000,
    sequence: { sequencer: LongestFirst },
    projects: [
      // Unit tests are pure (no module state, no mocks): one module graph per worker, not per file (27 s to 10 s here).
      // A worker per core, not vitest's one fewer: the main process only reports meanwhile (2 cores: 20 s to 13 s).
      {
        extends: true,
        test: {
          name: 'unit',
          include: ['tests/unit/**/*.test.ts'],
          isolate: false,
          maxWorkers: os.availableParallelism(),
          sequence: { groupOrder: 0 },
        },
      },
      {
        extends: true,
        test: {
          name: 'browser',
          include: ['tests/e2e/**/*.test.ts'],
          exclude: ALONE,
          maxWorkers: 2,
          isolate: false,
          sequence: { groupOrder: 1 },
        },
      },
      { extends: true, test: { name: 'browser-alone', include: ALONE, maxWorkers: 1, sequence: { groupOrder: 2 } } },
    ],
  },
});
