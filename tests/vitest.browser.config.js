import { defineConfig } from 'vitest/config';

// Browser tests: Node test files that start a localhost server and drive real Chromium through
// playwright-core (see tests/helpers/browser.js). One file at a time: each launches a browser.
export default defineConfig({
  test: {
    root: new URL('..', import.meta.url).pathname,
    include: ['tests/browser/**/*.test.js'],
    environment: 'node',
    globalSetup: ['tests/browser/global-setup.js'],
    testTimeout: 120_000,
    hookTimeout: 120_000,
    fileParallelism: false,
  },
});
