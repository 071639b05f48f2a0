/** The zsweep viewer: one owner object per canvas. The WASM renderer lives in a Web
 *  Worker; this side keeps the accepted state (mesh report, transfer function, camera),
 *  schedules frames (latest request wins) and turns worker replies into promises and events. */
import { OPTION_DEFAULTS } from '../core/abi';
import { ZSweepError } from '../core/errors';
import { parseCamera, parseTransferFunction } from '../core/validate';
import type { CameraJSON, IntegratorName, RenderStats, TransferFunctionJSON } from '../core/types';
import { frameBounds, type FrameOptions } from './camera';
import { defaultTransferFunction } from './defaults';
import { InteractionController } from './interaction';
import { pathOfFile, relatedFiles, responseProblem } from './files';
import type { MeshFormat } from '../loaders';
import type {
  CoreOptions,
  FromWorker,
  LoadReport,
  Phase,
  RenderReply,
  SerializedError,
  ToWorker,
  WorkerLoadOptions,
} from './protocol';

export type { LoadReport, Phase } from './protocol';

export interface ViewerOptions {
  /** Image size in pixels; defaults to the canvas's width and height attributes. */
  width?: number;
  height?: number;
  integrator?: IntegratorName;
  background?: [number, number, number];
  initialK?: number;
  /** Start each frame's vertex sort from the previous order (default true). */
  reuseOrder?: boolean;
  /**
   * Threads rendering image tiles (default 0: as many as the pthread module
   * and navigator.hardwareConcurrency allow; 1 where the page is not
   * cross-origin isolated, which loads the single-thread module).
   */
  threads?: number;
  /** Mouse, touch and keyboard controls on the canvas (default true). */
  interactive?: boolean;
  /** Linear scale of the image while the user drags (default 0.5: a quarter of the pixels). */
  interactionScale?: number;
  /** Idle time after a wheel or key move before the full-resolution frame (default 150 ms). */
  refineDelayMs?: number;
  /** Render on every state change (load, transfer function, camera; default true). */
  autoRender?: boolean;
  /** Draw from the worker through transferControlToOffscreen when the browser has it (default true). */
  offscreen?: boolean;
  /** Where the .wasm is, when not next to the bundled core. */
  wasmUrl?: string | URL;
}

/** How the file is read; reload() changes these for the file shown. */
export interface ReadOptions {
  /** Label of the scalar to render ("p", "U (Magnitude)", "U (X)"; report.mesh.availableScalars); default the loaders' choice. */
  scalar?: string;
  /** Quadratic and higher-order cells: 'subdivide' (default) at their nodes, or 'corners' only. */
  higherOrder?: 'subdivide' | 'corners';
  /** @deprecated higherOrder: 'corners'. */
  linearizeQuadratic?: boolean;
  /** The time step to read (report.mesh.timeSteps), of a .pvd or a Gmsh file with several. */
  timeStep?: number;
}

export interface LoadOptions extends ReadOptions {
  /** A key of FORMATS ('vtu', 'pvd', 'msh', ...); otherwise taken from the file name, else from the first bytes. */
  format?: MeshFormat;
  fileName?: string;
  /**
   * The files a collection (.pvtu, .vtm, .pvd, ...) may name, when the source is one of a
   * drop or a folder: Files by their webkitRelativePath (else their name), or a Map keyed by
   * path relative to the source's folder. Without it, the files named by a source given as a
   * URL are fetched relative to that URL.
   */
  files?: readonly File[] | ReadonlyMap<string, Blob>;
  /** Keep the current camera instead of framing the new mesh. */
  keepCamera?: boolean;
  /** The camera for the new mesh (instead of framing it); checked before anything is read. */
  camera?: CameraJSON;
  /** The transfer function for the new mesh; checked before anything is read. */
  transferFunction?: TransferFunctionJSON;
  /** Replace the transfer function with a default one for the new scalar range. */
  resetTransferFunction?: boolean;
}

export interface RenderResult {
  stats: RenderStats;
  width: number;
  height: number;
  /** True for the reduced-resolution frames drawn while the user drags. */
  reduced: boolean;
  /** Wall time from sending the request to the frame being drawn. */
  frameMs: number;
  /** Worker time for render, readback and drawing. */
  workerMs: number;
  /** Counts the frames drawn by this viewer, from 1. */
  frame: number;
}

