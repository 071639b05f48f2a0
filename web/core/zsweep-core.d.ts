/**
 * Types of the Emscripten glue dist/wasm/zsweep_core.js (built from
 * cpp/bindings/wasm_api.cpp), imported as '#zsweep-core' (package.json "imports").
 * Pointers are byte offsets into HEAPU8; a value above 2^31 comes back negative
 * from an i32 export, so callers apply `>>> 0`. Only web/core/renderer.ts uses this.
 */
export interface ZSweepWasmExports {
  /** Re-read after every call that may grow memory: growth replaces the buffer. */
  HEAPU8: Uint8Array;
  _malloc(bytes: number): number;
  _free(ptr: number): void;
  _zs_abi_version(): number;
  _zs_stats_fields(): number;
  _zs_load_report_fields(): number;
  _zs_camera_fields(): number;
  /** JSON of the f64 layouts, limits and option defaults (web/core/abi.ts CoreLayout); absent before ABI 4. */
  _zs_layout_json?(): number;
  /** 1 in the single-thread module; pool size + 1 in the pthread module (dist/wasm-mt). */
  _zs_max_threads(): number;
  /** The module's memory (exported by the pthread module, whose HEAPU8 a Worker's growth leaves stale). */
  wasmMemory?: WebAssembly.Memory;
  /** The pthread module's Worker pool (Emscripten's PThread object); absent in the single-thread module. */
  PThread?: { unusedWorkers: { unref?(): void }[]; runningWorkers: { unref?(): void }[] };
  _zs_create(): number;
  _zs_destroy(handle: number): void;
  _zs_last_error_code(handle: number): number;
  _zs_last_error_message(handle: number): number;
  _zs_set_mesh(
    handle: number,
    points: number,
    scalars: number,
    numPoints: number,
    cellTypes: number,
    numCells: number,
    connectivity: number,
    connectivitySize: number,
    reportOut: number,
  ): number;
  _zs_get_load_report(handle: number, out: number): void;
  _zs_set_transfer_function(handle: number, points: number, n: number, scale: number): number;
  _zs_set_camera(handle: number, values: number): number;
  _zs_set_options(
    handle: number,
    width: number,
    height: number,
    integrator: number,
    bgR: number,
    bgG: number,
    bgB: number,
    initialK: number,
    reuseOrder: number,
    threads: number,
    skipInvisible: number,
    memoryBudgetBytes: number,
  ): number;
  _zs_render(handle: number): number;
  _zs_rgba8(handle: number): number;
  _zs_rgba_float(handle: number): number;
  _zs_width(handle: number): number;
  _zs_height(handle: number): number;
  _zs_get_stats(handle: number, out: number): void;
}

export interface ZSweepModuleOverrides {
  wasmBinary?: ArrayBuffer | Uint8Array;
  locateFile?: (path: string, scriptDirectory: string) => string;
  print?: (text: string) => void;
  printErr?: (text: string) => void;
}

declare function createZSweepModule(overrides?: ZSweepModuleOverrides): Promise<ZSweepWasmExports>;
export default createZSweepModule;
