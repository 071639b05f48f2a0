// Benchmark runners: one job (a mesh, a transfer function, a camera path and
// render options) timed natively, as WASM under Node, or as WASM in headless
// Chromium, with the same measurements from each.
//
//   import { createRunner } from './bench/lib/runners.mjs';
//   const r = await createRunner('native');           // or 'node', 'chromium'
//   const res = await r.run({ meshPath, width: 256, height: 256, integrator: 'exact',
//                             tf, cameras, imagePath: '/tmp/frame0.f32' });
//   await r.close();
//
// A job's mesh is a ZSBMESH1 dump (scene-io.mjs writeMeshFile). Frame 0 uses
// cameras[0] with no previous vertex order; later frames (small rotations,
// scene.mjs cameraPath) reuse the previous order. Each native and Node job
// runs in a fresh process, each Chromium job in a fresh browser context, so
// peak memory is the job's own. Needs: build/bench-native (ensureNativeTools),
// dist/lib and dist/wasm (npm run build:ts, build:wasm; the Node worker uses
// them), /usr/bin/chromium (its page is bundled from web/ by buildBrowserPage).
import { execFile, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync, createReadStream, statSync } from 'node:fs';
import { createServer } from 'node:http';
import { tmpdir } from 'node:os';
import { extname, join, normalize as normPath, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { median } from './metrics.mjs';
import { nativeJobText } from './scene-io.mjs';

export const REPO = fileURLToPath(new URL('../../', import.meta.url));
export const NATIVE_BUILD_DIR = process.env.ZSWEEP_BENCH_NATIVE_DIR ?? join(REPO, 'build/bench-native');
export const RUNNER_KINDS = ['native', 'node', 'chromium'];

/**
 * @typedef {import('./scene.mjs').TransferFunction} TransferFunction
 * @typedef {import('./scene.mjs').Camera} Camera
 * @typedef {{
 *   meshPath: string, width: number, height: number,
 *   integrator: 'exact' | 'paper' | 'table', threads?: number, skipInvisible?: boolean,
 *   reuseOrder?: boolean, tf: TransferFunction, cameras: Camera[],
 *   imagePath?: string,   // frame 0's float RGBA (width*height*4 f32) is written here
 *   timeoutMs?: number,
 * }} BenchJob
 * @typedef {{
 *   runner: string,
 *   setMeshMs: number,          // wall time of setMesh (for WASM: with the copy into its memory)
 *   preprocessMs: number,       // the core's LoadReport.preprocess_ms
 *   firstFrameMs: number,       // wall time of frame 0's render()
 *   frameMs: number[],          // wall time of every frame's render()
 *   medianFrameMs: number,      // median over frames 1.. (order reuse in play); frame 0 if alone
 *   renderMs: number[],         // the core's RenderStats.render_ms per frame
 *   peakMemoryBytes: number,    // largest RenderStats.peak_memory_bytes
 *   maxRssBytes: number | null, // peak RSS of the process (Chromium: its renderer process)
 *   wasmMemoryBytes: number | null, // WASM linear memory at the end (never shrinks)
 *   threadsUsed: number,        // largest RenderStats.threads_used
 *   orderReused: boolean[],
 *   cellsKept: number, triangles: number,
 *   frames: object[],           // the per-frame stats as reported
 * }} BenchResult
 * @typedef {{ integrators: string[], maxThreads: number, note?: string }} Capabilities
 * @typedef {{ kind: string, capabilities: Capabilities,
 *             run: (job: BenchJob) => Promise<BenchResult>, close: () => Promise<void> }} Runner
 */

function normalizeResult(kind, raw) {
  const frameMs = raw.frames.map((f) => f.wallMs);
  return {
    runner: kind,
    setMeshMs: raw.setMeshMs,
    preprocessMs: raw.preprocessMs,
    firstFrameMs: frameMs[0],
    frameMs,
    medianFrameMs: frameMs.length > 1 ? median(frameMs.slice(1)) : frameMs[0],
    renderMs: raw.frames.map((f) => f.renderMs),
    peakMemoryBytes: Math.max(...raw.frames.map((f) => f.peakMemoryBytes)),
    maxRssBytes: raw.maxRssBytes ?? null,
    wasmMemoryBytes: raw.wasmMemoryBytes ?? null,
    threadsUsed: Math.max(...raw.frames.map((f) => f.threadsUsed ?? 1)),
    orderReused: raw.frames.map((f) => f.orderReused),
    cellsKept: raw.cellsKept,
    triangles: raw.triangles,
    frames: raw.frames,
  };
}

function fullJob(job) {
  return { threads: 1, skipInvisible: true, reuseOrder: true, ...job };
}

/** Runs a program; resolves with stdout, rejects with its stderr's first line. */
function run(file, args, timeoutMs) {
  return new Promise((resolvePromise, reject) => {
    execFile(file, args, { maxBuffer: 64 << 20, timeout: timeoutMs, killSignal: 'SIGKILL' }, (err, stdout, stderr) => {
      if (err) {
        const why = String(stderr).trim().split('\n')[0] || err.message;
        reject(new Error(`${file.split('/').pop()}: ${why}${err.killed ? ` (killed after ${timeoutMs} ms)` : ''}`));
      } else {
        resolvePromise(String(stdout));
      }
    });
  });
}

function lastJsonLine(text) {
  const lines = text.trim().split('\n');
  return JSON.parse(lines[lines.length - 1]);
}

/**
 * Configures and builds bench/lib/native (the core, the two bench programs
 * and the stiff suite) in NATIVE_BUILD_DIR, incrementally. Returns the
 * program paths.
 */
export function ensureNativeTools({ quiet = true } = {}) {
  const stdio = quiet ? 'pipe' : 'inherit';
  if (!existsSync(join(NATIVE_BUILD_DIR, 'build.ninja'))) {
    const c = spawnSync(
      'cmake',
      ['-G', 'Ninja', '-S', join(REPO, 'bench/lib/native'), '-B', NATIVE_BUILD_DIR, '-DCMAKE_BUILD_TYPE=Release'],
      { stdio },
    );
    if (c.status !== 0) throw new Error(`cmake for bench/lib/native failed: ${String(c.stderr ?? '').slice(-2000)}`);
  }
  const b = spawnSync('ninja', ['-C', NATIVE_BUILD_DIR, `-j${process.env.ZSWEEP_JOBS ?? 2}`], { stdio });
  if (b.status !== 0) throw new Error(`building bench/lib/native failed: ${String(b.stdout ?? '').slice(-3000)}`);
  return {
    bench: join(NATIVE_BUILD_DIR, 'zsweep_bench_native'),
    reference: join(NATIVE_BUILD_DIR, 'zsweep_reference_native'),
    stiffSuite: join(NATIVE_BUILD_DIR, 'zsweep_stiff_suite'),
  };
}

// ---------------------------------------------------------------- native
async function nativeRunner(options) {
  const binary = options.binary ?? join(NATIVE_BUILD_DIR, 'zsweep_bench_native');
  if (!existsSync(binary)) throw new Error(`${binary} not found: call ensureNativeTools() first`);
  const dir = mkdtempSync(join(options.tmpDir ?? tmpdir(), 'zsbench-native-'));
  let n = 0;
  return {
    kind: 'native',
    capabilities: { integrators: ['exact', 'paper', 'table'], maxThreads: 64 },
    async run(job) {
      const j = fullJob(job);
      const file = join(dir, `job${n++}.txt`);
      writeFileSync(file, nativeJobText({ ...j, mesh: j.meshPath, image: j.imagePath }));
      return normalizeResult('native', lastJsonLine(await run(binary, [file], j.timeoutMs ?? 600_000)));
    },
    async close() {
      rmSync(dir, { recursive: true, force: true });
    },
  };
}

// ---------------------------------------------------------------- WASM under Node
const NODE_WORKER = fileURLToPath(new URL('./node-worker.mjs', import.meta.url));

function checkDist() {
  for (const f of ['dist/lib/index.js', 'dist/wasm/zsweep_core.js', 'dist/wasm/zsweep_core.wasm']) {
    if (!existsSync(join(REPO, f))) throw new Error(`${f} not found: run "npm run build:wasm && npm run build:ts"`);
  }
}

async function nodeRunner(options) {
  checkDist();
  const dir = mkdtempSync(join(options.tmpDir ?? tmpdir(), 'zsbench-node-'));
  const capabilities = lastJsonLine(await run(process.execPath, [NODE_WORKER, '--probe'], 60_000));
  let n = 0;
  return {
    kind: 'node',
    capabilities,
    async run(job) {
      const j = fullJob(job);
      const file = join(dir, `job${n++}.json`);
      writeFileSync(file, JSON.stringify(j));
      return normalizeResult('node', lastJsonLine(await run(process.execPath, [NODE_WORKER, file], j.timeoutMs ?? 600_000)));
    },
    async close() {
      rmSync(dir, { recursive: true, force: true });
    },
  };
}

// ---------------------------------------------------------------- WASM in Chromium
const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];
const TYPES = {
  '.html': 'text/html',
  '.js': 'text/javascript',
  '.mjs': 'text/javascript',
  '.wasm': 'application/wasm',
  '.json': 'application/json',
};

