/// <reference lib="webworker" />
/** The viewer's worker: owns the WASM renderer, parses files with the loaders, and
 *  draws frames onto the transferred OffscreenCanvas (or sends the pixels back). */
import { ZSweepRenderer } from '../core/renderer';
import { openMesh, type MeshFormat, type ReadRelated } from '../loaders';
import { displayRange } from '../core/defaults';
import { ZSweepError, type ZSweepErrorCode } from '../core/errors';
import type { CoreOptions, FromWorker, LoadReport, RenderReply, SerializedError, ToWorker, WorkerLoadOptions } from './protocol';
import { histogram } from './histogram';
import { responseProblem } from './files';

declare const self: DedicatedWorkerGlobalScope;

let renderer: ZSweepRenderer | null = null;
let ctx: OffscreenCanvasRenderingContext2D | null = null;
let canvas: OffscreenCanvas | null = null;
let scratch: OffscreenCanvas | null = null;
/** The last full-resolution frame (only kept when this worker draws onto the canvas). */
let lastFull: { width: number; height: number; pixels: Uint8ClampedArray } | null = null;

/** A main file and how to read the files it names. */
interface OpenedFile {
  main: Uint8Array;
  fileName: string;
  format?: MeshFormat;
  read: ReadRelated;
  /** Forgets the files read before, except these (the ones of the mesh shown). */
  keepOnly(paths: ReadonlySet<string>): void;
}
/** The file last loaded, kept to read another time step or scalar of it. */
let opened: OpenedFile | null = null;
/** The mesh shown before the last load (its file and read options): 'revert' reads it again
 *  when the viewer refuses the new mesh's camera or transfer function. Only the file is kept,
 *  not the parsed mesh, so memory holds one mesh. */
interface Shown {
  source: OpenedFile;
  opts: WorkerLoadOptions;
}
let shown: Shown | null = null;
let previous: Shown | null = null;

function openedFile(src: NonNullable<Extract<ToWorker, { type: 'load' }>['source']>): OpenedFile {
  const { files, url } = src;
  const fetchRelative = async (path: string): Promise<Uint8Array> => {
    if (files) {
      const blob = files.get(path);
      if (!blob) throw new Error('it is not among the files given (drop or open the folder that holds it)');
      return new Uint8Array(await blob.arrayBuffer());
    }
    if (!url) throw new Error('the file was given alone: drop or open it with the files it names, or load it from a URL');
    const target = new URL(path, url);
    let res: Response;
    try {
      res = await fetch(target);
    } catch (err) {
      throw new Error(`cannot fetch ${target.href}: ${(err as Error).message}`);
    }
    const problem = responseProblem(res);
    if (problem) throw new Error(`${target.href}: ${problem}`);
    return new Uint8Array(await res.arrayBuffer());
  };
  // The files of the mesh shown are kept, so another scalar or cell conversion reads none
  // again; another time step reads its own (and only its own stay: memory is one step's).
  const cache = new Map<string, Promise<Uint8Array>>();
  const read: ReadRelated = (path) => {
    let p = cache.get(path);
    if (!p) {
      p = fetchRelative(path);
      p.catch(() => cache.delete(path));
      cache.set(path, p);
    }
    return p;
  };
  const keepOnly = (paths: ReadonlySet<string>) => {
    for (const path of cache.keys()) if (!paths.has(path)) cache.delete(path);
  };
  return { main: new Uint8Array(src.buffer), fileName: src.fileName, format: src.format, read, keepOnly };
}

function post(msg: FromWorker, transfer: Transferable[] = []): void {
  self.postMessage(msg, transfer);
}

function serialize(err: unknown, fallback: ZSweepErrorCode): SerializedError {
  if (err instanceof ZSweepError) return { code: err.code, message: err.message };
  const message = err instanceof Error ? err.message : String(err);
  return { code: fallback, message };
}

function need(): ZSweepRenderer {
  if (!renderer) throw new ZSweepError('INTERNAL', 'the viewer worker is not initialised');
  return renderer;
}

function draw(pixels: Uint8ClampedArray, width: number, height: number, dw: number, dh: number): void {
  if (!ctx || !canvas) return;
  if (canvas.width !== dw || canvas.height !== dh) {
    canvas.width = dw;
    canvas.height = dh;
  }
  const image = new ImageData(pixels as Uint8ClampedArray<ArrayBuffer>, width, height);
  if (width === dw && height === dh) {
    ctx.putImageData(image, 0, 0);
    return;
  }
  // A reduced frame: upscale it with smoothing so the drag preview is not blocky.
  if (!scratch) scratch = new OffscreenCanvas(width, height);
  if (scratch.width !== width || scratch.height !== height) {
    scratch.width = width;
    scratch.height = height;
  }
  scratch.getContext('2d')!.putImageData(image, 0, 0);
  ctx.imageSmoothingEnabled = true;
  ctx.imageSmoothingQuality = 'high';
  ctx.drawImage(scratch, 0, 0, dw, dh);
}

// Threads 0 (or more than available) means as many as the module's pool and
// the machine allow; the single-thread module allows one.
function coreOptions(r: ZSweepRenderer, o: Partial<CoreOptions>): Partial<CoreOptions> {
  if (o.threads === undefined) return o;
  const cores = typeof navigator !== 'undefined' && navigator.hardwareConcurrency ? navigator.hardwareConcurrency : 1;
  const limit = Math.max(1, Math.min(r.maxThreads, cores));
  return { ...o, threads: o.threads >= 1 ? Math.min(o.threads, limit) : limit };
}

