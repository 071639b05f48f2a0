// Soak: one viewer (the built browser library, dist/browser) goes through 200 cycles of load,
// transfer-function change, render and a failed load (bad bytes), then is disposed. Measured
// through the DevTools protocol on the viewer's worker (and the pthread pool's workers it
// starts): its WebAssembly memory after the last cycle is the size it had after the first
// (memory never shrinks, so a mesh or framebuffer kept per cycle would grow it), its JS heap
// after a forced GC is back within a small margin of the first cycle's, the core's
// peakMemoryBytes does not creep, every failed load is a ZSweepError that leaves the mesh
// shown; after dispose no Worker is left and no listener is left on the canvas, document or window.
// Both module builds: the pthread one (the page is cross-origin isolated) and the
// single-thread one (served without COOP/COEP).
import { expect, test, type CDPSession, type Page } from '@playwright/test';
import fs from 'node:fs';
import http from 'node:http';
import type { AddressInfo } from 'node:net';
import path from 'node:path';
import { REPO, closeServer, watchPage } from './helpers';

const CYCLES = Number(process.env.ZSWEEP_SOAK_CYCLES ?? 200);
const SIZE = 64;
/** A small real mesh (notch_stress: 230 kB legacy VTK, tetrahedra and a stress scalar). */
const MESH = '/public/data/notch_stress.vtk';
/** JS heap growth of the worker allowed over 200 cycles (JIT code and inline caches settle). */
const HEAP_SLACK_BYTES = 2 * 1024 * 1024;

const TYPES: Record<string, string> = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm' };
const PAGE = `<!doctype html><html><head><meta charset="utf-8"><link rel="icon" href="data:,">
<script type="module">import { createViewer } from '/dist/browser/viewer.js'; window.__soak = { createViewer };</script>
</head><body></body></html>`;

let server: http.Server;
let base = '';
let isolatedServer = true;

test.beforeAll(async () => {
  server = http.createServer((req, res) => {
    const url = new URL(req.url ?? '/', 'http://x');
    const headers: Record<string, string> = isolatedServer
      ? {
          'Cross-Origin-Opener-Policy': 'same-origin',
          'Cross-Origin-Embedder-Policy': 'require-corp',
          'Cross-Origin-Resource-Policy': 'same-origin',
        }
      : {};
    if (url.pathname === '/soak.html') {
      res.writeHead(200, { 'Content-Type': 'text/html', ...headers }).end(PAGE);
      return;
    }
    const file = path.join(REPO, decodeURIComponent(url.pathname));
    if (!file.startsWith(REPO + path.sep) || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
      res.writeHead(404).end();
      return;
    }
    res.writeHead(200, { 'Content-Type': TYPES[path.extname(file)] ?? 'application/octet-stream', ...headers });
    fs.createReadStream(file).pipe(res);
  });
  await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
  base = `http://127.0.0.1:${(server.address() as AddressInfo).port}`;
});

test.afterAll(async () => {
  await closeServer(server);
});

interface Message {
  id?: number;
  method?: string;
  params?: Record<string, unknown>;
  result?: Record<string, unknown>;
  error?: { message: string };
}

/**
 * Evaluated in the viewer's worker before its script runs: keeps every WebAssembly.Memory
 * that is created in JS or that an instance exports (the single-thread module's), so that its
 * size can be read later. Everything is passed on unchanged.
 */
const RECORD_MEMORIES = `(() => {
  const memories = (self.__soakMemories = []);
  const note = (r) => {
    const exports = (r.instance ?? r).exports;
    for (const v of Object.values(exports)) if (v instanceof WebAssembly.Memory && !memories.includes(v)) memories.push(v);
    return r;
  };
  // The pthread build creates its shared memory in JS and imports it.
  WebAssembly.Memory = new Proxy(WebAssembly.Memory, { construct: (C, a, t) => note({ exports: { m: Reflect.construct(C, a, t) } }).exports.m });
  const { instantiate, instantiateStreaming } = WebAssembly;
  WebAssembly.instantiate = (...a) => instantiate(...a).then(note);
  if (instantiateStreaming) WebAssembly.instantiateStreaming = (...a) => instantiateStreaming(...a).then(note);
})()`;

