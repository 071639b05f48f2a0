import { defineConfig } from '@playwright/test';

// Browser tests: the demo built by Vite, served by `vite preview`, in the system Chromium.
// One worker, tests in order: the machine has 2 cores and the renders are CPU-bound.
const PORT = Number(process.env.ZSWEEP_TEST_PORT ?? 4178);

export default defineConfig({
  testDir: 'tests/browser',
  testMatch: '**/*.spec.ts',
  fullyParallel: false,
  workers: 1,
  retries: 0,
  timeout: 60_000,
  expect: { timeout: 20_000 },
  reporter: [['list']],
  outputDir: 'test-results/browser',
  use: {
    baseURL: `http://127.0.0.1:${PORT}`,
    viewport: { width: 1280, height: 900 },
    deviceScaleFactor: 1,
    launchOptions: {
      executablePath: '/usr/bin/chromium',
      args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    },
    trace: 'retain-on-failure',
  },
  webServer: {
    // Build the demo and the browser library once, then serve dist/demo with the same
    // CSP/COOP/COEP headers as dev (library.spec.ts serves dist/browser itself).
    command: `npx vite build && npx vite build --mode lib && npx vite preview --port ${PORT} --strictPort --host 127.0.0.1`,
    url: `http://127.0.0.1:${PORT}/`,
    reuseExistingServer: !process.env.CI,
    timeout: 180_000,
    stdout: 'pipe',
    stderr: 'pipe',
  },
});
