// The installed npm package in pages: `npm pack` unpacked into an empty project, then the
// README's examples, copied out of README.md, run from there: the plain page (import map onto
// ./node_modules/zsweep/...) served by a small static server without and with cross-origin
// isolation, the Vite example through `vite build` and the Vite dev server, and the widgets
// page. Each canvas must equal the installed command line's PNG of the same scene within 1/255.
// Needs the package's build outputs (dist/lib, dist/types, dist/wasm*: `npm run build`, which
// `npm test` runs); the webServer of playwright.config.ts has just rebuilt dist/browser.
import { expect, test, type Page } from '@playwright/test';
import { spawn, spawnSync, type ChildProcess } from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import type { AddressInfo } from 'node:net';
import path from 'node:path';
import { packAndInstall, readmeExample, type InstalledPackage } from '../cli/install-package';
import { REPO, closeServer, compare, coverage, decodePNG, watchPage, type Image } from './helpers';

const TYPES: Record<string, string> = {
  '.html': 'text/html',
  '.js': 'text/javascript',
  '.css': 'text/css',
  '.json': 'application/json',
  '.wasm': 'application/wasm',
};
const ISOLATION = { 'Cross-Origin-Opener-Policy': 'same-origin', 'Cross-Origin-Embedder-Policy': 'require-corp' };

/** A static file server for root; favicon requests get an empty answer. */
async function serve(root: string, headers: Record<string, string> = {}): Promise<{ url: string; close: () => Promise<void> }> {
  const server = http.createServer((req, res) => {
    const url = new URL(req.url ?? '/', 'http://x');
    if (url.pathname === '/favicon.ico') return void res.writeHead(204).end();
    let file = path.join(root, decodeURIComponent(url.pathname));
    if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
    if (!file.startsWith(root) || !fs.existsSync(file)) return void res.writeHead(404).end();
    res.writeHead(200, { 'Content-Type': TYPES[path.extname(file)] ?? 'application/octet-stream', ...headers });
    fs.createReadStream(file).pipe(res);
  });
  await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
  return {
    url: `http://127.0.0.1:${(server.address() as AddressInfo).port}`,
    close: () => closeServer(server),
  };
}

let installed: InstalledPackage;
let app: string;
const closers: (() => Promise<void>)[] = [];

test.beforeAll(() => {
  installed = packAndInstall({ link: ['vite'], prefix: 'zsweep-pack-page-' });
  app = installed.app;
  fs.copyFileSync(path.join(REPO, 'public/data/spx.off'), path.join(app, 'spx.off'));
  fs.writeFileSync(path.join(app, 'index.html'), readmeExample('plain-page index.html'));
  fs.writeFileSync(path.join(app, 'widgets.html'), readmeExample('widgets index.html'));
  // The Vite example: a project of its own inside the app, so it resolves zsweep from app/node_modules.
  const vite = path.join(app, 'vite-app');
  fs.mkdirSync(path.join(vite, 'public'), { recursive: true });
  fs.writeFileSync(path.join(vite, 'index.html'), readmeExample('vite index.html'));
  fs.writeFileSync(path.join(vite, 'main.js'), readmeExample('vite main.js'));
  fs.copyFileSync(path.join(REPO, 'public/data/spx.off'), path.join(vite, 'public/spx.off'));
  for (const f of ['spx.tf.json', 'spx.camera.json'])
    fs.copyFileSync(path.join(REPO, 'public/scenes', f), path.join(vite, 'public', f));
});

test.afterAll(async () => {
  for (const close of closers) await close();
  if (app) fs.rmSync(app, { recursive: true, force: true });
});

interface Scene {
  tf: unknown;
  camera: unknown;
  width: number;
  height: number;
}

