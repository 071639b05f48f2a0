// npm run bench: error against run time of every integrator and setting, on
// fixed scenes, at 128, 256 and 512 pixels square, natively, as WASM under
// Node and as WASM in headless Chromium. Writes docs/reports/error-vs-runtime.md
// and .svg, every number to bench/cache/error-vs-runtime.json, and prints a
// summary.
//
//   node bench/accuracy/run.mjs [--quick] [--scenes a,b] [--sizes 128,256]
//        [--runners native,node,chromium] [--out DIR] [--no-build]
//   node bench/accuracy/run.mjs --report-from bench/cache/error-vs-runtime.json
//        (re-renders the Markdown and SVG from a run's numbers)
//
// --quick: the small scenes at 128 and 256, fewer settings, 3 frames (a couple
// of minutes once the reference images are cached), written to
// bench/cache/report-quick unless --out says otherwise. Reference images are cached
// in bench/cache/reference (git-ignored), keyed by mesh bytes, transfer
// function, camera, size and the reference's sources.
import { spawnSync } from 'node:child_process';
import { cpus, loadavg, totalmem } from 'node:os';
import { existsSync, mkdirSync, readFileSync, statSync, writeFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { imageError, coverage } from '../lib/metrics.mjs';
import { referenceImages, readFloatImage } from '../lib/reference.mjs';
import { createRunner, ensureNativeTools, REPO, supports } from '../lib/runners.mjs';
import { cameraPath, toMeshData } from '../lib/scene.mjs';
import { sha256, writeMeshFile } from '../lib/scene-io.mjs';
import { SCENES } from './scenes.mjs';
import { writeReport, printSummary } from './report.mjs';

const CACHE = join(REPO, 'bench/cache');
const ROTATE_DEG = 0.5; // per frame: small, so the previous vertex order is reused

function parseArgs(argv) {
  /** @type {{ quick: boolean; build: boolean; out: string | null; [k: string]: any }} */
  const a = { quick: false, build: true, out: null };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    const val = () => {
      if (i + 1 >= argv.length) throw new Error(`${k} needs a value`);
      return argv[++i];
    };
    if (k === '--quick') a.quick = true;
    else if (k === '--no-build') a.build = false;
    else if (k === '--scenes') a.scenes = val().split(',');
    else if (k === '--sizes') a.sizes = val().split(',').map(Number);
    else if (k === '--runners') a.runners = val().split(',');
    else if (k === '--out') a.out = val();
    else if (k === '--report-from') a.reportFrom = val();
    else throw new Error(`unknown argument ${k}`);
  }
  // A quick run must not replace the committed full report.
  a.out ??= a.quick ? join(REPO, 'bench/cache/report-quick') : join(REPO, 'docs/reports');
  return a;
}

/** Settings per runner; those a build does not offer are listed as skipped. */
function settings(kind, quick) {
  const s = (integrator, threads = 1, skipInvisible = true) => ({ integrator, threads, skipInvisible });
  if (kind === 'native') {
    return quick
      ? [s('exact'), s('exact', 2), s('paper'), s('table')]
      : [s('exact'), s('exact', 2), s('exact', 1, false), s('paper'), s('table'), s('table', 2)];
  }
  if (kind === 'node')
    return quick ? [s('exact'), s('paper')] : [s('exact'), s('exact', 1, false), s('paper'), s('table'), s('exact', 2)];
  return quick ? [s('exact')] : [s('exact'), s('paper'), s('table')];
}

function framesFor(size, quick) {
  if (quick) return 3;
  return size >= 512 ? 3 : 5;
}

/** Newest modification time under a folder (files matching re). */
function newest(dir, re) {
  let t = 0;
  for (const e of readdirSync(dir, { withFileTypes: true })) {
    const p = join(dir, e.name);
    if (e.isDirectory()) t = Math.max(t, newest(p, re));
    else if (re.test(e.name)) t = Math.max(t, statSync(p).mtimeMs);
  }
  return t;
}

/**
 * Rebuilds the modules (dist/wasm, and dist/wasm-mt when the package maps
 * #zsweep-core-mt) and dist/lib when missing or older than cpp/ and web/, in
 * build trees of the benchmark's own.
 */
