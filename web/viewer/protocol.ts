/** Messages between the viewer (main thread) and its worker. Internal to web/viewer. */
import type {
  CameraJSON,
  CoreLoadReport,
  IntegratorName,
  MeshLoadReport,
  RenderStats,
  TransferFunctionJSON,
} from '../core/types';
import type { ZSweepErrorCode } from '../core/errors';
import type { MeshFormat } from '../loaders';

export interface Histogram {
  /** Counts of point scalars in equal bins over range. */
  counts: number[];
  range: [number, number];
}

/** What viewer.load resolves with. */
export interface LoadReport {
  fileName: string;
  /** Of the file and of every file it names that was read (pieces, blocks, the time step). */
  bytes: number;
  mesh: MeshLoadReport;
  core: CoreLoadReport;
  bounds: [number, number, number, number, number, number];
  scalarRange: [number, number];
  histogram: Histogram;
  parseMs: number;
  preprocessMs: number;
}

/** How a file is read (the loaders' LoadMeshOptions the viewer passes on). */
export interface WorkerLoadOptions {
  scalar?: string;
  higherOrder?: 'subdivide' | 'corners';
  timeStep?: number;
}

export interface CoreOptions {
  integrator: IntegratorName;
  background: [number, number, number];
  initialK: number;
  reuseOrder: boolean;
  /** Image tiles rendered in parallel; 0 = as many as the module and the machine allow. */
  threads: number;
}

export type Phase = 'read' | 'parse' | 'preprocess' | 'render';

export type ToWorker =
  | { type: 'init'; id: number; canvas?: OffscreenCanvas; wasmUrl?: string; options: CoreOptions }
  | ({
      type: 'load';
      id: number;
      /** The main file's bytes and name; without them the last file loaded is read again
       *  (with its collection's files) for another time step, scalar or cell conversion. */
      source?: {
        buffer: ArrayBuffer;
        fileName: string;
        /** Where the main file was fetched from: the files it names are fetched relative to it. */
        url?: string;
        /** The files it may name (a drop or a folder), by path relative to its folder. */
        files?: Map<string, Blob>;
        format?: MeshFormat;
      };
    } & WorkerLoadOptions)
  /** Back to the mesh shown before the last load (read again), when its camera or TF was refused. */
  | { type: 'revert'; id: number }
  | { type: 'tf'; id: number; tf: TransferFunctionJSON }
  | { type: 'camera'; id: number; camera: CameraJSON }
  | { type: 'options'; id: number; options: Partial<CoreOptions> }
  /** width/height: the image rendered; displayWidth/Height: the canvas it is drawn onto. */
  | { type: 'render'; id: number; width: number; height: number; displayWidth: number; displayHeight: number }
  /** The last full-resolution frame, RGBA8 with alpha 255. */
  | { type: 'pixels'; id: number }
  | { type: 'dispose'; id: number };

export interface SerializedError {
  code: ZSweepErrorCode;
  message: string;
}

export interface RenderReply {
  stats: RenderStats;
  width: number;
  height: number;
  /** Set when the worker does not own the canvas: the pixels for the main thread to draw. */
  pixels?: Uint8ClampedArray;
  /** Worker time for render + readback + draw. */
  frameMs: number;
}

export type FromWorker =
  | { type: 'reply'; id: number; ok: true; value?: unknown }
  | { type: 'reply'; id: number; ok: false; error: SerializedError }
  | { type: 'progress'; id: number; phase: Phase; fraction: number };
