/**
 * ZSweepRenderer: the one TS owner of one C++ zsweep::Renderer inside the WASM
 * module (cpp/bindings/wasm_api.cpp). Arguments are checked here before they
 * cross; arrays are copied into WASM memory and freed right after the call (the
 * core copies what it keeps). Pointers and heap views never leave this file, and
 * HEAPU8 is re-read after every call that may grow memory (growth replaces the
 * buffer). Every method throws ZSweepError and leaves the previous state intact.
 */
import createZSweepModule from '#zsweep-core';
import type { ZSweepModuleOverrides, ZSweepWasmExports } from '#zsweep-core';
import { STATUS_CODES, ZSweepError } from './errors';
import type {
  CameraJSON,
  CoreLoadReport,
  IntegratorName,
  MeshData,
  RenderOptions,
  RenderStats,
  TransferFunctionJSON,
} from './types';
import {
  CAMERA_LAYOUT,
  LOAD_REPORT_LAYOUT,
  OPTION_DEFAULTS,
  STATS_LAYOUT,
  fieldIndex,
  layoutMismatch,
  type CoreLayout,
} from './abi';
import { checkMesh, mergeOptions, parseCamera, parseTransferFunction } from './validate';

export { parseCamera, parseTransferFunction } from './validate';

/** Which WebAssembly build: the single-thread module (dist/wasm) or the pthread
 *  module (dist/wasm-mt: image tiles on Web Workers over shared memory). */
export type ModuleBuild = 'single' | 'pthreads';

/** Where the .wasm comes from. By default it is found next to the glue (browser)
 *  or relative to this module (Node: the repo's dist/wasm, or the installed package's). */
export interface ModuleOptions {
  wasmUrl?: string | URL;
  wasmBinary?: ArrayBuffer | Uint8Array;
  /**
   * 'auto' (default): the pthread module where memory can be shared (a
   * cross-origin isolated page or worker; Node when dist/wasm-mt is present),
   * falling back to the single-thread module if it cannot be loaded; the
   * single-thread module when wasmUrl or wasmBinary is given (they name one
   * build). 'single' / 'pthreads' choose; wasmUrl and wasmBinary must then be of
   * that build (the pthread module's Workers load zsweep_core.worker.js next to wasmUrl).
   */
  build?: 'auto' | ModuleBuild;
}

/** f64 slots of the per-renderer scratch block (stats, report, camera). */
const SCRATCH_F64 = 32;
const STATS = fieldIndex(STATS_LAYOUT);
const REPORT = fieldIndex(LOAD_REPORT_LAYOUT);
const CAMERA = fieldIndex(CAMERA_LAYOUT);
const INTEGRATORS: IntegratorName[] = ['exact', 'paper', 'table'];

/** The core's defaults (OPTION_DEFAULTS, checked against the module's); set on create. */
const DEFAULT_OPTIONS: RenderOptions = {
  width: OPTION_DEFAULTS.width,
  height: OPTION_DEFAULTS.height,
  integrator: INTEGRATORS[OPTION_DEFAULTS.integrator],
  background: [OPTION_DEFAULTS.backgroundR, OPTION_DEFAULTS.backgroundG, OPTION_DEFAULTS.backgroundB],
  initialK: OPTION_DEFAULTS.initialK,
  reuseOrder: Boolean(OPTION_DEFAULTS.reuseOrder),
  threads: OPTION_DEFAULTS.threads,
  skipInvisible: Boolean(OPTION_DEFAULTS.skipInvisible),
};

function isNode(): boolean {
  return (
    typeof process === 'object' &&
    process !== null &&
    typeof process.versions === 'object' &&
    typeof process.versions.node === 'string' &&
    typeof (globalThis as { window?: unknown }).window === 'undefined'
  );
}

/** Node built-ins, imported through a variable so browser bundlers leave them alone. */
async function nodeFs(): Promise<typeof import('node:fs/promises')> {
  const name = 'node:fs/promises';
  return import(/* @vite-ignore */ name);
}