/** pid -> [ppid, cmdline] of every process we can read. */
function processTable() {
  const out = new Map();
  for (const name of readdirSync('/proc')) {
    if (!/^\d+$/.test(name)) continue;
    try {
      const stat = readFileSync(`/proc/${name}/stat`, 'utf8');
      const ppid = Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]);
      const cmd = readFileSync(`/proc/${name}/cmdline`, 'utf8');
      out.set(Number(name), [ppid, cmd]);
    } catch {
      // gone meanwhile
    }
  }
  return out;
}

/** Renderer processes under the browser: pid -> peak RSS (VmHWM) in bytes. */
function rendererPeaks(browserPid) {
  const table = processTable();
  const below = new Set([browserPid]);
  for (let grew = true; grew;) {
    grew = false;
    for (const [pid, [ppid]] of table) {
      if (!below.has(pid) && below.has(ppid)) {
        below.add(pid);
        grew = true;
      }
    }
  }
  const peaks = new Map();
  for (const pid of below) {
    if (!table.get(pid)?.[1].includes('--type=renderer')) continue;
    try {
      const m = /VmHWM:\s+(\d+) kB/.exec(readFileSync(`/proc/${pid}/status`, 'utf8'));
      if (m) peaks.set(pid, Number(m[1]) * 1024);
    } catch {
      // exited
    }
  }
  return peaks;
}

