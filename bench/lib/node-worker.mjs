// Child process of the "node" runner (runners.mjs): one job on the WASM module
// under Node, in a fresh process so that its peak RSS is the job's own.
//
//   node bench/lib/node-worker.mjs JOB.json      -> one JSON line on stdout
//   node bench/lib/node-worker.mjs --probe       -> { integrators, maxThreads }
//
// JOB.json: { meshPath, imagePath?, width, height, integrator, threads,
// skipInvisible, reuseOrder?, tf, cameras }. Frame 0's float RGBA goes to
// imagePath. The library is dist/lib/index.js (npm run build:ts) with the
// module in dist/wasm (npm run build:wasm).
import { readFileSync, writeFileSync } from 'node:fs';
import { performance } from 'node:perf_hooks';
import { fileURLToPath } from 'node:url';
import { decodeMesh } from './scene.mjs';
import { probeWasm, runWasmJob } from './wasm-session.mjs';

const LIB = fileURLToPath(new URL('../../dist/lib/index.js', import.meta.url));

async function main() {
  const { ZSweepRenderer } = await import(LIB);
  const arg = process.argv[2];
  if (arg === '--probe') {
    process.stdout.write(JSON.stringify(await probeWasm(ZSweepRenderer)) + '\n');
    return;
  }
  const job = JSON.parse(readFileSync(arg, 'utf8'));
  const mesh = decodeMesh(new Uint8Array(readFileSync(job.meshPath)));
  const out = await runWasmJob(ZSweepRenderer, mesh, job, () => performance.now());
  if (job.imagePath && out.image) {
    writeFileSync(job.imagePath, new Uint8Array(out.image.buffer, out.image.byteOffset, out.image.byteLength));
  }
  const { image, ...rest } = out;
  const maxRssBytes = process.resourceUsage().maxRSS * 1024;
  process.stdout.write(JSON.stringify({ ...rest, maxRssBytes }) + '\n');
}

main().catch((e) => {
  process.stderr.write(`node-worker: ${e?.code ? e.code + ': ' : ''}${e?.message ?? e}\n`);
  process.exit(1);
});