async function nodeReadFile(url: URL): Promise<Uint8Array> {
  const fs = await nodeFs();
  try {
    return new Uint8Array(await fs.readFile(url));
  } catch (e) {
    const code = (e as NodeJS.ErrnoException).code;
    const why = code === 'ENOENT' ? 'no such file' : code === 'EISDIR' ? 'is a directory' : (e as Error).message;
    throw new ZSweepError('INVALID_ARGUMENT', `cannot read the WebAssembly module ${url.href}: ${why}`);
  }
}

async function nodeFileExists(url: URL): Promise<boolean> {
  const fs = await nodeFs();
  try {
    await fs.access(url);
    return true;
  } catch {
    return false;
  }
}

/** Candidate places of the .wasm under Node: next to the glue as package.json
 *  "imports" resolves it (plain Node), else relative to this module in the source
 *  tree (web/core/) or the build (dist/lib/). */
function defaultWasmUrls(build: ModuleBuild = 'single'): URL[] {
  const urls: URL[] = [];
  const dir = build === 'single' ? 'wasm' : 'wasm-mt';
  try {
    const resolveFn = (import.meta as { resolve?: (s: string) => string }).resolve;
    if (typeof resolveFn === 'function') {
      const spec = build === 'single' ? '#zsweep-core' : '#zsweep-core-mt';
      urls.push(new URL(resolveFn(spec).replace(/\.js$/, '.wasm')));
    }
  } catch {
    // not available here (e.g. under a bundler's module runner): use the fixed places
  }
  // Variables, not literals: browser bundlers would otherwise try to bundle these paths.
  for (const rel of [`../../dist/${dir}/zsweep_core.wasm`, `../${dir}/zsweep_core.wasm`]) {
    urls.push(new URL(rel, import.meta.url));
  }
  return urls;
}

/** Under Node: the pthread module's .wasm and its Worker script (.cjs: the
 *  package is "type": "module", and Emscripten's worker is CommonJS), if built. */
async function nodePthreadFiles(): Promise<{ wasm: URL; worker: URL } | null> {
  for (const wasm of defaultWasmUrls('pthreads')) {
    const worker = new URL(wasm.href.replace(/\.wasm$/, '.worker.cjs'));
    if ((await nodeFileExists(wasm)) && (await nodeFileExists(worker))) return { wasm, worker };
  }
  return null;
}

async function nodeWasmBinary(options: ModuleOptions, build: ModuleBuild = 'single'): Promise<Uint8Array> {
  if (options.wasmUrl !== undefined) {
    const s = String(options.wasmUrl);
    if (/^https?:/i.test(s)) {
      const res = await fetch(s);
      if (!res.ok) throw new ZSweepError('INVALID_ARGUMENT', `cannot fetch ${s}: HTTP ${res.status}`);
      return new Uint8Array(await res.arrayBuffer());
    }
    if (/^file:/i.test(s)) return nodeReadFile(new URL(s));
    const urlName = 'node:url';
    const { pathToFileURL } = (await import(/* @vite-ignore */ urlName)) as typeof import('node:url');
    return nodeReadFile(pathToFileURL(s));
  }
  for (const url of defaultWasmUrls(build)) {
    if (await nodeFileExists(url)) return nodeReadFile(url);
  }
  throw new ZSweepError(
    'INTERNAL',
    `zsweep_core.wasm not found (looked at ${defaultWasmUrls(build)
      .map((u) => u.pathname)
      .join(', ')}); run "npm run build:${build === 'single' ? 'wasm' : 'wasm-mt'}"`,
  );
}

/** The module's memory as bytes, current after growth. In the pthread module a
 *  Worker may grow the shared memory, which leaves the glue's HEAPU8 short. */
function heapOf(m: ZSweepWasmExports): Uint8Array {
  const mem = m.wasmMemory;
  if (mem && m.HEAPU8.byteLength !== mem.buffer.byteLength) return new Uint8Array(mem.buffer);
  return m.HEAPU8;
}

/** One module per build and realm. */
const modulePromises = new Map<ModuleBuild, Promise<ZSweepWasmExports>>();
const moduleBuilds = new WeakMap<ZSweepWasmExports, ModuleBuild>();