export interface ProgressDetail {
  phase: Phase;
  fraction: number;
}

export interface ViewerEventMap {
  progress: CustomEvent<ProgressDetail>;
  render: CustomEvent<RenderResult>;
  load: CustomEvent<LoadReport>;
  error: CustomEvent<ZSweepError>;
}

interface Pending {
  resolve: (value: unknown) => void;
  reject: (err: ZSweepError) => void;
  onProgress?: (phase: Phase, fraction: number) => void;
}

interface FrameWaiter {
  needFull: boolean;
  resolve: (r: RenderResult) => void;
  reject: (err: ZSweepError) => void;
}

const toError = (e: SerializedError) => new ZSweepError(e.code, e.message);

export class Viewer extends EventTarget {
  readonly canvas: HTMLCanvasElement;
  private readonly worker: Worker;
  private readonly options: Required<Pick<ViewerOptions, 'interactionScale' | 'refineDelayMs' | 'autoRender'>>;
  private readonly ready: Promise<unknown>;
  private readonly pending = new Map<number, Pending>();
  private nextId = 1;
  private disposed = false;
  /** Why the worker died, for every later call. */
  private failure: ZSweepError | null = null;
  /** Null when the worker draws onto the canvas itself. */
  private readonly ctx: CanvasRenderingContext2D | null;
  private lastFullImage: ImageData | null = null;
  private scratch: HTMLCanvasElement | null = null;
  private controller: InteractionController | null = null;
  private displayWidth: number;
  private displayHeight: number;

  private state: { report: LoadReport | null; tf: TransferFunctionJSON | null; camera: CameraJSON | null } = {
    report: null,
    tf: null,
    camera: null,
  };
  /** How the mesh shown was read, for reload(). */
  private readOpts: WorkerLoadOptions = {};
  private lastResult: RenderResult | null = null;
  private frameCount = 0;

  // Frame scheduling: at most one frame in flight and one wanted; a newer request
  // replaces the wanted one (its waiters are served by the newer frame).
  private inFlight = false;
  private wanted: { reduced: boolean } | null = null;
  private waiters: FrameWaiter[] = [];

  constructor(canvas: HTMLCanvasElement, options: ViewerOptions = {}) {
    super();
    this.canvas = canvas;
    this.options = {
      interactionScale: options.interactionScale ?? 0.5,
      refineDelayMs: options.refineDelayMs ?? 150,
      autoRender: options.autoRender ?? true,
    };
    this.displayWidth = Math.max(1, Math.round(options.width ?? canvas.width));
    this.displayHeight = Math.max(1, Math.round(options.height ?? canvas.height));
    canvas.width = this.displayWidth;
    canvas.height = this.displayHeight;

    this.worker = new Worker(new URL('./worker.ts', import.meta.url), { type: 'module', name: 'zsweep-viewer' });
    this.worker.onmessage = (e: MessageEvent<FromWorker>) => this.onWorkerMessage(e.data);
    this.worker.onerror = (e: ErrorEvent) =>
      this.fail(
        new ZSweepError(
          'INTERNAL',
          // A worker script that cannot load (404, MIME type, CSP) gives an error without a message.
          e.message ? `viewer worker failed: ${e.message}` : 'viewer worker failed to start (could its script not be loaded?)',
        ),
      );
    this.worker.onmessageerror = () => this.fail(new ZSweepError('INTERNAL', 'viewer worker sent an unreadable message'));

    const coreOptions: CoreOptions = {
      integrator: options.integrator ?? 'exact',
      background: options.background ?? [0, 0, 0],
      initialK: options.initialK ?? OPTION_DEFAULTS.initialK,
      reuseOrder: options.reuseOrder ?? OPTION_DEFAULTS.reuseOrder === 1,
      threads: options.threads ?? 0,
    };
    const useOffscreen = (options.offscreen ?? true) && typeof canvas.transferControlToOffscreen === 'function';
    let offscreen: OffscreenCanvas | undefined;
    if (useOffscreen) {
      offscreen = canvas.transferControlToOffscreen();
      this.ctx = null;
    } else {
      this.ctx = canvas.getContext('2d', { alpha: false });
    }
    const wasmUrl = options.wasmUrl === undefined ? undefined : String(options.wasmUrl);
    this.ready = this.call(
      { type: 'init', id: 0, canvas: offscreen, wasmUrl, options: coreOptions },
      offscreen ? [offscreen] : [],
    );
    // A failed start is reported once through 'error'; every later call rejects with it.
    this.ready.catch((err: ZSweepError) => {
      this.failure ??= err;
      this.emit('error', err);
    });

    if (options.interactive ?? true) {
      this.controller = new InteractionController(canvas, {
        camera: () => this.state.camera,
        imageHeight: () => canvas.clientHeight || this.displayHeight,
        move: (camera) => this.interactiveCamera(camera, true),
        end: () => this.requestFrame(false),
        reset: () => {
          if (this.state.report) this.interactiveCamera(this.framedCamera(), false);
        },
        refineDelayMs: this.options.refineDelayMs,
      });
    }
  }

