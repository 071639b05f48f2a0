// Shared helpers of the browser tests: opening the demo, reading pixels (from the canvas as
// the page shows it, and from the viewer), comparing images, golden files.
import { expect, type Page, type TestInfo } from '@playwright/test';
import { PNG } from 'pngjs';
import fs from 'node:fs';
import type http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const HERE = path.dirname(fileURLToPath(import.meta.url));
export const REPO = path.resolve(HERE, '../..');

export interface Image {
  width: number;
  height: number;
  /** RGBA8, row 0 at the top. */
  data: Uint8Array;
}

/**
 * Stops a test's HTTP server. Its open sockets are ended first: close() alone
 * waits for every connection a browser still holds, which can be forever.
 */
export function closeServer(server: http.Server): Promise<void> {
  server.closeAllConnections();
  return new Promise((resolve, reject) => server.close((err) => (err ? reject(err) : resolve())));
}

/** Console errors, page errors and CSP violations seen on a page. */
export function watchPage(page: Page): string[] {
  const problems: string[] = [];
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console error: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  return problems;
}

/** Opens the demo with the query and waits until its first scene is on the canvas. */
export async function openDemo(page: Page, query: string): Promise<void> {
  await page.goto(`/?${query}`);
  await page.waitForFunction(() => window.__zsweep !== undefined);
  await page.evaluate(() => window.__zsweep.ready);
  await waitForFullFrames(page, 1);
}

/** What a failed load must leave as it was: the mesh, TF and camera shown, and the load count. */
export const shownState = (page: Page) =>
  page.evaluate(() => ({
    fileName: window.__zsweep.viewer.loadReport?.fileName,
    tf: window.__zsweep.viewer.transferFunction,
    camera: window.__zsweep.viewer.camera,
    loads: window.__zsweep.loads,
  }));

/** Waits until the demo has drawn at least n full-resolution frames in total. */
export async function waitForFullFrames(page: Page, n: number): Promise<void> {
  await page.waitForFunction((k) => window.__zsweep.fullFrames >= k, n);
}

/** Waits for the next full-resolution frame after `before` frames and until nothing is pending. */
export async function fullFrameAfter(page: Page, before: number): Promise<void> {
  await waitForFullFrames(page, before + 1);
  // A frame the last change asked for may still be coming: render() resolves once the
  // viewer shows the latest state.
  await page.evaluate(() => window.__zsweep.viewer.render().then(() => undefined));
}

export const fullFrames = (page: Page) => page.evaluate(() => window.__zsweep.fullFrames);

export function decodePNG(buf: Buffer): Image {
  const png = PNG.sync.read(buf);
  return { width: png.width, height: png.height, data: new Uint8Array(png.data) };
}

export function encodePNG(img: Image): Buffer {
  const png = new PNG({ width: img.width, height: img.height });
  png.data = Buffer.from(img.data);
  return PNG.sync.write(png);
}

/** The canvas as the page shows it (a screenshot of the element, device scale 1). */
export async function canvasImage(page: Page): Promise<Image> {
  return decodePNG(await page.locator('#view').screenshot());
}

/** The viewer's last full-resolution frame, from the worker. */
export async function viewerImage(page: Page): Promise<Image> {
  const r = await page.evaluate(async () => {
    const img = await window.__zsweep.viewer.readPixels();
    let s = '';
    for (let i = 0; i < img.data.length; i += 0x8000) s += String.fromCharCode(...img.data.subarray(i, i + 0x8000));
    return { width: img.width, height: img.height, b64: btoa(s) };
  });
  return { width: r.width, height: r.height, data: new Uint8Array(Buffer.from(r.b64, 'base64')) };
}

export interface Difference {
  maxChannelDiff: number;
  /** Fraction of pixels with some channel differing by more than the threshold given. */
  fractionOver: number;
}

export function compare(a: Image, b: Image, threshold: number): Difference {
  expect([a.width, a.height], 'image sizes').toEqual([b.width, b.height]);
  let max = 0;
  let over = 0;
  const n = a.width * a.height;
  for (let p = 0; p < n; p++) {
    let m = 0;
    for (let c = 0; c < 3; c++) m = Math.max(m, Math.abs(a.data[4 * p + c] - b.data[4 * p + c]));
    max = Math.max(max, m);
    if (m > threshold) over++;
  }
  return { maxChannelDiff: max, fractionOver: over / n };
}

/** Mean of R, G, B over all pixels, 0..255. */
export function meanBrightness(img: Image): number {
  let sum = 0;
  for (let p = 0; p < img.width * img.height; p++) sum += img.data[4 * p] + img.data[4 * p + 1] + img.data[4 * p + 2];
  return sum / (3 * img.width * img.height);
}

/** Fraction of pixels brighter than the background (some channel above 8). */
export function coverage(img: Image): number {
  let lit = 0;
  for (let p = 0; p < img.width * img.height; p++) {
    if (Math.max(img.data[4 * p], img.data[4 * p + 1], img.data[4 * p + 2]) > 8) lit++;
  }
  return lit / (img.width * img.height);
}

export interface Tolerance {
  /** A pixel counts as different when some channel differs by more than this (0..255). */
  maxChannelDiff: number;
  /** At most this fraction of pixels may be different. */
  maxFraction: number;
}

/** Compares with tests/browser/<name>.png; UPDATE_GOLDENS=1 writes it instead. On a
 *  mismatch the actual image and a diff are attached to the test report. */
export async function expectGolden(
  testInfo: TestInfo,
  name: string,
  actual: Image,
  tol: Tolerance,
  opts: { mayWrite?: boolean } = {},
): Promise<void> {
  const file = path.join(HERE, `${name}.png`);
  if (process.env.UPDATE_GOLDENS === '1' && (opts.mayWrite ?? true)) {
    fs.writeFileSync(file, encodePNG(actual));
    testInfo.annotations.push({ type: 'golden', description: `wrote ${path.relative(REPO, file)}` });
    return;
  }
  expect(fs.existsSync(file), `${path.relative(REPO, file)} missing: run with UPDATE_GOLDENS=1 to create it`).toBe(true);
  const golden = decodePNG(fs.readFileSync(file));
  const d = compare(actual, golden, tol.maxChannelDiff);
  if (d.fractionOver > tol.maxFraction) {
    await testInfo.attach(`${name}-actual.png`, { body: encodePNG(actual), contentType: 'image/png' });
    const diff: Image = { width: actual.width, height: actual.height, data: new Uint8Array(actual.data.length) };
    for (let i = 0; i < actual.data.length; i += 4) {
      const m = Math.max(...[0, 1, 2].map((c) => Math.abs(actual.data[i + c] - golden.data[i + c])));
      diff.data[i] = m > tol.maxChannelDiff ? 255 : m * 20;
      diff.data[i + 1] = diff.data[i + 2] = m > tol.maxChannelDiff ? 0 : m * 20;
      diff.data[i + 3] = 255;
    }
    await testInfo.attach(`${name}-diff.png`, { body: encodePNG(diff), contentType: 'image/png' });
  }
  expect(
    d.fractionOver,
    `${name}: ${(d.fractionOver * 100).toFixed(3)}% of pixels differ by more than ${tol.maxChannelDiff} (max ${d.maxChannelDiff})`,
  ).toBeLessThanOrEqual(tol.maxFraction);
}