/** Whether this realm can share WebAssembly memory with Workers. */
function canSharePages(): boolean {
  return (
    typeof SharedArrayBuffer === 'function' && (globalThis as { crossOriginIsolated?: boolean }).crossOriginIsolated === true
  );
}

/** The build 'auto' stands for here; null means "try pthreads, fall back to single". */
async function chooseBuild(options: ModuleOptions): Promise<ModuleBuild | null> {
  const b = options.build ?? 'auto';
  if (b !== 'auto' && b !== 'single' && b !== 'pthreads') {
    throw new ZSweepError('INVALID_ARGUMENT', `build must be 'auto', 'single' or 'pthreads', got ${String(b)}`);
  }
  if (b !== 'auto') return b;
  if (options.wasmUrl !== undefined || options.wasmBinary !== undefined) return 'single';
  if (isNode()) return typeof SharedArrayBuffer === 'function' && (await nodePthreadFiles()) ? null : 'single';
  return canSharePages() ? null : 'single';
}

async function importGlue(build: ModuleBuild): Promise<typeof createZSweepModule> {
  if (build === 'single') return createZSweepModule;
  return (await import('#zsweep-core-mt')).default;
}

async function instantiate(options: ModuleOptions, build: ModuleBuild): Promise<ZSweepWasmExports> {
  const overrides: ZSweepModuleOverrides = {
    // The core prints nothing in normal operation; keep anything it does print visible.
    print: (t) => console.log(t),
    printErr: (t) => console.warn(t),
  };
  if (options.wasmBinary !== undefined) {
    const b = options.wasmBinary;
    if (!(b instanceof ArrayBuffer) && !(b instanceof Uint8Array)) {
      throw new ZSweepError('INVALID_ARGUMENT', 'wasmBinary must be an ArrayBuffer or Uint8Array');
    }
    overrides.wasmBinary = b;
  } else if (isNode()) {
    // The glue cannot read files from an ES module under Node (no __dirname/require).
    overrides.wasmBinary = await nodeWasmBinary(options, build);
  } else if (options.wasmUrl !== undefined) {
    const url = String(options.wasmUrl);
    const worker = new URL('zsweep_core.worker.js', new URL(url, globalThis.location?.href)).href;
    overrides.locateFile = (path) => (path.endsWith('.wasm') ? url : path.endsWith('.worker.js') ? worker : path);
  }
  if (build === 'pthreads' && isNode()) {
    const files = await nodePthreadFiles();
    if (!files) throw new ZSweepError('INTERNAL', 'the pthread module (dist/wasm-mt) is not built; run "npm run build:wasm-mt"');
    const urlName = 'node:url';
    const { fileURLToPath } = (await import(/* @vite-ignore */ urlName)) as typeof import('node:url');
    const workerPath = fileURLToPath(files.worker);
    const wasmLocate = overrides.locateFile;
    overrides.locateFile = (path, dir) => (path.endsWith('.worker.js') ? workerPath : wasmLocate ? wasmLocate(path, dir) : path);
  }
  let m: ZSweepWasmExports;
  try {
    m = await (await importGlue(build))(overrides);
  } catch (e) {
    throw new ZSweepError('INTERNAL', `cannot instantiate the zsweep WebAssembly module: ${(e as Error)?.message ?? e}`);
  }
  const mismatch = moduleLayoutMismatch(m);
  if (mismatch) {
    throw new ZSweepError('INTERNAL', `zsweep_core.wasm does not match this wrapper (${mismatch}); rebuild with "npm run build"`);
  }
  if (build === 'pthreads' && isNode()) {
    // Idle pool Workers must not keep a Node process alive (render() joins its threads).
    for (const w of m.PThread?.unusedWorkers ?? []) w.unref?.();
  }
  moduleBuilds.set(m, build);
  return m;
}

/** The module's layouts against this wrapper's (abi.ts); null when they agree. */
function moduleLayoutMismatch(m: ZSweepWasmExports): string | null {
  if (typeof m._zs_layout_json !== 'function') return `ABI version ${m._zs_abi_version()}, without zs_layout_json`;
  let core: CoreLayout;
  try {
    core = JSON.parse(cString(m, m._zs_layout_json() >>> 0)) as CoreLayout;
  } catch (e) {
    return `its layout is not JSON: ${(e as Error).message}`;
  }
  return layoutMismatch(core);
}

