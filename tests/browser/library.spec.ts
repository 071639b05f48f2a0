// The built browser library (dist/browser, `vite build --mode lib`) used from a plain page,
// served with the demo's headers by a small static server: the bundled worker and .wasm are
// found next to the modules, and the frame is the SPX golden.
import { expect, test } from '@playwright/test';
import fs from 'node:fs';
import http from 'node:http';
import type { AddressInfo } from 'node:net';
import path from 'node:path';
import { HERE, REPO, closeServer, compare, decodePNG, watchPage } from './helpers';

const CSP =
  "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; worker-src 'self'; style-src 'self'; img-src 'self' blob: data:; connect-src 'self'; object-src 'none'; base-uri 'self'";
const TYPES: Record<string, string> = {
  '.html': 'text/html',
  '.js': 'text/javascript',
  '.css': 'text/css',
  '.json': 'application/json',
  '.wasm': 'application/wasm',
};

let server: http.Server;
let base = '';

test.beforeAll(async () => {
  server = http.createServer((req, res) => {
    const url = new URL(req.url ?? '/', 'http://x');
    const file = path.join(REPO, decodeURIComponent(url.pathname));
    if (!file.startsWith(REPO + path.sep) || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
      res.writeHead(404).end();
      return;
    }
    res.writeHead(200, {
      'Content-Type': TYPES[path.extname(file)] ?? 'application/octet-stream',
      'Content-Security-Policy': CSP,
      'Cross-Origin-Opener-Policy': 'same-origin',
      'Cross-Origin-Embedder-Policy': 'require-corp',
      'Cross-Origin-Resource-Policy': 'same-origin',
    });
    fs.createReadStream(file).pipe(res);
  });
  await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
  base = `http://127.0.0.1:${(server.address() as AddressInfo).port}`;
});

test.afterAll(async () => {
  await closeServer(server);
});

test('the browser library renders from a plain page: worker and wasm bundled, widgets separate', async ({ page }) => {
  const viewerJs = fs.readFileSync(path.join(REPO, 'dist/browser/viewer.js'), 'utf8');
  expect(viewerJs).not.toContain('opacity curve editor');
  expect(fs.readFileSync(path.join(REPO, 'dist/browser/widgets.js'), 'utf8')).toContain('opacity curve editor');

  const problems = watchPage(page);
  await page.goto(`${base}/tests/browser/fixtures/library.html`);
  await page.waitForFunction(() => (window as { __lib?: unknown }).__lib !== undefined);
  const lib = await page.evaluate(() => (window as unknown as { __lib: { error?: string; offscreen?: boolean } }).__lib);
  expect(lib.error, problems.join('\n')).toBeUndefined();
  expect(lib.offscreen).toBe(true);
  const golden = decodePNG(fs.readFileSync(path.join(HERE, 'golden-spx.png')));
  const d = compare(decodePNG(await page.locator('#view').screenshot()), golden, 2);
  expect(d.fractionOver).toBeLessThanOrEqual(0.002);
  expect(problems).toEqual([]);
});
