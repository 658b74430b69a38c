import { defineConfig } from 'vitest/config';

/**
 * Two groups, one after the other. Unit tests are pure and run in parallel. Browser tests (every
 * file under tests/e2e) each start their own Chromium, service or CLI process on free ports and
 * temporary folders, so two files run at once: on two cores one file's Chromium renders while the
 * other's Node side builds, checks or waits. No test asserts a duration, so sharing the cores
 * slows a bundle's timings without changing what a test checks.
 */
export default defineConfig({
  test: {
    testTimeout: 120_000,
    hookTimeout: 180_000,
    projects: [
      { extends: true, test: { name: 'unit', include: ['tests/unit/**/*.test.ts'], sequence: { groupOrder: 0 } } },
      { extends: true, test: { name: 'browser', include: ['tests/e2e/**/*.test.ts'], maxWorkers: 2, sequence: { groupOrder: 1 } } },
    ],
  },
});