/** The NUL-terminated UTF-8 string at ptr. */
function cString(m: ZSweepWasmExports, ptr: number): string {
  const heap = heapOf(m);
  let end = ptr;
  while (end < heap.length && heap[end] !== 0) end++;
  return new TextDecoder().decode(heap.slice(ptr, end));
}

/** Loads one module per build and realm; later options are ignored once it is loaded. */
function loadBuild(options: ModuleOptions, build: ModuleBuild): Promise<ZSweepWasmExports> {
  let p = modulePromises.get(build);
  if (!p) {
    p = instantiate(options, build);
    modulePromises.set(build, p);
    p.catch(() => {
      if (modulePromises.get(build) === p) modulePromises.delete(build); // a failed load may be retried
    });
  }
  return p;
}

async function loadModule(options: ModuleOptions): Promise<ZSweepWasmExports> {
  const build = await chooseBuild(options);
  if (build) return loadBuild(options, build);
  try {
    return await loadBuild(options, 'pthreads');
  } catch (e) {
    console.warn(`zsweep: the pthread module could not be loaded, using the single-thread one: ${(e as Error)?.message ?? e}`);
    return loadBuild(options, 'single');
  }
}

/** Forgets the cached module m (it trapped), so the next create() loads a fresh one. */
function dropModule(m: ZSweepWasmExports): void {
  const build = moduleBuilds.get(m) ?? 'single';
  modulePromises.delete(build);
}

/** A module that trapped or aborted is unusable; the next create() loads a fresh one. */
const deadModules = new WeakSet<ZSweepWasmExports>();

const registry =
  typeof FinalizationRegistry === 'function'
    ? new FinalizationRegistry<{ m: ZSweepWasmExports; handle: number; scratch: number }>((h) => {
        if (deadModules.has(h.m)) return;
        h.m._free(h.scratch);
        h.m._zs_destroy(h.handle);
      })
    : null;

function statsFrom(v: Float64Array): RenderStats {
  const S = STATS;
  return {
    preprocessMs: v[S.preprocessMs],
    renderMs: v[S.renderMs],
    sortMs: v[S.sortMs],
    orderReused: v[S.orderReused] !== 0,
    facesProjected: v[S.facesProjected],
    intersections: v[S.intersections],
    maxListLength: v[S.maxListLength],
    thresholdDoublings: v[S.thresholdDoublings],
    finalK: v[S.finalK],
    compositingPasses: v[S.compositingPasses],
    cellsKept: v[S.cellsKept],
    cellsTotal: v[S.cellsTotal],
    insertionDepthHistogram: [v[S.insertionDepth0], v[S.insertionDepth1], v[S.insertionDepth2], v[S.insertionDepth3]],
    peakMemoryBytes: v[S.peakMemoryBytes],
    cellsSkippedInvisible: v[S.cellsSkippedInvisible],
    cellsSkippedOffscreen: v[S.cellsSkippedOffscreen],
    facesSkippedInvisible: v[S.facesSkippedInvisible],
    threadsUsed: v[S.threadsUsed],
    collectMs: v[S.collectMs],
    binMs: v[S.binMs],
    tilesMs: v[S.tilesMs],
  };
}

/** Meshes that render as nothing, or as less than their cells, without being invalid. */
export function meshWarnings(r: CoreLoadReport): string[] {
  const out: string[] = [];
  const cellsVolume = r.cellsVolume ?? 0;
  const enclosed = r.enclosedVolume ?? 0;
  if (r.cells > 0 && r.zeroVolumeCells === r.cells) {
    out.push(`every cell (${r.cells}) has zero volume: the image shows only the background`);
  } else if (r.zeroVolumeCells > 0) {
    out.push(`${r.zeroVolumeCells} of ${r.cells} cells have zero volume and add nothing to the image`);
  }
  // Rays are inside between boundary crossings: faces shared by overlapping cells are not boundary.
  // A zero-volume cell has no outward side, so its faces count with either sign: with such
  // cells the enclosed volume says nothing (a flat cell on a good one's face gave 0).
  if (r.zeroVolumeCells === 0 && cellsVolume > 0 && enclosed < 0.99 * cellsVolume) {
    const pct = Math.max(0, (100 * enclosed) / cellsVolume);
    out.push(
      `the mesh's boundary encloses ${pct.toPrecision(3)}% of its cells' volume (${enclosed.toPrecision(6)} of ${cellsVolume.toPrecision(6)}): ` +
        'cells overlap and cancel, and the image shows less than the cells',
    );
  }
  return out;
}