  /** Whether frames are drawn by the worker onto a transferred OffscreenCanvas. */
  get usesOffscreenCanvas(): boolean {
    return this.ctx === null;
  }
  get loadReport(): LoadReport | null {
    return this.state.report;
  }
  get transferFunction(): TransferFunctionJSON | null {
    return this.state.tf && structuredClone(this.state.tf);
  }
  get camera(): CameraJSON | null {
    return this.state.camera && structuredClone(this.state.camera);
  }
  get lastRender(): RenderResult | null {
    return this.lastResult;
  }
  get width(): number {
    return this.displayWidth;
  }
  get height(): number {
    return this.displayHeight;
  }

  /** Typed addEventListener that returns its own remover. */
  on<K extends keyof ViewerEventMap>(type: K, listener: (event: ViewerEventMap[K]) => void): () => void {
    const l = listener as EventListener;
    this.addEventListener(type, l);
    return () => this.removeEventListener(type, l);
  }

  /** Reads the file (a File, a URL, or bytes: an ArrayBuffer is transferred to the worker and
   *  detached), parses it in the worker and hands it to the renderer. On failure the previous
   *  mesh, transfer function, camera and image stay. */
  async load(source: MeshSource, opts: LoadOptions = {}): Promise<LoadReport> {
    try {
      this.alive();
      // Checked first so a bad camera or TF cannot leave a new mesh with the old ones.
      const camera = opts.camera && parseCamera(opts.camera);
      const tf = opts.transferFunction && parseTransferFunction(opts.transferFunction);
      await this.ready;
      const fileName = opts.fileName ?? defaultName(source);
      this.emit('progress', { phase: 'read', fraction: 0 });
      const buffer = await readBytes(source, (f) => this.emit('progress', { phase: 'read', fraction: f }));
      this.emit('progress', { phase: 'read', fraction: 1 });
      const url = typeof source === 'string' || source instanceof URL ? absoluteUrl(source) : undefined;
      const msg: ToWorker = {
        type: 'load',
        id: 0,
        source: { buffer, fileName, url, files: opts.files && filesMap(source, opts.files), format: opts.format },
        ...readOptions(opts),
      };
      return await this.accept(msg, [buffer], { ...opts, camera, transferFunction: tf });
    } catch (err) {
      throw this.report(err);
    }
  }

  /** Reads the file shown again (with the files it names) with other read options, e.g. another
   *  time step or scalar; the options not given stay as they were. Keeps the camera and the
   *  transfer function unless opts say otherwise. On failure everything shown stays. */
  async reload(opts: ReadOptions & Pick<LoadOptions, 'keepCamera' | 'resetTransferFunction'> = {}): Promise<LoadReport> {
    try {
      this.alive();
      await this.ready;
      if (!this.state.report) throw new ZSweepError('NO_MESH', 'no mesh loaded: nothing to read again');
      const msg: ToWorker = { type: 'load', id: 0, ...this.readOpts, ...readOptions(opts) };
      return await this.accept(msg, [], { keepCamera: true, ...opts });
    } catch (err) {
      throw this.report(err);
    }
  }