/** The installed `zsweep` bin's PNG of a scene. */
function cliImage(scene: Scene, tag: string, mesh = path.join(app, 'spx.off')): Image {
  const tf = path.join(app, `${tag}.tf.json`);
  const camera = path.join(app, `${tag}.camera.json`);
  const out = path.join(app, `${tag}.png`);
  fs.writeFileSync(tf, JSON.stringify(scene.tf));
  fs.writeFileSync(camera, JSON.stringify(scene.camera));
  const bin = path.join(installed.pkg, 'bin/zsweep.js');
  const res = spawnSync(
    process.execPath,
    [bin, 'render', mesh, '--tf', tf, '--camera', camera, '--size', String(scene.width), String(scene.height), '--out', out],
    {
      cwd: app,
      encoding: 'utf8',
      timeout: 60_000,
    },
  );
  expect(res.stderr).toBe('');
  expect(res.status).toBe(0);
  return decodePNG(fs.readFileSync(out));
}

type PageViewer = {
  render(): Promise<{ reduced: boolean }>;
  transferFunction: unknown;
  camera: unknown;
  width: number;
  height: number;
};
declare global {
  interface Window {
    viewer?: PageViewer;
  }
}

/** Waits for the example's `window.viewer`, then for a full frame of its latest state. */
async function sceneOf(page: Page): Promise<Scene> {
  await page.waitForFunction(() => window.viewer !== undefined);
  return page.evaluate(async () => {
    const v = window.viewer!;
    const r = await v.render();
    if (r.reduced) throw new Error('render() resolved with a reduced frame');
    return { tf: v.transferFunction, camera: v.camera, width: v.width, height: v.height };
  });
}

const canvasShot = async (page: Page) => decodePNG(await page.locator('#view').screenshot());

function expectSameAsCli(shown: Image, cli: Image): void {
  expect(coverage(shown)).toBeGreaterThan(0.05);
  const d = compare(shown, cli, 1);
  expect(d.fractionOver, `pixels off by more than 1/255 (max ${d.maxChannelDiff})`).toBe(0);
}

for (const isolated of [false, true]) {
  test(`README's plain page renders from the installed package (${isolated ? 'cross-origin isolated: pthread module' : 'plain server: single-thread module'})`, async ({
    page,
  }) => {
    const server = await serve(app, isolated ? ISOLATION : {});
    closers.push(server.close);
    const problems = watchPage(page);
    await page.goto(`${server.url}/index.html`);
    const scene = await sceneOf(page);
    expect(await page.evaluate(() => crossOriginIsolated)).toBe(isolated);
    // The viewer's worker, plus the pthread module's pool of Workers when isolated.
    const scripts = page.workers().map((w) => new URL(w.url()).pathname);
    expect(
      scripts.every((s) => s.startsWith('/node_modules/zsweep/dist/browser/')),
      scripts.join(' '),
    ).toBe(true);
    expect(scripts.filter((s) => s.includes('zsweep_core.worker')).length).toBe(isolated ? 4 : 0);
    await expect(page.locator('#status')).toHaveText(/^12936 cells, \d+ ms$/);
    expectSameAsCli(await canvasShot(page), cliImage(scene, `plain-${isolated}`));
    expect(problems).toEqual([]);
  });
}

test("README's plain page: a bad file through its picker shows the error and keeps the image", async ({ page }) => {
  const server = await serve(app);
  closers.push(server.close);
  await page.goto(`${server.url}/index.html`);
  await sceneOf(page);
  const before = await canvasShot(page);
  await page.locator('#file').setInputFiles({
    name: 'broken.vtk',
    mimeType: 'application/octet-stream',
    buffer: Buffer.from('# vtk DataFile Version 3.0\nbroken\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0\n'),
  });
  await expect(page.locator('#status')).toHaveText(/^PARSE_ERROR: .*broken\.vtk/);
  await page.evaluate(() => window.viewer!.render());
  const d = compare(await canvasShot(page), before, 0);
  expect(d.fractionOver).toBe(0);
});