function reportFrom(v: Float64Array): CoreLoadReport {
  const R = REPORT;
  const report: CoreLoadReport = {
    points: v[R.points],
    cells: v[R.cells],
    cellCounts: { tetra: v[R.tetra], pyramid: v[R.pyramids], wedge: v[R.wedges], hexahedron: v[R.hexahedra] },
    invertedCellsReordered: v[R.invertedCellsReordered],
    zeroVolumeCells: v[R.zeroVolumeCells],
    collapsedTrianglesDropped: v[R.collapsedTrianglesDropped],
    triangles: v[R.triangles],
    boundaryTriangles: v[R.boundaryTriangles],
    boundaryVertices: v[R.boundaryVertices],
    cellsKept: v[R.cellsKept],
    preprocessMs: v[R.preprocessMs],
    cellsVolume: v[R.cellsVolume],
    enclosedVolume: v[R.enclosedVolume],
    warnings: [],
  };
  report.warnings = meshWarnings(report);
  return report;
}

/** One owner of one C++ zsweep::Renderer. All methods throw ZSweepError on
 *  failure and leave the previous state intact. */
export class ZSweepRenderer {
  #m: ZSweepWasmExports;
  #handle: number;
  /** SCRATCH_F64 doubles owned by this renderer, so reading stats never allocates. */
  #scratch: number;
  #disposed = false;
  #options: RenderOptions = { ...DEFAULT_OPTIONS, background: [...DEFAULT_OPTIONS.background] };
  #width = 0;
  #height = 0;
  #rendered = false;
  #token = {};