  /** Reads another time step (an index of report.mesh.timeSteps) of the file shown, keeping the camera and transfer function. */
  setTimeStep(index: number): Promise<LoadReport> {
    return this.reload({ timeStep: index });
  }

  /** Loads in the worker, then gives the new mesh its camera and transfer function. */
  private async accept(msg: ToWorker & { type: 'load' }, transfer: Transferable[], opts: LoadOptions): Promise<LoadReport> {
    const report = (await this.call(msg, transfer, (phase, fraction) =>
      this.emit('progress', { phase, fraction }),
    )) as LoadReport;
    const before = { report: this.state.report, readOpts: this.readOpts, camera: this.state.camera };
    this.state.report = report;
    this.readOpts = { scalar: msg.scalar, higherOrder: msg.higherOrder, timeStep: report.mesh.timeStep ?? msg.timeStep };
    try {
      // The new mesh needs a camera and a transfer function before it can be drawn.
      if (opts.camera) await this.setCameraState(opts.camera);
      else if (!opts.keepCamera || !this.state.camera) await this.setCameraState(this.framedCamera());
      if (opts.transferFunction) await this.setTransferState(opts.transferFunction);
      else if (opts.resetTransferFunction || !this.state.tf) {
        await this.setTransferState(defaultTransferFunction(report.scalarRange, report.bounds));
      }
    } catch (err) {
      // The worker holds the new mesh already: back to the one before, so that the viewer is
      // never half-loaded (a new mesh with the old camera, or one with no camera at all).
      // If even that fails (the file before cannot be read again), the viewer shows no mesh.
      const back = await this.call({ type: 'revert', id: 0 }).then(
        () => before,
        () => ({ report: null, readOpts: {}, camera: null }),
      );
      this.state.report = back.report;
      this.readOpts = back.readOpts;
      if (back.camera && back.camera !== this.state.camera) await this.setCameraState(back.camera);
      throw err;
    }
    this.emit('load', report);
    this.autoFrame();
    return report;
  }

  /** Sets the transfer function (the contract's JSON); on failure the previous one stays.
   *  `preview` (while a widget is dragged) makes the automatic frame a reduced one. */
  async setTransferFunction(tf: TransferFunctionJSON, opts: { preview?: boolean } = {}): Promise<void> {
    try {
      this.alive();
      await this.ready;
      await this.setTransferState(tf);
      this.autoFrame(opts.preview ?? false);
    } catch (err) {
      throw this.report(err);
    }
  }

  /** Sets the camera (the contract's JSON); on failure the previous one stays. */
  async setCamera(camera: CameraJSON): Promise<void> {
    try {
      this.alive();
      await this.ready;
      await this.setCameraState(camera);
      this.autoFrame();
    } catch (err) {
      throw this.report(err);
    }
  }

  /** Frames the mesh bounds (default direction, perspective 30 degrees unless given). */
  async resetCamera(opts: Omit<FrameOptions, 'aspect'> = {}): Promise<void> {
    if (!this.state.report) throw this.report(new ZSweepError('NO_MESH', 'no mesh loaded: nothing to frame'));
    await this.setCamera(this.framedCamera(opts));
  }

  /** Integrator, background, K and order reuse for the following frames. */
  async setOptions(options: Partial<CoreOptions>): Promise<void> {
    try {
      this.alive();
      await this.ready;
      await this.call({ type: 'options', id: 0, options });
      this.autoFrame();
    } catch (err) {
      throw this.report(err);
    }
  }

  /** Changes the image size. The canvas backing size follows with the first frame drawn at
   *  the new size (resizing a canvas clears it): until then, and if that frame fails (say
   *  for memory), the canvas keeps showing the last frame. */
  setSize(width: number, height: number): void {
    this.displayWidth = Math.max(1, Math.round(width));
    this.displayHeight = Math.max(1, Math.round(height));
    this.autoFrame();
  }