/** Reads `source` with `opts` and gives the mesh to the renderer; on success it is the file shown. */
async function show(
  r: ZSweepRenderer,
  source: OpenedFile,
  opts: WorkerLoadOptions,
  progress: (phase: 'parse' | 'preprocess', fraction: number) => void,
): Promise<LoadReport> {
  progress('parse', 0);
  const t0 = performance.now();
  // The report counts the bytes of every file this mesh was read from.
  let bytes = source.main.byteLength;
  const used = new Set<string>();
  const read: ReadRelated = (path) => {
    used.add(path);
    return source.read(path).then((b) => ((bytes += b.byteLength), b));
  };
  let mesh;
  try {
    mesh = await openMesh(source.main, read, { fileName: source.fileName, format: source.format, ...opts });
  } catch (err) {
    // Name the file; anything a loader throws that is not a ZSweepError is still a file it could not read.
    const e = serialize(err, 'PARSE_ERROR');
    throw new ZSweepError(e.code, e.message.includes(source.fileName) ? e.message : `${source.fileName}: ${e.message}`);
  }
  const parseMs = performance.now() - t0;
  progress('parse', 1);
  progress('preprocess', 0);
  const t1 = performance.now();
  let core;
  try {
    core = r.setMesh(mesh);
  } catch (err) {
    const e = serialize(err, 'INTERNAL');
    throw new ZSweepError(e.code, `${source.fileName}: ${e.message}`);
  }
  const preprocessMs = performance.now() - t1;
  progress('preprocess', 1);
  // The file shown is the one read again for another step or scalar.
  opened = source;
  source.keepOnly(used);
  lastFull = null;
  return {
    fileName: source.fileName,
    bytes,
    mesh: mesh.report,
    core,
    bounds: mesh.bounds,
    scalarRange: mesh.scalarRange,
    histogram: histogram(mesh.scalars, displayRange(mesh.scalarRange)),
    parseMs,
    preprocessMs,
  };
}

async function handle(msg: ToWorker): Promise<void> {
  const reply = (value?: unknown, transfer: Transferable[] = []) =>
    post({ type: 'reply', id: msg.id, ok: true, value }, transfer);
  switch (msg.type) {
    case 'init': {
      renderer = await ZSweepRenderer.create(msg.wasmUrl ? { wasmUrl: msg.wasmUrl } : undefined);
      renderer.setOptions(coreOptions(renderer, msg.options));
      if (msg.canvas) {
        canvas = msg.canvas;
        ctx = canvas.getContext('2d', { alpha: false });
      }
      reply();
      return;
    }
    case 'load': {
      const source = msg.source ? openedFile(msg.source) : opened;
      if (!source) throw new ZSweepError('NO_MESH', 'no mesh loaded: nothing to read again');
      const progress = (phase: 'parse' | 'preprocess', fraction: number) =>
        post({ type: 'progress', id: msg.id, phase, fraction });
      const opts = { scalar: msg.scalar, higherOrder: msg.higherOrder, timeStep: msg.timeStep };
      const report = await show(need(), source, opts, progress);
      previous = shown;
      shown = { source, opts: { ...opts, timeStep: report.mesh.timeStep ?? msg.timeStep } };
      reply(report);
      return;
    }
    case 'revert': {
      // Back to the mesh shown before the last load; with none before, to no mesh known.
      const back = previous;
      previous = null;
      shown = back;
      opened = back?.source ?? null;
      if (back) await show(need(), back.source, back.opts, () => {});
      reply();
      return;
    }
    case 'tf':
      need().setTransferFunction(msg.tf);
      reply();
      return;
    case 'camera':
      need().setCamera(msg.camera);
      reply();
      return;
    case 'options':
      need().setOptions(coreOptions(need(), msg.options));
      reply();
      return;
    case 'render': {
      const r = need();
      const t0 = performance.now();
      r.setOptions({ width: msg.width, height: msg.height });
      const stats = r.render();
      const pixels = r.readPixels();
      // The colour already has the background composited in (contract); show it opaque.
      for (let i = 3; i < pixels.length; i += 4) pixels[i] = 255;
      const full = msg.width === msg.displayWidth && msg.height === msg.displayHeight;
      if (ctx) {
        draw(pixels, msg.width, msg.height, msg.displayWidth, msg.displayHeight);
        if (full) lastFull = { width: msg.width, height: msg.height, pixels };
        const value: RenderReply = { stats, width: msg.width, height: msg.height, frameMs: performance.now() - t0 };
        reply(value);
      } else {
        const value: RenderReply = { stats, width: msg.width, height: msg.height, pixels, frameMs: performance.now() - t0 };
        reply(value, [pixels.buffer]);
      }
      return;
    }
    case 'pixels': {
      if (!lastFull) throw new ZSweepError('NO_MESH', 'no full-resolution frame has been rendered yet');
      const copy = lastFull.pixels.slice();
      reply({ width: lastFull.width, height: lastFull.height, pixels: copy }, [copy.buffer]);
      return;
    }
    case 'dispose':
      renderer?.dispose();
      renderer = null;
      opened = null;
      shown = previous = null;
      reply();
      self.close();
      return;
  }
}

// One message at a time, in order: a load or render must finish before the next
// command touches the renderer.
let chain: Promise<void> = Promise.resolve();
self.onmessage = (event: MessageEvent<ToWorker>) => {
  const msg = event.data;
  chain = chain.then(() =>
    handle(msg).catch((err) => {
      post({ type: 'reply', id: msg.id, ok: false, error: serialize(err, msg.type === 'load' ? 'PARSE_ERROR' : 'INTERNAL') });
    }),
  );
};
