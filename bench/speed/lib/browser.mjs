// zsweep's WASM module in headless Chromium: a Vite dev server for
// bench/speed/browser (with or without the COOP/COEP headers that make the
// page cross-origin isolated, as the demo's servers send them) and Playwright.
import path from 'node:path';
import { chromium } from '@playwright/test';
import { createServer } from 'vite';
import { ROOT } from './scene.mjs';

const ISOLATION_HEADERS = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
  'Cross-Origin-Resource-Policy': 'same-origin',
};

export async function startBrowser({ isolated = true } = {}) {
  const server = await createServer({
    configFile: false,
    root: path.join(ROOT, 'bench/speed/browser'),
    logLevel: 'error',
    server: { host: '127.0.0.1', port: 0, headers: isolated ? ISOLATION_HEADERS : {}, fs: { allow: [ROOT] } },
    optimizeDeps: { noDiscovery: true, include: [] },
  });
  await server.listen();
  const address = server.httpServer?.address();
  if (!address || typeof address === 'string') throw new Error('the Vite server has no port');
  const { port } = address;
  const browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const page = await browser.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(m.text());
  });
  const url = `http://127.0.0.1:${port}/index.html`;
  await page.goto(url);
  await page.waitForFunction(() => window.zsBench !== undefined, null, { timeout: 60_000 });
  return {
    version: browser.version(),
    problems,
    /** fn(page) on a fresh page: one module per realm, and its memory never shrinks. */
    async page(fn) {
      await page.goto(url);
      await page.waitForFunction(() => window.zsBench !== undefined, null, { timeout: 60_000 });
      return fn(page);
    },
    /** zsBench[fn](job) on a fresh page; job.meshFile, the absolute path of a ZSMESH01 file
     *  under the repository, turned into the URL the page fetches. */
    call(fn, job) {
      const meshUrl = `/@fs${job.meshFile}`;
      return this.page((p) => p.evaluate(([f, j]) => window.zsBench[f](j), [fn, { ...job, meshFile: undefined, meshUrl }]));
    },
    run(job) {
      return this.call('run', job);
    },
    /** Variants' frames taking turns on one fresh page (zsBench.pair). */
    pair(job) {
      return this.call('pair', job);
    },
    probe: () => page.evaluate(() => window.zsBench.probe()),
    async close() {
      await browser.close();
      await server.close();
    },
  };
}
