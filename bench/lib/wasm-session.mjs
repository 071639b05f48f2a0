// One benchmark job on the WASM module through its wrapper (ZSweepRenderer),
// the same code under Node (node-worker.mjs) and in Chromium (browser/page.mjs).
// Browser-safe.
import { toMeshData } from './scene.mjs';

/**
 * @typedef {{ width: number, height: number, integrator: string, threads: number,
 *             skipInvisible: boolean, reuseOrder?: boolean,
 *             tf: import('./scene.mjs').TransferFunction, cameras: import('./scene.mjs').Camera[] }} SessionJob
 */

/**
 * Runs the job: setMesh (timed), then one render per camera (timed). Returns
 * the measurements and frame 0's float RGBA.
 * @param {any} ZSweepRenderer the wrapper class (dist/lib/index.js)
 * @param {import('./scene.mjs').MeshArrays} meshArrays
 * @param {SessionJob} job
 * @param {() => number} now milliseconds
 * @param {object} [createOptions] for ZSweepRenderer.create (e.g. wasmUrl in a browser)
 */
export async function runWasmJob(ZSweepRenderer, meshArrays, job, now, createOptions = {}) {
  const r = await ZSweepRenderer.create(createOptions);
  try {
    const mesh = toMeshData(meshArrays);
    let t0 = now();
    const report = r.setMesh(mesh);
    const setMeshMs = now() - t0;
    r.setTransferFunction(job.tf);
    r.setOptions({
      width: job.width,
      height: job.height,
      integrator: job.integrator,
      threads: job.threads,
      skipInvisible: job.skipInvisible,
      reuseOrder: job.reuseOrder !== false,
    });
    const frames = [];
    /** @type {Float32Array | null} */
    let image = null;
    for (let f = 0; f < job.cameras.length; f++) {
      r.setCamera(job.cameras[f]);
      t0 = now();
      const st = r.render();
      const wallMs = now() - t0;
      frames.push({
        wallMs,
        renderMs: st.renderMs,
        sortMs: st.sortMs,
        orderReused: st.orderReused,
        peakMemoryBytes: st.peakMemoryBytes,
        threadsUsed: st.threadsUsed ?? 1,
        cellsSkippedInvisible: st.cellsSkippedInvisible ?? null,
        cellsSkippedOffscreen: st.cellsSkippedOffscreen ?? null,
        intersections: st.intersections,
        finalK: st.finalK,
      });
      if (f === 0) image = r.readFloatPixels();
    }
    const wasmMemoryBytes = typeof r.memoryBytes === 'number' ? r.memoryBytes : null;
    return {
      setMeshMs,
      preprocessMs: report.preprocessMs,
      cellsKept: report.cellsKept,
      triangles: report.triangles,
      wasmMemoryBytes,
      frames,
      image,
    };
  } finally {
    r.dispose();
  }
}

/**
 * What this module build can do: integrators it accepts and the most threads
 * it runs (1 without pthreads).
 * @param {any} ZSweepRenderer
 * @param {object} [createOptions]
 */
export async function probeWasm(ZSweepRenderer, createOptions = {}) {
  const r = await ZSweepRenderer.create(createOptions);
  try {
    const integrators = [];
    for (const name of ['exact', 'paper', 'table']) {
      try {
        r.setOptions({ integrator: name });
        integrators.push(name);
      } catch {
        // not offered by this wrapper / module
      }
    }
    const maxThreads = typeof r.maxThreads === 'number' ? r.maxThreads : 1;
    return { integrators, maxThreads };
  } finally {
    r.dispose();
  }
}
