// Paired A/B of single-thread WASM modules on one scene of the speed benchmark:
// every module renders on one page (Chromium) or in one process (Node), their
// frames taking turns, so a burst of load on a shared VM falls on all variants
// alike; a variant's ratio to the first is the median of its frame-by-frame
// ratios. Build each variant's zsweep_core.wasm first (scripts/build-wasm.sh,
// or a build directory of its own); the scene's files come from a run of
// `npm run bench:speed` (.cache/bench-speed).
//
//   node bench/speed/ab.mjs [--scene tet1m] [--frames 12] [--engines chromium,node] a.wasm b.wasm ...
import { copyFileSync, existsSync, mkdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { startBrowser } from './lib/browser.mjs';
import { pairedFrames } from './lib/pair.mjs';
import { BENCH_CACHE, ROOT, library, readMeshBin } from './lib/scene.mjs';

const argv = process.argv.slice(2);
const opt = (name, def) => {
  const i = argv.indexOf(name);
  if (i < 0) return def;
  const v = argv[i + 1];
  argv.splice(i, 2);
  return v;
};
const scene = opt('--scene', 'tet1m');
const frames = Number(opt('--frames', 12));
const engines = opt('--engines', 'chromium,node').split(',');
const wasms = argv.map((w) => path.resolve(w));
if (wasms.length < 2 || !wasms.every(existsSync)) {
  console.error('usage: node bench/speed/ab.mjs [--scene S] [--frames N] [--engines chromium,node] a.wasm b.wasm ...');
  process.exit(2);
}
const jobFile = path.join(BENCH_CACHE, `${scene}-node.job.json`);
if (!existsSync(jobFile)) {
  console.error(`${jobFile} missing: run "npm run bench:speed -- --scenes ${scene}" once`);
  process.exit(2);
}
const job = JSON.parse(readFileSync(jobFile, 'utf8'));

const median = (a) => [...a].sort((x, y) => x - y)[a.length >> 1];
function report(engine, frames) {
  const times = frames.map((f) => f.ms);
  for (let k = 0; k < wasms.length; k++) {
    const ratio = k ? ` ratio to the first ${median(times[k].map((t, i) => t / times[0][i])).toFixed(4)}` : '';
    console.log(
      `${engine} ${path.relative(ROOT, wasms[k])}: min ${Math.min(...times[k]).toFixed(0)} ms, median ${median(times[k]).toFixed(0)} ms${ratio}`,
    );
  }
}

async function inNode() {
  const { ZSweepRenderer } = await library();
  const rs = [];
  for (const w of wasms) rs.push(await ZSweepRenderer.create({ wasmBinary: readFileSync(w) }));
  const times = await pairedFrames(rs, readMeshBin(job.meshFile), job, frames);
  for (const r of rs) r.dispose();
  report('node', times);
}

async function inChromium() {
  // The page loads the modules through Vite, which serves files under the repository.
  const dir = path.join(BENCH_CACHE, 'ab');
  mkdirSync(dir, { recursive: true });
  const urls = wasms.map((w, k) => {
    const p = path.join(dir, `variant-${k}.wasm`);
    copyFileSync(w, p);
    return `/@fs${p}`;
  });
  const b = await startBrowser({ isolated: false });
  try {
    const times = await b.pair({
      meshFile: job.meshFile,
      tf: job.tf,
      cameras: job.cameras,
      size: job.size,
      variants: urls.map((wasmUrl) => ({ wasmUrl })),
      frames,
    });
    report('chromium', times);
  } finally {
    await b.close();
  }
}

for (const e of engines) {
  if (e === 'node') await inNode();
  else if (e === 'chromium') await inChromium();
  else throw new Error(`unknown engine ${e}`);
}