  /** Renders the current state; resolves when that frame is on the canvas. A request made
   *  while another frame is being computed waits, merged with any later requests into one
   *  frame (latest wins). `preview` accepts a reduced-resolution frame (as while dragging). */
  render(opts: { preview?: boolean } = {}): Promise<RenderResult> {
    const preview = opts.preview ?? false;
    if (this.disposed) return Promise.reject(this.failure ?? new ZSweepError('ABORTED', 'the viewer was disposed'));
    return new Promise<RenderResult>((resolve, reject) => {
      this.waiters.push({ needFull: !preview, resolve, reject });
      this.requestFrame(preview);
    });
  }

  /** The last full-resolution frame: RGBA8, alpha 255, row 0 at the top. */
  async readPixels(): Promise<ImageData> {
    this.alive();
    await this.ready;
    if (this.ctx) {
      if (!this.lastFullImage) throw new ZSweepError('NO_MESH', 'no full-resolution frame has been rendered yet');
      const img = this.lastFullImage;
      return new ImageData(img.data.slice(), img.width, img.height);
    }
    const v = (await this.call({ type: 'pixels', id: 0 })) as {
      width: number;
      height: number;
      pixels: Uint8ClampedArray<ArrayBuffer>;
    };
    return new ImageData(v.pixels, v.width, v.height);
  }

  /** The last full-resolution frame as a PNG (8-bit RGBA, alpha 255). */
  async toPNG(): Promise<Blob> {
    const img = await this.readPixels();
    if (typeof OffscreenCanvas !== 'undefined') {
      const c = new OffscreenCanvas(img.width, img.height);
      c.getContext('2d')!.putImageData(img, 0, 0);
      return c.convertToBlob({ type: 'image/png' });
    }
    const c = document.createElement('canvas');
    c.width = img.width;
    c.height = img.height;
    c.getContext('2d')!.putImageData(img, 0, 0);
    return new Promise((resolve, reject) =>
      c.toBlob((b) => (b ? resolve(b) : reject(new ZSweepError('INTERNAL', 'PNG encoding failed'))), 'image/png'),
    );
  }

