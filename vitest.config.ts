import { configDefaults, defineConfig } from 'vitest/config';

// Unit tests run in Node; browser tests (tests/browser) belong to Playwright.
export default defineConfig({
  test: {
    include: ['tests/loaders/**/*.test.ts', 'tests/**/*.test.ts'],
    exclude: [...configDefaults.exclude, 'tests/browser/**'],
    environment: 'node',
    testTimeout: 30000,
  },
});
