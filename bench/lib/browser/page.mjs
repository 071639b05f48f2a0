// The Chromium runner's page: window.zsBench.run(job) fetches the mesh dump,
// runs the job with the same code as under Node (wasm-session.mjs) and PUTs
// frame 0's float RGBA back to the runner's server.
import { ZSweepRenderer } from '../../../web/index';
import { decodeMesh } from '../scene.mjs';
import { probeWasm, runWasmJob } from '../wasm-session.mjs';

// Typed loosely: bench/speed/browser/bench.ts declares the speed page's window.zsBench.
/** @type {any} */ (window).zsBench = {
  probe: () => probeWasm(ZSweepRenderer),
  async run(job) {
    const res = await fetch(job.meshUrl);
    if (!res.ok) throw new Error(`mesh ${job.meshUrl}: HTTP ${res.status}`);
    const mesh = decodeMesh(new Uint8Array(await res.arrayBuffer()));
    const out = await runWasmJob(ZSweepRenderer, mesh, job, () => performance.now());
    if (job.imageUrl && out.image) {
      const put = await fetch(job.imageUrl, { method: 'PUT', body: /** @type {BodyInit} */ (out.image) });
      if (!put.ok) throw new Error(`image upload: HTTP ${put.status}`);
    }
    const { image, ...rest } = out;
    return { ...rest, crossOriginIsolated: globalThis.crossOriginIsolated === true };
  },
};
window.zsBenchReady = true;