/**
 * The page's workers through the DevTools protocol: auto-attached (nested ones too, the
 * pthread pool), without flattening, so that commands go to a worker through
 * Target.sendMessageToTarget on the page's own CDP session.
 */
class Workers {
  /** Live worker sessions: session id -> the session it is nested in ('' for the page's). */
  readonly live = new Map<string, string>();
  private nextId = 1;
  private readonly waiting = new Map<number, (m: Message) => void>();

  private constructor(private readonly cdp: CDPSession) {}

  static async attach(page: Page): Promise<Workers> {
    const w = new Workers(await page.context().newCDPSession(page));
    w.cdp.on('Target.attachedToTarget', (e) => w.attached(e.sessionId, '', e.targetInfo.type));
    w.cdp.on('Target.detachedFromTarget', (e) => w.detached(e.sessionId ?? ''));
    w.cdp.on('Target.receivedMessageFromTarget', (e) => w.received(e.sessionId, e.message));
    await w.cdp.send('Target.setAutoAttach', { autoAttach: true, waitForDebuggerOnStart: true, flatten: false });
    return w;
  }

  /** Sessions of the page's direct workers (the viewer's). */
  top(): string[] {
    return [...this.live].filter(([, parent]) => parent === '').map(([s]) => s);
  }

  private attached(sessionId: string, parent: string, type: string): void {
    if (type !== 'worker') return;
    this.live.set(sessionId, parent);
    if (parent !== '') return;
    // A worker of the page (the viewer's) waits for us: note its WebAssembly memories as
    // they are instantiated, have the workers it starts (the pthread pool) attached too, run.
    void (async () => {
      await this.send(sessionId, 'Runtime.evaluate', { expression: RECORD_MEMORIES });
      await this.send(sessionId, 'Target.setAutoAttach', { autoAttach: true, waitForDebuggerOnStart: false, flatten: false });
      await this.send(sessionId, 'Runtime.runIfWaitingForDebugger');
    })().catch(() => {});
  }

  private detached(sessionId: string): void {
    this.live.delete(sessionId);
    for (const [s, parent] of [...this.live]) if (parent === sessionId) this.live.delete(s);
  }

  private received(sessionId: string, text: string): void {
    const m = JSON.parse(text) as Message;
    if (m.method === 'Target.attachedToTarget') {
      const p = m.params as { sessionId: string; targetInfo: { type: string } };
      this.attached(p.sessionId, sessionId, p.targetInfo.type);
    } else if (m.method === 'Target.detachedFromTarget') {
      this.detached((m.params as { sessionId: string }).sessionId);
    } else if (m.id !== undefined) {
      this.waiting.get(m.id)?.(m);
      this.waiting.delete(m.id);
    }
  }

  /** A command to a worker (one the page started directly). */
  send(sessionId: string, method: string, params: Record<string, unknown> = {}): Promise<Record<string, unknown>> {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => reject(new Error(`${method}: no answer from the worker in 20 s`)), 20_000);
      this.waiting.set(id, (m) => {
        clearTimeout(timer);
        if (m.error) reject(new Error(`${method}: ${m.error.message}`));
        else resolve(m.result ?? {});
      });
      this.cdp.send('Target.sendMessageToTarget', { sessionId, message: JSON.stringify({ id, method, params }) }).catch(reject);
    });
  }

  /** After a full GC: the worker's JS heap in use, and the bytes of every live WebAssembly.Memory in it. */
  async memory(sessionId: string): Promise<{ heapUsed: number; wasmBytes: number; memories: number }> {
    await this.send(sessionId, 'HeapProfiler.collectGarbage');
    const heap = (await this.send(sessionId, 'Runtime.getHeapUsage')) as { usedSize: number };
    const sizes = (await this.send(sessionId, 'Runtime.evaluate', {
      expression: 'self.__soakMemories.map((m) => m.buffer.byteLength)',
      returnByValue: true,
    })) as { result: { value: number[] } };
    const list = sizes.result.value;
    return { heapUsed: heap.usedSize, wasmBytes: list.reduce((a, b) => a + b, 0), memories: list.length };
  }

  async close(): Promise<void> {
    await this.cdp.detach();
  }
}

