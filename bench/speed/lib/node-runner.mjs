// WASM under Node in a process of its own (clean memory figures):
//   node node-runner.mjs JOB.json OUT.json
// JOB: { meshFile (ZSMESH01), tf, cameras, size, threads, build, fullSort }.
import { readFileSync, writeFileSync } from 'node:fs';
import { library, readMeshBin } from './scene.mjs';

const job = JSON.parse(readFileSync(process.argv[2], 'utf8'));
const { ZSweepRenderer } = await library();
const mesh = readMeshBin(job.meshFile);

const r = await ZSweepRenderer.create({ build: job.build });
const frames = [];
let setMeshMs = 0;
for (let i = 0; i < job.cameras.length; i++) {
  const t0 = performance.now();
  if (i === 0) {
    r.setMesh(mesh);
    setMeshMs = performance.now() - t0;
    r.setTransferFunction(job.tf);
    r.setOptions({ width: job.size[0], height: job.size[1], integrator: 'exact', threads: job.threads });
  }
  r.setCamera(job.cameras[i]);
  const stats = r.render();
  frames.push({ wallMs: performance.now() - t0, ...stats });
}
const pixels = Buffer.from(r.readPixels().buffer).toString('base64');
let fullSort = null;
if (job.fullSort) {
  r.setOptions({ reuseOrder: false });
  const t0 = performance.now();
  const stats = r.render();
  fullSort = { wallMs: performance.now() - t0, ...stats };
}
const out = {
  build: r.build,
  maxThreads: r.maxThreads,
  setMeshMs,
  memoryBytes: r.memoryBytes,
  maxRssKb: process.resourceUsage().maxRSS,
  frames,
  fullSort,
  pixels,
};
r.dispose();
writeFileSync(process.argv[3], JSON.stringify(out));