test("README's Vite example: vite build output renders the scene files like the CLI and ships no widgets", async ({ page }) => {
  const vite = path.join(app, 'vite-app');
  const build = spawnSync(process.execPath, [path.join(app, 'node_modules/vite/bin/vite.js'), 'build', '--logLevel', 'warn'], {
    cwd: vite,
    encoding: 'utf8',
    timeout: 120_000,
  });
  expect(build.status, build.stdout + build.stderr).toBe(0);
  const assets = fs.readdirSync(path.join(vite, 'dist/assets'));
  expect(assets.filter((f) => f.endsWith('.wasm'))).toHaveLength(2);
  const js = assets.filter((f) => f.endsWith('.js')).map((f) => fs.readFileSync(path.join(vite, 'dist/assets', f), 'utf8'));
  expect(js.some((code) => code.includes('opacity curve editor'))).toBe(false);

  const server = await serve(path.join(vite, 'dist'));
  closers.push(server.close);
  const problems = watchPage(page);
  await page.goto(`${server.url}/`);
  await expect(page.locator('#status')).toHaveText(/^12936 cells in \d+ ms$/);
  const scene: Scene = {
    tf: JSON.parse(fs.readFileSync(path.join(vite, 'public/spx.tf.json'), 'utf8')),
    camera: JSON.parse(fs.readFileSync(path.join(vite, 'public/spx.camera.json'), 'utf8')),
    width: 512,
    height: 512,
  };
  expectSameAsCli(await canvasShot(page), cliImage(scene, 'vite-build'));
  expect(problems).toEqual([]);
});

test("README's Vite example under the Vite dev server (dependency pre-bundling)", async ({ page }) => {
  const vite = path.join(app, 'vite-app');
  const dev: ChildProcess = spawn(
    process.execPath,
    [path.join(app, 'node_modules/vite/bin/vite.js'), '--host', '127.0.0.1', '--port', '0', '--strictPort', 'false'],
    {
      cwd: vite,
      stdio: ['ignore', 'pipe', 'pipe'],
    },
  );
  closers.push(async () => {
    dev.kill();
  });
  let log = '';
  const url = await new Promise<string>((resolve, reject) => {
    const onData = (b: Buffer) => {
      log += b.toString();
      // eslint-disable-next-line no-control-regex
      const m = /Local:\s+(http:\/\/[^\s]+)/.exec(log.replace(/\x1b\[[0-9;]*m/g, ''));
      if (m) resolve(m[1]);
    };
    dev.stdout!.on('data', onData);
    dev.stderr!.on('data', onData);
    dev.on('exit', (code) => reject(new Error(`vite dev exited with ${code}: ${log}`)));
  });
  const problems = watchPage(page);
  await page.route('**/favicon.ico', (route) => route.fulfill({ status: 204 })); // the dev server has none
  await page.goto(url);
  await expect(page.locator('#status')).toHaveText(/^12936 cells in \d+ ms$/);
  const scene: Scene = {
    tf: JSON.parse(fs.readFileSync(path.join(vite, 'public/spx.tf.json'), 'utf8')),
    camera: JSON.parse(fs.readFileSync(path.join(vite, 'public/spx.camera.json'), 'utf8')),
    width: 512,
    height: 512,
  };
  expectSameAsCli(await canvasShot(page), cliImage(scene, 'vite-dev'));
  expect(problems, log).toEqual([]);
});

test("README's widgets page: the editor drives the viewer from the installed package", async ({ page }) => {
  const server = await serve(app);
  closers.push(server.close);
  const problems = watchPage(page);
  await page.goto(`${server.url}/widgets.html`);
  const viridis = await sceneOf(page);
  expectSameAsCli(await canvasShot(page), cliImage(viridis, 'widgets-viridis'));
  const colourful = (img: Image) => {
    let n = 0;
    for (let p = 0; p < img.width * img.height; p++) {
      const [r, g, b] = img.data.subarray(4 * p, 4 * p + 3);
      if (Math.max(Math.abs(r - g), Math.abs(g - b)) > 8) n++;
    }
    return n / (img.width * img.height);
  };
  expect(colourful(await canvasShot(page))).toBeGreaterThan(0.05);

  // A preset chosen in the widget reaches the viewer: Grayscale gives a grey image.
  await page.getByLabel(/colou?r map/i).selectOption({ label: 'Grayscale' });
  const grey = await sceneOf(page);
  const shown = await canvasShot(page);
  expect(colourful(shown)).toBe(0);
  expectSameAsCli(shown, cliImage(grey, 'widgets-grey'));
  expect(problems).toEqual([]);
});