const PAGE_DIR = join(REPO, 'build/bench-browser');

/** Bundles the page (bench/lib/browser) with the library sources, as an app would. */
export function buildBrowserPage() {
  const vite = join(REPO, 'node_modules/.bin/vite');
  const b = spawnSync(vite, ['build', '--config', join(REPO, 'bench/lib/browser/vite.config.mjs')], { stdio: 'pipe' });
  if (b.status !== 0) throw new Error(`building the bench page failed: ${String(b.stderr).slice(-2000)}`);
  return PAGE_DIR;
}

async function chromiumRunner(options) {
  checkDist();
  if (options.buildPage !== false) buildBrowserPage();
  const { chromium } = await import('@playwright/test');
  const meshes = new Map(); // url path -> file
  const uploads = new Map(); // url path -> file
  let token = 0;
  const server = createServer((req, res) => {
    const url = new URL(req.url ?? '/', 'http://x');
    const headers = {
      'Cross-Origin-Opener-Policy': 'same-origin',
      'Cross-Origin-Embedder-Policy': 'require-corp',
      'Cross-Origin-Resource-Policy': 'same-origin',
      'Cache-Control': 'no-store',
    };
    if (req.method === 'PUT' && uploads.has(url.pathname)) {
      /** @type {Buffer[]} */
      const chunks = [];
      req.on('data', (c) => chunks.push(c));
      req.on('end', () => {
        writeFileSync(uploads.get(url.pathname), Buffer.concat(chunks));
        res.writeHead(204, headers).end();
      });
      return;
    }
    /** @type {string | undefined} */
    let file;
    if (meshes.has(url.pathname)) file = meshes.get(url.pathname);
    else {
      const f = normPath(join(PAGE_DIR, decodeURIComponent(url.pathname === '/' ? '/index.html' : url.pathname)));
      if (f.startsWith(PAGE_DIR) && existsSync(f) && statSync(f).isFile()) file = f;
    }
    if (!file) {
      res.writeHead(404, headers).end();
      return;
    }
    res.writeHead(200, { ...headers, 'Content-Type': TYPES[extname(file)] ?? 'application/octet-stream' });
    createReadStream(file).pipe(res);
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', () => r(undefined)));
  const base = `http://127.0.0.1:${/** @type {import('node:net').AddressInfo} */ (server.address()).port}`;
  const browserServer = await chromium.launchServer({
    executablePath: options.executablePath ?? '/usr/bin/chromium',
    args: CHROMIUM_ARGS,
  });
  const browserPid = browserServer.process().pid;
  const browser = await chromium.connect(browserServer.wsEndpoint());

  async function withPage(fn, timeoutMs) {
    const before = new Set(rendererPeaks(browserPid).keys());
    const context = await browser.newContext();
    try {
      const page = await context.newPage();
      page.setDefaultTimeout(timeoutMs);
      const errors = [];
      page.on('pageerror', (e) => errors.push(e.message));
      await page.goto(`${base}/`);
      await page.waitForFunction(() => window.zsBenchReady === true);
      const value = await fn(page);
      const peaks = rendererPeaks(browserPid);
      const fresh = [...peaks].filter(([pid]) => !before.has(pid)).map(([, b]) => b);
      return { value, rss: fresh.length ? Math.max(...fresh) : null, errors };
    } finally {
      await context.close();
    }
  }

  const probe = await withPage((page) => page.evaluate(() => window.zsBench.probe()), 60_000);
  const capabilities = probe.value;
  return {
    kind: 'chromium',
    capabilities,
    async run(job) {
      const j = fullJob(job);
      const id = token++;
      const meshUrl = `/mesh/${id}`;
      meshes.set(meshUrl, resolve(j.meshPath));
      const imageUrl = j.imagePath ? `/image/${id}` : undefined;
      if (imageUrl) uploads.set(imageUrl, j.imagePath);
      try {
        const { imagePath, meshPath, ...rest } = j;
        const r = await withPage(
          (page) => page.evaluate((pj) => window.zsBench.run(pj), { ...rest, meshUrl, imageUrl }),
          j.timeoutMs ?? 600_000,
        );
        return normalizeResult('chromium', { ...r.value, maxRssBytes: r.rss });
      } finally {
        meshes.delete(meshUrl);
        if (imageUrl) uploads.delete(imageUrl);
      }
    },
    async close() {
      await browser.close().catch(() => {});
      await browserServer.close().catch(() => {});
      await new Promise((r) => server.close(r));
    },
  };
}

/**
 * A runner of the given kind. options: { tmpDir?, binary? (native),
 * executablePath?, buildPage? (chromium: false to serve build/bench-browser as it is) }.
 * @param {'native' | 'node' | 'chromium'} kind @returns {Promise<Runner>}
 */
export async function createRunner(kind, options = {}) {
  if (kind === 'native') return nativeRunner(options);
  if (kind === 'node') return nodeRunner(options);
  if (kind === 'chromium') return chromiumRunner(options);
  throw new Error(`unknown runner "${kind}" (${RUNNER_KINDS.join(', ')})`);
}

/**
 * Whether the runner can run the job as asked; a string says why not.
 * @param {Runner} runner @param {BenchJob} job @returns {true | string}
 */
export function supports(runner, job) {
  if (!runner.capabilities.integrators.includes(job.integrator)) {
    return `integrator "${job.integrator}" is not offered by the ${runner.kind} build`;
  }
  if ((job.threads ?? 1) > runner.capabilities.maxThreads) {
    return `${job.threads} threads: the ${runner.kind} build runs at most ${runner.capabilities.maxThreads}`;
  }
  return true;
}