  /** Stops the worker and frees the renderer; the viewer cannot be used afterwards. */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.controller?.dispose();
    this.controller = null;
    const err = new ZSweepError('ABORTED', 'the viewer was disposed');
    // Ask the worker to free the C++ renderer, then stop it whatever it answers.
    const id = this.nextId++;
    this.worker.postMessage({ type: 'dispose', id } satisfies ToWorker);
    setTimeout(() => this.worker.terminate(), 1000);
    for (const p of this.pending.values()) p.reject(err);
    this.pending.clear();
    for (const w of this.waiters) w.reject(err);
    this.waiters = [];
    this.wanted = null;
  }

  // ---- internals ----

  private framedCamera(opts: Omit<FrameOptions, 'aspect'> = {}): CameraJSON {
    const report = this.state.report!;
    return frameBounds(report.bounds, { ...opts, aspect: this.displayWidth / this.displayHeight });
  }

  private async setTransferState(json: TransferFunctionJSON): Promise<void> {
    const tf = parseTransferFunction(json); // a clean copy; extra keys (editor metadata) dropped
    await this.call({ type: 'tf', id: 0, tf });
    this.state.tf = tf;
  }

  private async setCameraState(json: CameraJSON): Promise<void> {
    const camera = parseCamera(json);
    await this.call({ type: 'camera', id: 0, camera });
    this.state.camera = camera;
  }

  /** A camera computed by the interaction (valid by construction): adopt it at once. */
  private interactiveCamera(camera: CameraJSON, reduced: boolean): void {
    if (this.disposed || !this.state.report) return;
    this.state.camera = camera;
    this.call({ type: 'camera', id: 0, camera }).catch((err) => this.report(err));
    this.requestFrame(reduced);
  }

  private autoFrame(reduced = false): void {
    if (this.options.autoRender && this.state.report) this.requestFrame(reduced);
  }

  private requestFrame(reduced: boolean): void {
    if (this.disposed) return;
    this.wanted = { reduced };
    this.pump();
  }

  private pump(): void {
    if (this.inFlight || !this.wanted || this.disposed) return;
    const { reduced } = this.wanted;
    this.wanted = null;
    // This frame serves the requests made so far; later ones wait for the next frame.
    const batch = this.waiters;
    this.waiters = [];
    if (!this.state.report) {
      this.settle(batch, null, new ZSweepError('NO_MESH', 'no mesh loaded: load a file first'));
      return;
    }
    const scale = reduced ? this.options.interactionScale : 1;
    const dw = this.displayWidth;
    const dh = this.displayHeight;
    const width = Math.max(1, Math.round(dw * scale));
    const height = Math.max(1, Math.round(dh * scale));
    const full = width === dw && height === dh;
    this.inFlight = true;
    const t0 = performance.now();
    this.emit('progress', { phase: 'render', fraction: 0 });
    this.ready
      .then(() => this.call({ type: 'render', id: 0, width, height, displayWidth: dw, displayHeight: dh }))
      .then((value) => {
        const r = value as RenderReply;
        if (r.pixels && this.ctx) this.drawHere(r.pixels, width, height, dw, dh, full);
        const result: RenderResult = {
          stats: r.stats,
          width,
          height,
          reduced: !full,
          frameMs: performance.now() - t0,
          workerMs: r.frameMs,
          frame: ++this.frameCount,
        };
        this.lastResult = result;
        this.emit('progress', { phase: 'render', fraction: 1 });
        this.emit('render', result);
        this.settle(batch, result, null);
      })
      .catch((err) => this.settle(batch, null, this.report(err)))
      .finally(() => {
        this.inFlight = false;
        this.pump();
      });
  }

  /** Serves the waiters of a frame it satisfies; those that need a full frame wait on. */
  private settle(batch: FrameWaiter[], result: RenderResult | null, err: ZSweepError | null): void {
    for (const w of batch) {
      if (err) w.reject(err);
      else if (result && (!w.needFull || !result.reduced)) w.resolve(result);
      else this.waiters.push(w);
    }
    if (this.waiters.length && !this.wanted) this.wanted = { reduced: false };
  }

  private drawHere(pixels: Uint8ClampedArray, w: number, h: number, dw: number, dh: number, full: boolean): void {
    const ctx = this.ctx!;
    const image = new ImageData(pixels as Uint8ClampedArray<ArrayBuffer>, w, h);
    if (this.canvas.width !== dw || this.canvas.height !== dh) {
      this.canvas.width = dw;
      this.canvas.height = dh;
    }
    if (full) {
      ctx.putImageData(image, 0, 0);
      this.lastFullImage = image;
      return;
    }
    // A reduced frame: through a scratch canvas, upscaled with smoothing.
    this.scratch ??= document.createElement('canvas');
    if (this.scratch.width !== w || this.scratch.height !== h) Object.assign(this.scratch, { width: w, height: h });
    const scratch = this.scratch;
    scratch.getContext('2d')!.putImageData(image, 0, 0);
    ctx.imageSmoothingEnabled = true;
    ctx.drawImage(scratch, 0, 0, dw, dh);
  }

  private call(msg: ToWorker, transfer: Transferable[] = [], onProgress?: Pending['onProgress']): Promise<unknown> {
    if (this.disposed) return Promise.reject(this.failure ?? new ZSweepError('ABORTED', 'the viewer was disposed'));
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, onProgress });
      this.worker.postMessage({ ...msg, id }, transfer);
    });
  }

  private onWorkerMessage(msg: FromWorker): void {
    const p = this.pending.get(msg.id);
    if (!p) return;
    if (msg.type === 'progress') {
      p.onProgress?.(msg.phase, msg.fraction);
      return;
    }
    this.pending.delete(msg.id);
    if (msg.ok) p.resolve(msg.value);
    else p.reject(toError(msg.error));
  }

  /** The worker died: every outstanding call fails, and so will later ones. */
  private fail(err: ZSweepError): void {
    for (const p of this.pending.values()) p.reject(err);
    this.pending.clear();
    this.emit('error', err);
    this.disposed = true;
    this.failure = err;
    for (const w of this.waiters) w.reject(err);
    this.waiters = [];
  }

  private alive(): void {
    if (this.failure) throw this.failure;
    if (this.disposed) throw new ZSweepError('ABORTED', 'the viewer was disposed');
  }

  /** Normalises any failure to a ZSweepError and announces it through 'error'. */
  private report(err: unknown): ZSweepError {
    const e = err instanceof ZSweepError ? err : new ZSweepError('INTERNAL', err instanceof Error ? err.message : String(err));
    if (e !== this.failure) this.emit('error', e); // a dead worker was announced already
    return e;
  }

  private emit<K extends keyof ViewerEventMap>(type: K, detail: ViewerEventMap[K]['detail']): void {
    this.dispatchEvent(new CustomEvent(type, { detail }));
  }
}

