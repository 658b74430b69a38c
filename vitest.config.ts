import { defineConfig } from 'vitest/config';

// Browser tests share one Chromium per file and SwiftShader is CPU-bound on two cores:
// run test files one after another so timings inside a bundle are not starved.
export default defineConfig({
  test: {
    include: ['tests/**/*.test.ts'],
    fileParallelism: false,
    testTimeout: 120_000,
    hookTimeout: 180_000,
  },
});