/** Event listeners (DOMDebugger) on the canvas the page keeps as window.__soakCanvas, on document and on window. */
async function listeners(page: Page): Promise<Record<'canvas' | 'document' | 'window', string[]>> {
  const cdp = await page.context().newCDPSession(page);
  const on = async (expression: string) => {
    const { result } = await cdp.send('Runtime.evaluate', { expression });
    const { listeners } = await cdp.send('DOMDebugger.getEventListeners', { objectId: result.objectId! });
    return listeners.map((l) => l.type).sort();
  };
  const out = { canvas: await on('window.__soakCanvas'), document: await on('document'), window: await on('window') };
  await cdp.detach();
  return out;
}

for (const isolated of [true, false]) {
  test(`soak: ${CYCLES} cycles of load, transfer function, render and a failed load, then dispose (${isolated ? 'pthread module' : 'single-thread module'})`, async ({
    page,
  }, testInfo) => {
    test.setTimeout(120_000);
    isolatedServer = isolated;
    const problems = watchPage(page);
    await page.goto(`${base}/soak.html`);
    await page.waitForFunction(() => (window as unknown as { __soak?: unknown }).__soak !== undefined);
    expect(await page.evaluate(() => globalThis.crossOriginIsolated)).toBe(isolated);
    const workers = await Workers.attach(page);
    expect(workers.live.size).toBe(0);

    // The viewer, on a canvas with no listener yet; the mesh's bytes and the bad bytes.
    await page.evaluate(async (mesh) => {
      const w = window as unknown as Record<string, unknown> & {
        __soak: { createViewer: (c: HTMLCanvasElement, o: object) => unknown };
      };
      const canvas = document.createElement('canvas');
      document.body.append(canvas);
      w.__soakCanvas = canvas;
      w.__soakMesh = new Uint8Array(await (await fetch(mesh)).arrayBuffer());
    }, MESH);
    const listenersBefore = await listeners(page);
    await page.evaluate((size) => {
      const w = window as unknown as Record<string, unknown> & {
        __soak: { createViewer: (c: HTMLCanvasElement, o: object) => unknown };
      };
      w.__soakViewer = w.__soak.createViewer(w.__soakCanvas as HTMLCanvasElement, { width: size, height: size });
    }, SIZE);

    /** Cycles from..to-1 in the page; returns what a check needs. */
    const cycles = (from: number, to: number) =>
      page.evaluate(
        async ([from, to]) => {
          type V = {
            load: (b: ArrayBuffer, o: object) => Promise<{ core: { cells: number }; scalarRange: [number, number] }>;
            setTransferFunction: (tf: object) => Promise<void>;
            render: () => Promise<{ stats: { peakMemoryBytes: number; cellsTotal: number } }>;
            loadReport: { fileName: string } | null;
          };
          const w = window as unknown as { __soakViewer: V; __soakMesh: Uint8Array };
          const v = w.__soakViewer;
          const bad = new TextEncoder().encode(
            '# vtk DataFile Version 3.0\nbad\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 99999999 float\n1 2',
          );
          const failures: string[] = [];
          const peaks: number[] = [];
          let cells = 0;
          for (let i = from; i < to; i++) {
            const report = await v.load(w.__soakMesh.slice().buffer, { fileName: 'notch.vtk' });
            cells = report.core.cells;
            // A transfer function over the scalar range that changes every cycle: [s, r, g, b, tau].
            const [lo, hi] = report.scalarRange;
            const k = 1 + (i % 7);
            await v.setTransferFunction({
              points: [
                [lo, 0, 0, 1, 0.1 * k],
                [lo + ((hi - lo) * k) / 8, 1, 1, 0, 0.5],
                [hi, 1, 0, 0, 1],
              ],
              scale: k / (hi - lo || 1),
            });
            const r = await v.render();
            peaks.push(r.stats.peakMemoryBytes);
            try {
              await v.load(bad.slice().buffer, { fileName: `bad-${i}.vtk` });
              failures.push(`cycle ${i}: the bad bytes loaded`);
            } catch (e) {
              const err = e as Error & { code?: string };
              if (err.name !== 'ZSweepError' || !err.code || !err.message.includes(`bad-${i}.vtk`)) {
                failures.push(`cycle ${i}: ${err.name} ${err.code} ${err.message}`);
              }
            }
            if (v.loadReport?.fileName !== 'notch.vtk') failures.push(`cycle ${i}: the mesh shown is ${v.loadReport?.fileName}`);
          }
          return { failures, peaks, cells };
        },
        [from, to] as const,
      );

    // The viewer's interaction listens on the canvas (so "none left" below means something).
    expect((await listeners(page)).canvas.length).toBeGreaterThan(listenersBefore.canvas.length);
    const t0 = Date.now();
    const step = (what: string) =>
      process.env.ZSWEEP_SOAK_DEBUG && console.log(`${((Date.now() - t0) / 1000).toFixed(1)} s: ${what}`);
    const first = await cycles(0, 1);
    step('first cycle');
    expect(first.failures).toEqual([]);
    expect(first.cells).toBeGreaterThan(1000);
    const viewerWorkers = workers.top();
    expect(viewerWorkers, 'the viewer runs in one worker').toHaveLength(1);
    const vw = viewerWorkers[0];
    // The pthread module starts its pool with the module (nested workers of the viewer's).
    const started = workers.live.size;
    if (isolated) expect(started).toBeGreaterThan(1);
    else expect(started).toBe(1);
    step(`workers ${workers.live.size}`);
    const baseline = await workers.memory(vw);
    step('baseline measured');
    expect(baseline.memories).toBe(1);
    expect(baseline.wasmBytes).toBeGreaterThan(0);

    const half = await cycles(1, CYCLES / 2);
    const middle = await workers.memory(vw);
    const rest = await cycles(CYCLES / 2, CYCLES);
    const end = await workers.memory(vw);
    const seconds = (Date.now() - t0) / 1000;
    expect(half.failures).toEqual([]);
    expect(rest.failures).toEqual([]);

    const numbers = {
      cycles: CYCLES,
      seconds: Number(seconds.toFixed(1)),
      workers: started,
      wasmBytes: [baseline.wasmBytes, middle.wasmBytes, end.wasmBytes],
      heapUsed: [baseline.heapUsed, middle.heapUsed, end.heapUsed],
      // Distinct values in each half (it depends on the transfer function, and with threads on how tiles fell to them).
      peakMemoryBytes: [[...new Set([...first.peaks, ...half.peaks])].sort(), [...new Set(rest.peaks)].sort()],
    };
    testInfo.annotations.push({ type: 'soak', description: JSON.stringify(numbers) });
    console.log(`soak (${isolated ? 'pthreads' : 'single'}): ${JSON.stringify(numbers)}`);

    // No growth: WebAssembly memory never shrinks, so equal means nothing was kept.
    expect(end.memories).toBe(1);
    expect(end.wasmBytes, 'WebAssembly memory after the last cycle vs the first').toBe(baseline.wasmBytes);
    expect(middle.wasmBytes).toBe(baseline.wasmBytes);
    expect(end.heapUsed - baseline.heapUsed, 'worker JS heap growth over the cycles').toBeLessThan(HEAP_SLACK_BYTES);
    // The core's own peak does not creep: the second half's highest is within the first half's.
    expect(Math.max(...rest.peaks), "the core's peakMemoryBytes").toBeLessThanOrEqual(Math.max(...first.peaks, ...half.peaks));
    expect(workers.live.size, 'workers while the viewer lives').toBe(started);

    // Dispose: every worker goes (the viewer's and its pool); the canvas, document and window
    // have the listeners they had before the viewer.
    await page.evaluate(() => (window as unknown as { __soakViewer: { dispose: () => void } }).__soakViewer.dispose());
    await expect.poll(() => workers.live.size, { timeout: 10_000 }).toBe(0);
    expect(await listeners(page)).toEqual(listenersBefore);
    const afterDispose = await page.evaluate(() =>
      (window as unknown as { __soakViewer: { render: () => Promise<unknown> } }).__soakViewer.render().then(
        () => 'rendered',
        (e: Error & { code?: string }) => e.code,
      ),
    );
    expect(afterDispose).toBe('ABORTED');
    await workers.close();
    expect(problems).toEqual([]);
  });
}