/** What load() reads: a File or Blob, a URL, or the bytes. */
export type MeshSource = File | Blob | string | URL | ArrayBuffer | Uint8Array;

function readOptions(o: ReadOptions): WorkerLoadOptions {
  const higherOrder = o.higherOrder ?? (o.linearizeQuadratic ? 'corners' : undefined);
  const out: WorkerLoadOptions = {};
  if (o.scalar !== undefined) out.scalar = o.scalar;
  if (higherOrder !== undefined) out.higherOrder = higherOrder;
  if (o.timeStep !== undefined) out.timeStep = o.timeStep;
  return out;
}

function absoluteUrl(source: string | URL): string {
  return new URL(String(source), globalThis.location?.href ?? 'http://localhost/').href;
}

/** The files a collection may name, keyed by path relative to the main file's folder. */
function filesMap(source: MeshSource, files: readonly File[] | ReadonlyMap<string, Blob>): Map<string, Blob> {
  if (files instanceof Map) return new Map(files);
  const list = files as readonly File[];
  // Files given with a URL or bytes are taken as relative to the main file's folder.
  const mainPath = typeof File !== 'undefined' && source instanceof File ? pathOfFile(source) : '';
  return relatedFiles(
    mainPath,
    list.map((f) => ({ path: pathOfFile(f), file: f })),
  );
}

function defaultName(source: unknown): string {
  if (typeof File !== 'undefined' && source instanceof File) return source.name;
  if (typeof source === 'string' || source instanceof URL) {
    const path = new URL(String(source), globalThis.location?.href ?? 'http://localhost/').pathname;
    return decodeURIComponent(path.slice(path.lastIndexOf('/') + 1)) || 'mesh';
  }
  return 'mesh';
}

/** The bytes of the source as an ArrayBuffer this viewer may transfer, with read progress. */
async function readBytes(source: MeshSource, progress: (f: number) => void): Promise<ArrayBuffer> {
  if (source instanceof ArrayBuffer) return source;
  if (ArrayBuffer.isView(source)) return source.slice().buffer as ArrayBuffer;
  let stream: ReadableStream<Uint8Array> | null;
  let total: number;
  if (typeof source === 'string' || source instanceof URL) {
    let response: Response;
    try {
      response = await fetch(source);
    } catch (err) {
      throw new ZSweepError('INVALID_ARGUMENT', `cannot fetch ${String(source)}: ${(err as Error).message}`);
    }
    const problem = responseProblem(response);
    if (problem) throw new ZSweepError('INVALID_ARGUMENT', `cannot fetch ${String(source)}: ${problem}`);
    // A compressed transfer makes content-length the compressed size: no progress then.
    const encoded = response.headers.get('content-encoding');
    total = encoded ? 0 : Number(response.headers.get('content-length') ?? 0);
    stream = response.body;
    if (!stream) return response.arrayBuffer();
  } else if (source instanceof Blob) {
    total = source.size;
    stream = source.stream();
  } else {
    throw new ZSweepError('INVALID_ARGUMENT', 'load() takes a File, a Blob, a URL or an ArrayBuffer');
  }
  const reader = stream.getReader();
  const chunks: Uint8Array[] = [];
  let received = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    chunks.push(value);
    received += value.byteLength;
    if (total > 0) progress(Math.min(1, received / total));
  }
  const out = new Uint8Array(received);
  let offset = 0;
  for (const c of chunks) {
    out.set(c, offset);
    offset += c.byteLength;
  }
  return out.buffer;
}

/** Creates a viewer drawing onto canvas. */
export function createViewer(canvas: HTMLCanvasElement, options?: ViewerOptions): Viewer {
  return new Viewer(canvas, options);
}