function ensureDist(log) {
  const imports = JSON.parse(readFileSync(join(REPO, 'package.json'), 'utf8')).imports ?? {};
  const parts = [['wasm', 'dist/wasm/zsweep_core.wasm']];
  if (imports['#zsweep-core-mt']) parts.push(['wasm-mt', 'dist/wasm-mt/zsweep_core.wasm']);
  parts.push(['ts', 'dist/lib/index.js']);
  const src = Math.max(newest(join(REPO, 'cpp'), /\.(cpp|h|txt|js)$/), newest(join(REPO, 'web'), /\.ts$/));
  const stale = parts.filter(([, f]) => !existsSync(join(REPO, f)) || statSync(join(REPO, f)).mtimeMs < src).map(([p]) => p);
  if (!stale.length) return;
  log(`building ${stale.join(', ')} (missing or older than cpp/ and web/)`);
  const env = { ...process.env, ZSWEEP_WASM_BUILD_DIR: 'build/bench-wasm', ZSWEEP_WASM_MT_BUILD_DIR: 'build/bench-wasm-mt' };
  const b = spawnSync('bash', [join(REPO, 'scripts/build.sh'), ...stale], { stdio: 'inherit', env });
  if (b.status !== 0) throw new Error(`scripts/build.sh ${stale.join(' ')} failed`);
}

async function loadSceneMesh(scene, loadMesh) {
  if ('generate' in scene.source) return scene.source.generate();
  return loadMesh(readFileSync(scene.source.file), { fileName: scene.source.file });
}

function machine() {
  const c = cpus();
  let os;
  try {
    os = /PRETTY_NAME="([^"]+)"/.exec(readFileSync('/etc/os-release', 'utf8'))?.[1] ?? '';
  } catch {
    os = process.platform;
  }
  const chromium = spawnSync('/usr/bin/chromium', ['--version'], { encoding: 'utf8' }).stdout?.trim() ?? '';
  return {
    nproc: c.length,
    cpu: c[0]?.model ?? 'unknown',
    memoryGB: Math.round(totalmem() / 2 ** 30),
    os,
    node: process.version,
    chromium,
    gcc: spawnSync('g++', ['-dumpfullversion'], { encoding: 'utf8' }).stdout?.trim() ?? '',
    emscripten: `emcc ${/\d+\.\d+\.\d+/.exec(spawnSync('emcc', ['--version'], { encoding: 'utf8' }).stdout ?? '')?.[0] ?? '?'}`,
  };
}