  private constructor(m: ZSweepWasmExports, handle: number, scratch: number) {
    this.#m = m;
    this.#handle = handle;
    this.#scratch = scratch;
    registry?.register(this, { m, handle, scratch }, this.#token);
  }

  /** Loads the module (once per realm) and creates a renderer with the core's default options. */
  static async create(options: ModuleOptions = {}): Promise<ZSweepRenderer> {
    if (typeof options !== 'object' || options === null) {
      throw new ZSweepError('INVALID_ARGUMENT', 'create options must be an object');
    }
    let m = await loadModule(options);
    if (deadModules.has(m)) {
      dropModule(m);
      m = await loadModule(options);
    }
    const handle = m._zs_create() >>> 0;
    if (!handle) throw new ZSweepError('OUT_OF_MEMORY', 'cannot create a renderer: out of WebAssembly memory');
    const scratch = m._malloc(SCRATCH_F64 * 8) >>> 0;
    if (!scratch) {
      m._zs_destroy(handle);
      throw new ZSweepError('OUT_OF_MEMORY', 'cannot create a renderer: out of WebAssembly memory');
    }
    const r = new ZSweepRenderer(m, handle, scratch);
    r.#applyOptions(r.#options);
    return r;
  }

  /** The WebAssembly build this renderer runs in. */
  get build(): ModuleBuild {
    return moduleBuilds.get(this.#m) ?? 'single';
  }

  /** Most threads a render can use here (options.threads beyond it are capped): 1 in the
   *  single-thread module, the calling thread plus the pool of Workers in the pthread one. */
  get maxThreads(): number {
    return typeof this.#m._zs_max_threads === 'function' ? this.#m._zs_max_threads() : 1;
  }

  /** Bytes of WebAssembly memory the module holds now (shared by its renderers). Memory
   *  never shrinks, so after a render this is the module's peak. */
  get memoryBytes(): number {
    return heapOf(this.#m).byteLength;
  }

  /** Width of the last rendered image in pixels (0 before the first render). */
  get width(): number {
    return this.#width;
  }

  /** Height of the last rendered image in pixels (0 before the first render). */
  get height(): number {
    return this.#height;
  }

  /** The options the next render uses (a copy). */
  get options(): RenderOptions {
    return { ...this.#options, background: [...this.#options.background] };
  }

  /** Replaces the mesh; returns the core's report of its preprocessing. */
  setMesh(mesh: MeshData): CoreLoadReport {
    this.#live();
    checkMesh(mesh);
    const m = this.#m;
    const arrays = [mesh.points, mesh.scalars, mesh.cellTypes, mesh.connectivity];
    const ptrs: number[] = [];
    try {
      for (const a of arrays) {
        const p = m._malloc(Math.max(a.byteLength, 8)) >>> 0;
        if (!p)
          throw new ZSweepError('OUT_OF_MEMORY', `out of WebAssembly memory copying a mesh of ${mesh.scalars.length} points`);
        ptrs.push(p);
      }
      const heap = heapOf(m); // after the mallocs, which may have grown memory
      arrays.forEach((a, i) => heap.set(new Uint8Array(a.buffer, a.byteOffset, a.byteLength), ptrs[i]));
      const status = this.#call(() =>
        m._zs_set_mesh(
          this.#handle,
          ptrs[0],
          ptrs[1],
          mesh.scalars.length,
          ptrs[2],
          mesh.cellTypes.length,
          ptrs[3],
          mesh.connectivity.length,
          this.#scratch,
        ),
      );
      this.#check(status);
      return reportFrom(this.#readScratch(LOAD_REPORT_LAYOUT.length));
    } finally {
      if (!deadModules.has(m)) for (const p of ptrs) m._free(p);
    }
  }

  /** The core's report of the current mesh (zeros before the first setMesh). */
  loadReport(): CoreLoadReport {
    this.#live();
    this.#m._zs_get_load_report(this.#handle, this.#scratch);
    return reportFrom(this.#readScratch(LOAD_REPORT_LAYOUT.length));
  }

  /** Validates the JSON shape (parseTransferFunction) and hands it to the core. */
  setTransferFunction(tf: TransferFunctionJSON): void {
    this.#live();
    const clean = parseTransferFunction(tf);
    const m = this.#m;
    const n = clean.points.length;
    const p = m._malloc(n * 5 * 8) >>> 0;
    if (!p) throw new ZSweepError('OUT_OF_MEMORY', 'out of WebAssembly memory copying the transfer function');
    try {
      const flat = new Float64Array(n * 5);
      clean.points.forEach((q, i) => flat.set(q, i * 5));
      heapOf(m).set(new Uint8Array(flat.buffer), p);
      this.#check(this.#call(() => m._zs_set_transfer_function(this.#handle, p, n, clean.scale ?? 1)));
    } finally {
      if (!deadModules.has(m)) m._free(p);
    }
  }

  /** Validates the JSON shape (parseCamera) and hands it to the core. */
  setCamera(camera: CameraJSON): void {
    this.#live();
    const c = parseCamera(camera);
    const v = new Float64Array(CAMERA_LAYOUT.length);
    const C = CAMERA;
    [v[C.eyeX], v[C.eyeY], v[C.eyeZ]] = c.eye;
    [v[C.targetX], v[C.targetY], v[C.targetZ]] = c.target;
    [v[C.upX], v[C.upY], v[C.upZ]] = c.up;
    v[C.projection] = c.projection === 'orthographic' ? 0 : 1;
    v[C.height] = c.projection === 'orthographic' ? c.height : 2;
    v[C.fovy] = c.projection === 'perspective' ? c.fovy : 30;
    heapOf(this.#m).set(new Uint8Array(v.buffer), this.#scratch);
    this.#check(this.#call(() => this.#m._zs_set_camera(this.#handle, this.#scratch)));
  }

  /** Changes some options; the others keep their current values. */
  setOptions(options: Partial<RenderOptions>): void {
    this.#live();
    const merged = mergeOptions(this.#options, options);
    this.#applyOptions(merged);
  }

  /** Renders with the current mesh, transfer function, camera and options. */
  render(): RenderStats {
    this.#live();
    this.#check(this.#call(() => this.#m._zs_render(this.#handle)));
    const m = this.#m;
    this.#width = m._zs_width(this.#handle);
    this.#height = m._zs_height(this.#handle);
    this.#rendered = true;
    m._zs_get_stats(this.#handle, this.#scratch);
    return statsFrom(this.#readScratch(STATS_LAYOUT.length));
  }

  /** RGBA8 of the last render, row 0 at the top. A fresh copy (safe to transfer). */
  readPixels(): Uint8ClampedArray {
    const ptr = this.#framebuffer(() => this.#m._zs_rgba8(this.#handle));
    const n = this.#width * this.#height * 4;
    return new Uint8ClampedArray(heapOf(this.#m).slice(ptr, ptr + n).buffer);
  }

  /** Float RGBA of the last render before quantisation (alpha = 1 - transmittance); a copy. */
  readFloatPixels(): Float32Array {
    const ptr = this.#framebuffer(() => this.#m._zs_rgba_float(this.#handle));
    const n = this.#width * this.#height * 4;
    return new Float32Array(heapOf(this.#m).slice(ptr, ptr + n * 4).buffer);
  }

  /** Frees the C++ renderer; further calls throw. Calling it twice is harmless. */
  dispose(): void {
    if (this.#disposed) return;
    this.#disposed = true;
    registry?.unregister(this.#token);
    if (deadModules.has(this.#m)) return;
    this.#m._free(this.#scratch);
    this.#m._zs_destroy(this.#handle);
  }

  #applyOptions(o: RenderOptions): void {
    const status = this.#call(() =>
      this.#m._zs_set_options(
        this.#handle,
        o.width,
        o.height,
        INTEGRATORS.indexOf(o.integrator),
        o.background[0],
        o.background[1],
        o.background[2],
        o.initialK,
        o.reuseOrder ? 1 : 0,
        o.threads ?? 1,
        o.skipInvisible === false ? 0 : 1,
        o.memoryBudgetBytes ?? 0,
      ),
    );
    this.#check(status);
    this.#options = o;
  }

  #framebuffer(get: () => number): number {
    this.#live();
    if (!this.#rendered) throw new ZSweepError('NO_MESH', 'nothing rendered yet: call render() first');
    const ptr = get() >>> 0;
    if (!ptr) throw new ZSweepError('INTERNAL', 'the core has no framebuffer after a successful render');
    return ptr;
  }

  #readScratch(n: number): Float64Array {
    return new Float64Array(heapOf(this.#m).slice(this.#scratch, this.#scratch + n * 8).buffer);
  }

  #live(): void {
    if (this.#disposed) throw new ZSweepError('INVALID_ARGUMENT', 'this ZSweepRenderer has been disposed');
    if (deadModules.has(this.#m)) {
      throw new ZSweepError('INTERNAL', 'the WebAssembly module aborted earlier; create a new ZSweepRenderer');
    }
  }

  /** Runs one WASM call; a trap or abort kills the module for every renderer in it. */
  #call<T>(f: () => T): T {
    try {
      return f();
    } catch (e) {
      if (e instanceof ZSweepError) throw e;
      deadModules.add(this.#m);
      dropModule(this.#m);
      const msg = e instanceof Error ? e.message : String(e);
      const oom = /memory|allocat/i.test(msg);
      throw new ZSweepError(oom ? 'OUT_OF_MEMORY' : 'INTERNAL', `WebAssembly module aborted: ${msg}`);
    }
  }

  #check(status: number): void {
    if (status === 0) return;
    const code = STATUS_CODES[status] ?? 'INTERNAL';
    const m = this.#m;
    const ptr = m._zs_last_error_message(this.#handle) >>> 0;
    const msg = ptr ? cString(m, ptr) : '';
    throw new ZSweepError(code, msg || `zsweep core returned status ${status}`);
  }
}

/** Loads the WASM module ahead of the first create() (e.g. while a file is being read). */
export async function preloadModule(options: ModuleOptions = {}): Promise<void> {
  await loadModule(options);
}
