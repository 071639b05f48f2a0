// The pthread WebAssembly module in Chromium: the demo's server makes the page
// cross-origin isolated; where a page is, the wrapper loads the pthread module
// and image tiles run on its Workers (same image on 1, 2 and 4 threads), both
// from Vite's dev server and from a production bundle; where it is not, the
// single-thread module renders. The page is bench/speed/browser (the speed
// benchmark's), served here by Vite's own API.
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { expect, test, type Page } from '@playwright/test';
import { build, createServer, preview } from 'vite';
import { REPO } from './helpers';

const ISOLATION = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
  'Cross-Origin-Resource-Policy': 'same-origin',
};
const PAGE_ROOT = path.join(REPO, 'bench/speed/browser');

async function selfTest(page: Page, url: string) {
  await page.goto(url);
  await page.waitForFunction(() => (window as unknown as { zsBench?: unknown }).zsBench !== undefined, null, { timeout: 30_000 });
  return page.evaluate(() =>
    (window as unknown as { zsBench: { selfTest(): Promise<Record<string, unknown>> } }).zsBench.selfTest(),
  );
}

test('the demo page is cross-origin isolated (COOP/COEP from its server)', async ({ page }) => {
  await page.goto('/');
  expect(await page.evaluate(() => globalThis.crossOriginIsolated)).toBe(true);
  expect(await page.evaluate(() => typeof SharedArrayBuffer)).toBe('function');
});

for (const isolated of [true, false]) {
  test(`dev server, ${isolated ? 'isolated: pthread module, tiles on Workers' : 'not isolated: single-thread module'}`, async ({
    page,
  }) => {
    const server = await createServer({
      configFile: false,
      root: PAGE_ROOT,
      logLevel: 'error',
      server: { host: '127.0.0.1', port: 0, headers: isolated ? ISOLATION : {}, fs: { allow: [REPO] } },
      optimizeDeps: { noDiscovery: true, include: [] },
    });
    await server.listen();
    try {
      const { port } = server.httpServer!.address() as { port: number };
      const r = await selfTest(page, `http://127.0.0.1:${port}/index.html`);
      expect(r.crossOriginIsolated).toBe(isolated);
      expect(r.build).toBe(isolated ? 'pthreads' : 'single');
      expect(r.threadsUsed).toEqual(isolated ? [1, 2, 4] : [1, 1, 1]);
      expect(r.identical).toBe(true);
      expect(r.covered as number).toBeGreaterThan(2000);
    } finally {
      await server.close();
    }
  });
}

test('production bundle behind COOP/COEP: the bundled pthread module runs its Workers', async ({ page }) => {
  test.setTimeout(120_000);
  const outDir = mkdtempSync(path.join(tmpdir(), 'zsweep-threads-'));
  try {
    await build({
      configFile: false,
      root: PAGE_ROOT,
      logLevel: 'error',
      base: './',
      build: { outDir, emptyOutDir: true, assetsInlineLimit: 0, target: 'es2022' },
      worker: { format: 'es' },
    });
    const server = await preview({
      configFile: false,
      root: PAGE_ROOT,
      logLevel: 'error',
      build: { outDir },
      preview: { host: '127.0.0.1', port: 0, headers: ISOLATION },
    });
    try {
      const { port } = server.httpServer.address() as { port: number };
      const r = await selfTest(page, `http://127.0.0.1:${port}/index.html`);
      expect(r.build).toBe('pthreads');
      expect(r.threadsUsed).toEqual([1, 2, 4]);
      expect(r.identical).toBe(true);
    } finally {
      // Vite's close ends the page's open sockets too; a bare httpServer.close()
      // waits for them and hung this test now and then.
      await server.close();
    }
  } finally {
    rmSync(outDir, { recursive: true, force: true });
  }
});