/** Runs the stiff suite and reads its "[ stiff    ]" lines (see test_stiff.cpp runCase). */
export function runStiffSuite(binary) {
  const r = spawnSync(binary, [], { encoding: 'utf8', maxBuffer: 16 << 20 });
  const cases = [];
  const num = (re, line) => {
    const m = re.exec(line);
    return m ? Number(m[1]) : null;
  };
  for (const line of (r.stdout ?? '').split('\n')) {
    const m = /^\[ stiff +\] (.*?) +(\d+)x(\d+) +\| exact: (.*?) \| table-exact (\S+) \(bound (\S+)\) \| paper: (.*)$/.exec(line);
    if (!m) continue;
    const exact = m[4];
    cases.push({
      name: m[1],
      width: Number(m[2]),
      height: Number(m[3]),
      exact,
      exactFloatMax: num(/float max (\S+)/, exact),
      exactFloatBound: num(/\(bound ([0-9.e+-]+)\)$/, exact),
      exact8Max: num(/8-bit max (\d+)\/255/, exact),
      exact8Mean: num(/mean (\S+)\/255/, exact),
      tableVsExact: Number(m[5]),
      tableBound: Number(m[6]),
      paperMax: num(/max (\S+)\/255/, m[7]),
      paperMean: num(/mean (\S+)\/255/, m[7]),
      paperOff: num(/, (\S+)% >1 level/, m[7]),
    });
  }
  const failed = [...(r.stdout ?? '').matchAll(/^\[ {2}FAILED {2}\] (Stiff\.\S+)/gm)].map((x) => x[1]);
  return { passed: r.status === 0, failed: [...new Set(failed)], cases };
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  if (args.reportFrom) {
    // Only re-render the report from a run's numbers (after a change to report.mjs).
    const data = JSON.parse(readFileSync(args.reportFrom, 'utf8'));
    const files = writeReport(data, args.out, args.reportFrom);
    printSummary(data);
    console.log(`wrote ${files.join(', ')}`);
    return;
  }
  const t0 = Date.now();
  const log = (s) => console.log(`[${((Date.now() - t0) / 1000).toFixed(0).padStart(4)} s] ${s}`);
  const sizes = args.sizes ?? (args.quick ? [128, 256] : [128, 256, 512]);
  const scenes = SCENES.filter((s) => (args.scenes ? args.scenes.includes(s.id) : !args.quick || s.quick));
  if (args.scenes) {
    for (const id of args.scenes)
      if (!SCENES.some((s) => s.id === id)) throw new Error(`unknown scene ${id} (${SCENES.map((s) => s.id).join(', ')})`);
  }
  const runnerKinds = args.runners ?? ['native', 'node', 'chromium'];

  if (args.build) ensureDist(log);
  log('building the native bench tools (build/bench-native)');
  const tools = ensureNativeTools();
  const { loadMesh, rotateCamera } = await import(join(REPO, 'dist/lib/index.js'));

  // Meshes as dumps, named by their content. The cache ignores itself in git.
  mkdirSync(join(CACHE, 'meshes'), { recursive: true });
  if (!existsSync(join(CACHE, '.gitignore'))) writeFileSync(join(CACHE, '.gitignore'), '*\n');
  const prepared = [];
  for (const scene of scenes) {
    const arrays = await loadSceneMesh(scene, loadMesh);
    const md = toMeshData(arrays);
    const tmp = join(CACHE, 'meshes', `${scene.id}.tmp`);
    writeMeshFile(tmp, arrays);
    const bytes = readFileSync(tmp);
    const hash = sha256(bytes);
    const meshPath = join(CACHE, 'meshes', `${scene.id}-${hash.slice(0, 12)}.bin`);
    if (!existsSync(meshPath)) writeFileSync(meshPath, bytes);
    const camera = scene.camera(md.bounds);
    prepared.push({ scene, meshPath, hash, camera, points: md.scalars.length, cells: md.cellTypes.length });
  }

  // Reference images first (two processes at once), so that nothing runs beside the timed renders.
  const requests = [];
  for (const p of prepared) {
    for (const size of sizes) {
      requests.push({
        meshPath: p.meshPath,
        meshHash: p.hash,
        width: size,
        height: size,
        tf: p.scene.tf,
        camera: p.camera,
        label: p.scene.id,
      });
    }
  }
  log(`reference images: ${requests.length} (cached ones are reused)`);
  const refs = await referenceImages(requests, { binary: tools.reference, cacheDir: join(CACHE, 'reference'), parallel: 2, log });
  const refOf = new Map(requests.map((q, i) => [`${q.label}@${q.width}`, { ...refs[i], image: null }]));

  const results = [];
  const skipped = [];
  const imageDir = join(CACHE, 'images');
  mkdirSync(imageDir, { recursive: true });
  const load = [loadavg()[0]];
  for (const kind of runnerKinds) {
    log(`runner ${kind}: starting`);
    const runner = await createRunner(kind);
    try {
      for (const p of prepared) {
        for (const size of sizes) {
          const ref = refOf.get(`${p.scene.id}@${size}`);
          const refImage = readFloatImage(ref.path);
          const sameRunner = {};
          for (const set of settings(kind, args.quick)) {
            const job = {
              meshPath: p.meshPath,
              width: size,
              height: size,
              ...set,
              tf: p.scene.tf,
              cameras: cameraPath(p.camera, framesFor(size, args.quick), ROTATE_DEG, rotateCamera),
              imagePath: join(
                imageDir,
                `${kind}-${p.scene.id}-${size}-${set.integrator}-t${set.threads}-${set.skipInvisible ? 's' : 'n'}.f32`,
              ),
            };
            const ok = supports(runner, job);
            const tag = `${kind} ${p.scene.id} ${size} ${set.integrator} t${set.threads}${set.skipInvisible ? '' : ' noskip'}`;
            if (ok !== true) {
              skipped.push({ runner: kind, scene: p.scene.id, size, ...set, why: ok });
              continue;
            }
            let res;
            try {
              res = await runner.run(job);
            } catch (e) {
              log(`${tag}: FAILED ${e.message}`);
              skipped.push({ runner: kind, scene: p.scene.id, size, ...set, why: `failed: ${e.message}` });
              continue;
            }
            load.push(loadavg()[0]);
            const img = readFloatImage(job.imagePath);
            const err = imageError(img, refImage, size, size);
            // Against this runner's exact image: the integrator alone, same geometry.
            /** @type {ReturnType<typeof imageError> | null} */
            let vsExact = null;
            if (set.integrator === 'exact' && set.threads === 1 && set.skipInvisible) sameRunner.exact = img;
            else if (sameRunner.exact) vsExact = imageError(img, sameRunner.exact, size, size);
            const row = {
              runner: kind,
              scene: p.scene.id,
              size,
              ...set,
              frames: job.cameras.length,
              setMeshMs: res.setMeshMs,
              preprocessMs: res.preprocessMs,
              firstFrameMs: res.firstFrameMs,
              medianFrameMs: res.medianFrameMs,
              frameMs: res.frameMs,
              orderReused: res.orderReused,
              sortMs: res.frames.map((fr) => fr.sortMs),
              threadsUsed: res.threadsUsed,
              peakMemoryBytes: res.peakMemoryBytes,
              maxRssBytes: res.maxRssBytes,
              wasmMemoryBytes: res.wasmMemoryBytes,
              coverage: coverage(refImage),
              error: err,
              vsExact,
            };
            results.push(row);
            log(
              `${tag}: first ${res.firstFrameMs.toFixed(1)} ms, median ${res.medianFrameMs.toFixed(1)} ms, ` +
                `max ${err.maxAll.toFixed(3)}/255, rms ${err.rmsMax.toFixed(4)}/255, >1 level ${(100 * err.offByMoreThanOne).toFixed(3)}%` +
                (err.nonFinite || err.negative ? `, ${err.nonFinite} non-finite, ${err.negative} negative` : ''),
            );
          }
        }
      }
    } finally {
      await runner.close();
    }
  }

  log('stiff and extreme suite (tests/cpp/test_stiff.cpp)');
  const stiff = runStiffSuite(tools.stiffSuite);
  log(`stiff suite: ${stiff.cases.length} cases, ${stiff.passed ? 'all tests passed' : 'FAILURES'}`);

  const info = {
    date: new Date().toISOString(),
    quick: args.quick,
    sizes,
    rotateDegPerFrame: ROTATE_DEG,
    machine: machine(),
    loadAverage: { min: Math.min(...load), max: Math.max(...load), mean: load.reduce((a, b) => a + b, 0) / load.length },
    git: spawnSync('git', ['-C', REPO, 'rev-parse', '--short', 'HEAD'], { encoding: 'utf8' }).stdout.trim(),
    gitDirty: spawnSync('git', ['-C', REPO, 'status', '--porcelain', 'cpp', 'web'], { encoding: 'utf8' }).stdout.trim() !== '',
    scenes: prepared.map((p) => ({
      id: p.scene.id,
      title: p.scene.title,
      cells: p.scene.cells,
      points: p.points,
      cellCount: p.cells,
      camera: p.camera,
      tf: p.scene.tf,
      meshHash: p.hash.slice(0, 12),
    })),
    references: requests.map((q, i) => ({ scene: q.label, size: q.width, ms: refs[i].ms, cached: refs[i].cached })),
    wallSeconds: (Date.now() - t0) / 1000,
  };
  if (!args.out) throw new Error('no --out directory');
  mkdirSync(args.out, { recursive: true });
  const files = writeReport(
    { info, results, skipped, stiff },
    args.out,
    join(CACHE, `error-vs-runtime${args.quick ? '-quick' : ''}.json`),
  );
  printSummary({ info, results, skipped, stiff });
  log(`wrote ${files.join(', ')}`);
}

// Run only as a program (the module's functions can be imported).
if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  main().catch((e) => {
    console.error(`bench: ${e.stack ?? e}`);
    process.exit(1);
  });
}
