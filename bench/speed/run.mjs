// npm run bench:speed: zsweep (native 1/2/4 threads, WASM under Node, WASM in
// headless Chromium with the single-thread module and the pthread module on 2
// and 4 threads) and, where .cache/vtk-anchor is set up, VTK's ZSweep, ray-cast
// (2 threads) and projected-tetrahedra mappers, on the same meshes, views,
// transfer functions and image size (bench/speed/scenes/scenes.json), then the
// Chromium thread scaling once more with the variants' frames taking turns on
// one page. Prints the tables and writes bench/results/speed-<date>.{md,json}.
//
//   node bench/speed/run.mjs [--scenes a,b] [--frames N] [--repeat N] [--vtk-zsweep-frames N]
//                            [--scaling-frames N] [--no-vtk] [--no-browser] [--no-reference] [--out-dir DIR]
//   node bench/speed/run.mjs --report-only bench/results/speed-<date>.json
import { execFile } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { promisify } from 'node:util';
import { startBrowser } from './lib/browser.mjs';
import { BENCH_CACHE, ROOT, loadScene, readScenes, writeMeshBin, writeParams } from './lib/scene.mjs';
import { cameraDeviation, vtkCameraFrames } from './lib/vtk-scene.mjs';
import { readPngRgb, runVtk, vtkAvailable } from './lib/vtk.mjs';

const exec = promisify(execFile);
const argv = process.argv.slice(2);
const flag = (name) => argv.includes(name);
const opt = (name, def) => {
  const i = argv.indexOf(name);
  return i >= 0 ? argv[i + 1] : def;
};
const FRAMES = Number(opt('--frames', 5));
// VTK's ZSweep takes ~21 s a frame on 1M tets: --vtk-zsweep-frames N gives it fewer
// frames (its last view then differs from the reference's, and its error is n/a).
const VTK_ZSWEEP_FRAMES = Number(opt('--vtk-zsweep-frames', 3));
// zsweep's rows run this many rounds, each round every configuration (native 1/2/4,
// Node, Chromium 1/2/4) once in turn, so a burst of load on this kind of shared VM
// falls on one round of every row rather than on one row; a row's median is over the
// later frames of all its rounds, its first frame the first round's.
const REPEAT = Number(opt('--repeat', 3));
// No new VTK frame is started after this many seconds of rendering (render.py --time-limit).
const VTK_TIME_LIMIT_S = Number(opt('--vtk-time-limit', 900));
// Thread scaling in Chromium is also measured paired: on one page, the
// single-thread module and the pthread module on 1, 2 and 4 threads render in
// turn, this many frames each, so load from elsewhere falls on all of them alike.
const SCALING_FRAMES = Number(opt('--scaling-frames', 8));
const SCALING_VARIANTS = [
  { build: 'single', threads: 1 },
  { build: 'pthreads', threads: 1 },
  { build: 'pthreads', threads: 2 },
  { build: 'pthreads', threads: 4 },
];
const NATIVE = process.env.ZSWEEP_BENCH_NATIVE ?? path.join(ROOT, 'build/bench-speed/zsweep_bench_native');
const REFERENCE = process.env.ZSWEEP_REFERENCE_NATIVE ?? path.join(ROOT, 'build/bench-speed-lib/zsweep_reference_native');
const outDir = opt('--out-dir', path.join(ROOT, 'bench/results'));

const median = (a) => {
  if (!a.length) return NaN;
  const s = [...a].sort((x, y) => x - y);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
};
const log = (...a) => console.error(`[bench ${new Date().toISOString().slice(11, 19)}]`, ...a);

async function machine() {
  const v = async (cmd, args) => {
    try {
      return (await exec(cmd, args)).stdout.trim().split('\n')[0];
    } catch {
      return 'n/a';
    }
  };
  return {
    cpu: os.cpus()[0]?.model ?? 'n/a',
    cores: os.cpus().length,
    memoryGiB: +(os.totalmem() / 2 ** 30).toFixed(1),
    os: `${os.type()} ${os.release()}`,
    node: process.version,
    emscripten: await v('emcc', ['--version']),
    gcc: await v('g++', ['--version']),
    loadAvgStart: os.loadavg().map((x) => +x.toFixed(2)),
  };
}

/** Our rows' timings from per-frame stats: first = frame 1 incl. setMesh; median of frames 2..N. */
function summarize(frames, setMeshMs) {
  const rest = frames.slice(1);
  const med = (k) => median(rest.map((f) => f[k]));
  return {
    firstS: frames[0].wallMs / 1000,
    medianS: med('wallMs') / 1000,
    setMeshMs,
    split: {
      sortMs: med('sortMs'),
      collectMs: med('collectMs'),
      binMs: med('binMs'),
      tilesMs: med('tilesMs'),
      renderMs: med('renderMs'),
    },
    resortMs: med('sortMs'),
    orderReusedFrames: rest.filter((f) => f.orderReused).length,
    threadsUsed: frames[0].threadsUsed,
    facesProjected: frames.at(-1).facesProjected,
    cellsSkippedInvisible: frames.at(-1).cellsSkippedInvisible,
    cellsSkippedOffscreen: frames.at(-1).cellsSkippedOffscreen,
    corePeakMemoryMB: frames.at(-1).peakMemoryBytes / 2 ** 20,
  };
}

/** 8-bit RGB error of an image against the reference: max and mean over pixels and channels. */
function imageError(rgb, ref) {
  if (!ref || !rgb || rgb.length !== ref.length) return null;
  let max = 0;
  let sum = 0;
  for (let i = 0; i < rgb.length; i++) {
    const d = Math.abs(rgb[i] - ref[i]);
    sum += d;
    if (d > max) max = d;
  }
  return { max, mean: sum / rgb.length };
}
const rgbOfRgba = (rgba) => {
  const out = new Uint8Array((rgba.length / 4) * 3);
  for (let i = 0, j = 0; i < rgba.length; i += 4, j += 3) out.set(rgba.subarray(i, i + 3), j);
  return out;
};

/** The brute-force reference image (bench/lib's tiled reference), cached by job. null if unavailable. */
async function reference(scene, camera, size) {
  if (flag('--no-reference') || !existsSync(REFERENCE)) return { rgb: null, note: 'no reference renderer built' };
  let io;
  try {
    io = await import(path.join(ROOT, 'bench/lib/scene-io.mjs'));
  } catch (e) {
    return { rgb: null, note: `bench/lib/scene-io.mjs: ${e.message}` };
  }
  const meshFile = path.join(BENCH_CACHE, `${scene.spec.name}.zsbmesh`);
  if (!existsSync(meshFile)) io.writeMeshFile(meshFile, scene.mesh);
  const job = {
    mesh: meshFile,
    width: size[0],
    height: size[1],
    integrator: 'exact',
    threads: 2,
    skipInvisible: false,
    tf: scene.tf.contract,
    cameras: [camera],
  };
  const text = io.nativeJobText(job);
  const key = io.sha256(text, readFileSync(meshFile)).slice(0, 16);
  const image = path.join(BENCH_CACHE, `ref-${scene.spec.name}-${key}.f32`);
  if (!existsSync(image)) {
    const jobFile = path.join(BENCH_CACHE, `ref-${scene.spec.name}-${key}.job`);
    writeFileSync(jobFile, io.nativeJobText({ ...job, image: image + '.tmp' }));
    log(`reference ${scene.spec.name} (cached as ${path.basename(image)})`);
    try {
      const { stdout } = await exec(REFERENCE, [jobFile, '--threads', '2'], { timeout: 1800_000 });
      log(`  reference ${stdout.trim()}`);
      await import('node:fs').then((fs) => fs.renameSync(image + '.tmp', image));
    } catch (e) {
      return { rgb: null, note: `reference failed: ${String(e.message).split('\n')[0]}` };
    }
  }
  const f = new Float32Array(readFileSync(image).buffer.slice(0));
  const rgb = new Uint8Array((f.length / 4) * 3);
  // The contract's quantisation (black background: the colour is the float RGB).
  for (let i = 0, j = 0; i < f.length; i += 4, j += 3)
    for (let k = 0; k < 3; k++) rgb[j + k] = Math.floor(255 * Math.min(1, Math.max(0, f[i + k])) + 0.5);
  return { rgb, note: null };
}

async function runNative(scene, meshBin, size, threads) {
  const params = writeParams(scene, { size, threads, fullSort: true, tag: `t${threads}` });
  const out = path.join(BENCH_CACHE, `${scene.spec.name}-native-t${threads}.json`);
  const img = path.join(BENCH_CACHE, `${scene.spec.name}-native-t${threads}.rgba`);
  await exec(NATIVE, [meshBin, params, out, img], { timeout: 1800_000 });
  const r = JSON.parse(readFileSync(out, 'utf8'));
  return {
    ...summarize(r.frames, r.setMeshMs),
    frames: r.frames,
    peakMB: r.renderPhasePeakKb / 1024,
    fullSortMs: r.fullSort?.sortMs,
    rgb: rgbOfRgba(new Uint8Array(readFileSync(img))),
  };
}

/** One row from the rounds of a configuration: the first round's first frame and one-off
 *  figures, the median over the later frames of every round, the last round's image. */
function mergeRounds(rs) {
  const frames = [rs[0].frames[0], ...rs.flatMap((r) => r.frames.slice(1))];
  const row = { ...rs.at(-1), ...summarize(frames, rs[0].setMeshMs), fullSortMs: rs[0].fullSortMs };
  row.peakMB = Math.max(...rs.map((r) => r.peakMB));
  if (rs[0].maxRssMB !== undefined) row.maxRssMB = Math.max(...rs.map((r) => r.maxRssMB));
  row.rounds = rs.length;
  row.roundMediansS = rs.map((r) => +r.medianS.toFixed(4));
  delete row.frames;
  return row;
}

function wasmRow(r) {
  return {
    ...summarize(r.frames, r.setMeshMs),
    frames: r.frames,
    peakMB: r.memoryBytes / 2 ** 20,
    build: r.build,
    fullSortMs: r.fullSort?.sortMs,
    rgb: rgbOfRgba(new Uint8Array(Buffer.from(r.pixels, 'base64'))),
  };
}

async function runNode(scene, meshBin, size, threads, build) {
  const jobFile = path.join(BENCH_CACHE, `${scene.spec.name}-node.job.json`);
  const out = path.join(BENCH_CACHE, `${scene.spec.name}-node.out.json`);
  writeFileSync(
    jobFile,
    JSON.stringify({ meshFile: meshBin, tf: scene.tf.contract, cameras: scene.cameras, size, threads, build, fullSort: true }),
  );
  await exec(process.execPath, [path.join(ROOT, 'bench/speed/lib/node-runner.mjs'), jobFile, out], {
    timeout: 1800_000,
    maxBuffer: 1 << 24,
  });
  const r = JSON.parse(readFileSync(out, 'utf8'));
  return { ...wasmRow(r), maxRssMB: r.maxRssKb / 1024 };
}

/** SCALING_VARIANTS frame by frame in turn on one page; each variant's median frame and
 *  its speed-up over the first (the single-thread module), the median of per-frame ratios. */
async function pairedScaling(browser, scene, meshBin, size) {
  const res = await browser.pair({
    meshFile: meshBin,
    tf: scene.tf.contract,
    cameras: scene.cameras,
    size,
    frames: SCALING_FRAMES,
    variants: SCALING_VARIANTS,
  });
  return SCALING_VARIANTS.map((v, k) => {
    if (res[k].build !== v.build || res[k].threadsUsed !== v.threads)
      throw new Error(`paired scaling: Chromium ran ${res[k].build} x${res[k].threadsUsed}, asked ${v.build} x${v.threads}`);
    const speedup = median(res[0].ms.map((t, i) => t / res[k].ms[i]));
    log(`  paired ${v.build} x${v.threads}: median ${fmt(median(res[k].ms), 0)} ms, speed-up over single-thread ${fmt(speedup)}`);
    return { ...v, frames: res[k].ms.length, medianMs: median(res[k].ms), speedup, ms: res[k].ms.map((t) => +t.toFixed(1)) };
  });
}

const fmt = (x, d = 2) => (x === undefined || x === null || Number.isNaN(x) ? 'n/a' : x.toFixed(d));

async function main() {
  if (flag('--report-only')) {
    // Rewrites the .md of a run from its .json (e.g. after bench/speed/profile.sh).
    const file = opt('--report-only');
    const doc = JSON.parse(readFileSync(file, 'utf8'));
    doc.machine.finishedAt ??= statSync(file).mtime.toISOString().slice(0, 16).replace('T', ' ');
    writeFileSync(file.replace(/\.json$/, '.md'), report(doc.machine, doc.rows, doc.notes, doc.scaling ?? []));
    log(`rewrote ${file.replace(/\.json$/, '.md')}`);
    return;
  }
  const cfg = readScenes();
  const names = opt('--scenes', cfg.scenes.map((s) => s.name).join(',')).split(',');
  const size = cfg.size;
  /** @type {Record<string, any>} */
  const info = { ...(await machine()), size, rotateDeg: cfg.rotateDeg };
  const useVtk = !flag('--no-vtk') && vtkAvailable();
  if (!existsSync(NATIVE)) throw new Error(`${NATIVE} missing (bench/speed/run.sh builds it)`);
  mkdirSync(BENCH_CACHE, { recursive: true });
  /** @type {Awaited<ReturnType<typeof startBrowser>> | null} */
  let browser = null;
  if (!flag('--no-browser')) {
    browser = await startBrowser({ isolated: true });
    info.chromium = browser.version;
    const p = await browser.probe();
    info.browserCheck = p;
    if (!p.crossOriginIsolated || p.build !== 'pthreads')
      throw new Error(`the bench page is not using the pthread module: ${JSON.stringify(p)}`);
  }
  const rows = [];
  const notes = [];
  const scaling = [];
  const t0 = Date.now();
  for (const spec of cfg.scenes.filter((s) => names.includes(s.name))) {
    log(`scene ${spec.name}`);
    const scene = await loadScene(spec, { frames: FRAMES, size, rotateDeg: cfg.rotateDeg });
    const meshBin = writeMeshBin(scene);
    const ref = await reference(scene, scene.cameras.at(-1), size);
    if (ref.note) notes.push(`${spec.name}: ${ref.note}`);
    const base = { scene: spec.name, label: spec.label, cells: scene.mesh.cellTypes.length, points: scene.mesh.scalars.length };
    const add = (renderer, threads, r, extra = {}) => {
      const row = { ...base, renderer, threads, ...r, error: imageError(r.rgb, ref.rgb), ...extra };
      delete row.rgb;
      rows.push(row);
      log(
        `  ${renderer} x${threads}: first ${fmt(row.firstS)} s, median ${fmt(row.medianS)} s, ${fmt(row.peakMB, 0)} MB, err ${row.error ? `${row.error.max}/${fmt(row.error.mean, 3)}` : 'n/a'}`,
      );
    };
    const chromium = browser;
    const configs = [
      ...[1, 2, 4].map((t) => ({ renderer: 'zsweep native', threads: t, run: () => runNative(scene, meshBin, size, t) })),
      { renderer: 'zsweep WASM Node', threads: 1, run: () => runNode(scene, meshBin, size, 1, 'single') },
      ...(chromium
        ? [
            ['single', 1],
            ['pthreads', 2],
            ['pthreads', 4],
          ]
        : []
      ).map(([build, t]) => ({
        renderer: `zsweep WASM Chromium (${build === 'single' ? 'single-thread' : 'pthread'} module)`,
        threads: t,
        run: async () => {
          if (!chromium) throw new Error('no browser'); // the rows exist only with one
          const r = await chromium.run({
            meshFile: meshBin,
            tf: scene.tf.contract,
            cameras: scene.cameras,
            size,
            threads: t,
            build,
            fullSort: true,
          });
          if (r.build !== build || r.frames[0].threadsUsed !== t)
            throw new Error(`Chromium ran ${r.build} x${r.frames[0].threadsUsed}, asked ${build} x${t}`);
          return wasmRow(r);
        },
      })),
    ];
    /** @type {any[][]} */
    const rounds = configs.map(() => []);
    for (let k = 0; k < REPEAT; k++) for (let c = 0; c < configs.length; c++) rounds[c].push(await configs[c].run());
    configs.forEach((c, i) => add(c.renderer, c.threads, mergeRounds(rounds[i])));
    if (browser && SCALING_FRAMES > 0) scaling.push({ ...base, variants: await pairedScaling(browser, scene, meshBin, size) });
    if (useVtk) {
      for (const [mapper, threads] of [
        ['zsweep', null],
        ['raycast', 2],
        ['projected', null],
      ]) {
        const frames = mapper === 'zsweep' ? VTK_ZSWEEP_FRAMES : FRAMES;
        let res;
        try {
          res = await runVtk(scene, { mapper, frames, size, rotateDeg: cfg.rotateDeg, threads, timeLimitS: VTK_TIME_LIMIT_S });
        } catch (e) {
          notes.push(`${spec.name} VTK ${mapper}: failed (${String(e.message).split('\n')[0]})`);
          continue;
        }
        const v = res.result;
        // Our camera path must be VTK's: compare with the camera it recorded after its last frame.
        const ours = vtkCameraFrames(scene.camSpec, scene.mesh.bounds, size, v.frames_rendered, cfg.rotateDeg).at(-1).vtk;
        const dev = cameraDeviation(ours, v.camera);
        if (dev > 1e-9) notes.push(`${spec.name} VTK ${mapper}: camera differs from ours by ${dev.toExponential(2)}`);
        // The error is against the reference of VTK's own last view (cached like the others).
        const sameView = v.frames_rendered === FRAMES;
        const vref = sameView
          ? ref
          : await reference(
              scene,
              vtkCameraFrames(scene.camSpec, scene.mesh.bounds, size, v.frames_rendered, cfg.rotateDeg).at(-1).camera,
              size,
            );
        const rgb = await readPngRgb(res.png);
        add(
          `VTK ${mapper} (${v.mapper_class})`,
          threads ?? 1,
          {
            firstS: v.first_frame_s,
            medianS: v.median_frame_s,
            peakMB: v.peak_rss_render_mb,
            frames: v.frames_rendered,
            frameWallS: v.frame_wall_s,
            frameCpuS: v.frame_cpu_s,
            rgb,
            cameraDeviation: dev,
          },
          sameView
            ? {}
            : { error: imageError(rgb, vref.rgb), errorNote: vref.rgb ? `last view: frame ${v.frames_rendered}` : vref.note },
        );
      }
    }
  }
  if (browser) {
    notes.push(...browser.problems.filter((p) => !/404/.test(p)).map((p) => `Chromium console: ${p}`));
    await browser.close();
  }
  info.loadAvgEnd = os.loadavg().map((x) => +x.toFixed(2));
  info.minutes = +((Date.now() - t0) / 60000).toFixed(1);
  info.finishedAt = new Date().toISOString().slice(0, 16).replace('T', ' ');
  for (const r of rows) {
    const vz = rows.find((q) => q.scene === r.scene && q.renderer.startsWith('VTK zsweep'));
    r.ratioToVtkZSweep = vz ? r.medianS / vz.medianS : null;
  }
  const md = report(info, rows, notes, scaling);
  console.log(md);
  mkdirSync(outDir, { recursive: true });
  const date = new Date().toISOString().slice(0, 10);
  writeFileSync(path.join(outDir, `speed-${date}.md`), md);
  writeFileSync(
    path.join(outDir, `speed-${date}.json`),
    JSON.stringify({ machine: info, frames: FRAMES, size, rows, notes, scaling }, null, 1) + '\n',
  );
  log(`wrote ${path.relative(ROOT, path.join(outDir, `speed-${date}.md`))} and .json`);
}

function report(info, rows, notes, scaling) {
  const L = [];
  L.push(`# Speed benchmark, ${info.finishedAt ?? new Date().toISOString().slice(0, 16).replace('T', ' ')} UTC`, '');
  L.push(
    `Machine: ${info.cpu}, ${info.cores} cores, ${info.memoryGiB} GiB, ${info.os}; Node ${info.node}; ${info.emscripten}; ${info.gcc}${info.chromium ? `; Chromium ${info.chromium}` : ''}.`,
  );
  L.push(
    `Load average (1/5/15 min) at the start ${info.loadAvgStart.join(' / ')}, at the end ${info.loadAvgEnd.join(' / ')}; the run took ${info.minutes} min.`,
  );
  L.push(
    '',
    `Every row: ${info.size.join('x')}, exact integrator (VTK: its default, vtkUnstructuredGridPreIntegration), the same mesh, transfer function and camera path: frame 1, then ${info.rotateDeg} degrees of azimuth before each later frame; ${FRAMES} frames (VTK's ZSweep: ${VTK_ZSWEEP_FRAMES}, none started after ${VTK_TIME_LIMIT_S} s). First frame includes the one-off work (zsweep: setMesh preprocessing; VTK: its mappers' set-up); median over frames 2..N, wall clock; zsweep's rows: ${REPEAT} rounds, each round every zsweep row once in turn, the median over frames 2..N of all rounds (the medians of the single rounds are in the .json, roundMediansS).`,
    '',
  );
  L.push(
    '| scene | renderer | threads | first frame s | median frame s | peak MB | error vs reference (max / mean, 8-bit) | median / VTK ZSweep |',
  );
  L.push('|---|---|---|---|---|---|---|---|');
  for (const r of rows) {
    const err = r.error
      ? `${r.error.max} / ${fmt(r.error.mean, 3)}${r.errorNote ? ` (${r.errorNote})` : ''}`
      : r.errorNote
        ? `n/a (${r.errorNote})`
        : 'n/a';
    const ratio = r.renderer.startsWith('VTK zsweep')
      ? '1 (this row)'
      : r.ratioToVtkZSweep === null || !Number.isFinite(r.ratioToVtkZSweep)
        ? 'n/a'
        : `${fmt(r.ratioToVtkZSweep, 3)} (${fmt(1 / r.ratioToVtkZSweep, 1)}x faster)`;
    L.push(
      `| ${r.label} (${r.cells.toLocaleString('en')} cells) | ${r.renderer} | ${r.threads} | ${fmt(r.firstS)} | ${fmt(r.medianS, 3)} | ${fmt(r.peakMB, 0)} | ${err} | ${ratio} |`,
    );
  }
  if (scaling.length) {
    L.push('', '## Thread scaling in Chromium, paired (one page, the variants rendering frame by frame in turn)', '');
    L.push(
      `Each variant ${scaling[0].variants[0].frames} frames after 2 warm-up frames, the same views for all (RenderStats.renderMs). Speed-up: the median over frames of the single-thread module's time divided by the variant's, so a burst of load on the machine falls on both sides of a ratio.`,
      '',
    );
    L.push(
      "| scene | single-thread module, 1 thread ms | pthread module 1 / 2 / 4 threads ms | speed-up over the single-thread module: pthread 1 / 2 / 4 | 2 threads over the pthread module's 1 |",
    );
    L.push('|---|---|---|---|---|');
    for (const s of scaling) {
      const [one, p1, p2, p4] = s.variants;
      L.push(
        `| ${s.label} | ${fmt(one.medianMs, 0)} | ${[p1, p2, p4].map((v) => fmt(v.medianMs, 0)).join(' / ')} | ${[p1, p2, p4].map((v) => `${fmt(v.speedup)}x`).join(' / ')} | ${fmt(median(p1.ms.map((t, i) => t / p2.ms[i])))}x |`,
      );
    }
  }
  L.push('', '## Re-sort after a 2-degree turn against a full sort (RenderStats.sort_ms)', '');
  L.push(
    '| scene | renderer | full sort ms (same view, no previous order) | re-sort ms (median of frames 2..N) | frames reusing the order |',
  );
  L.push('|---|---|---|---|---|');
  for (const r of rows.filter((q) => q.fullSortMs !== undefined && q.threads === 1)) {
    L.push(
      `| ${r.label} | ${r.renderer} | ${fmt(r.fullSortMs)} | ${fmt(r.resortMs)} | ${r.orderReusedFrames} of ${(FRAMES - 1) * (r.rounds ?? 1)} |`,
    );
  }
  L.push('', '## Where a frame goes (native, 1 thread, medians of frames 2..N, ms)', '');
  L.push(
    '| scene | render | sort | collect (sweep listing faces) | bin (faces to tiles) | tiles (project + composite) | other | faces projected | cells skipped invisible / off screen |',
  );
  L.push('|---|---|---|---|---|---|---|---|---|');
  for (const r of rows.filter((q) => q.renderer === 'zsweep native' && q.threads === 1)) {
    const s = r.split;
    const other = s.renderMs - s.sortMs - s.collectMs - s.binMs - s.tilesMs;
    L.push(
      `| ${r.label} | ${fmt(s.renderMs, 0)} | ${fmt(s.sortMs, 1)} | ${fmt(s.collectMs, 0)} | ${fmt(s.binMs, 0)} | ${fmt(s.tilesMs, 0)} | ${fmt(other, 0)} | ${r.facesProjected.toLocaleString('en')} | ${r.cellsSkippedInvisible.toLocaleString('en')} / ${r.cellsSkippedOffscreen.toLocaleString('en')} |`,
    );
  }
  const nat = rows.filter((q) => q.renderer === 'zsweep native' && q.threads === 1);
  if (nat.length) {
    const pct = (f) => nat.map((r) => (100 * f(r.split)) / r.split.renderMs);
    const range = (a) => `${Math.min(...a).toFixed(1)}-${Math.max(...a).toFixed(1)}%`;
    L.push(
      '',
      `Share of a frame (native, 1 thread): tiles (projecting faces, pixel lists, exact compositing) ${range(pct((s) => s.tilesMs))}; collect + bin ${range(pct((s) => s.collectMs + s.binMs))}; vertex sort ${range(pct((s) => s.sortMs))}. The perf profile below splits the tiles phase by function.`,
    );
  }
  L.push('', '## How to read it', '');
  L.push(
    "- Peak MB: zsweep native = the process's VmHWM after resetting it once the mesh file is read (render-phase peak, mesh arrays included, as vtk-anchor's peak_rss_render_mb); WASM = the module's WebAssembly memory after the run (it never shrinks, so it is the heap's peak; the JS copy of the mesh is not counted); VTK = peak_rss_render_mb of render.py (includes Python + VTK, about 180-215 MB of it).",
  );
  L.push(
    "- Error: the last frame against the brute-force reference (bench/lib, tests/cpp/reference: exact per-ray integration) of the same view, 8-bit RGB, max and mean over all pixels and channels. VTK's ZSweep renders fewer frames: its error is against the reference of its own last view. VTK's mappers integrate with a pre-integration table and rasterise pixel coverage differently (vtk-anchor README: a 1-2 px silhouette band), so their max errors sit on the silhouette.",
  );
  L.push(
    "- The scenes are vtk-anchor's terms (bench/speed/scenes): the TF points at s normalised over the data range with opacity a and ScalarOpacityUnitDistance D become the contract's [min + s (max - min), r, g, b, a / D]: VTK's mappers use tau = opacity / unit distance per world unit. The camera is VTK's ResetCamera + Azimuth/Elevation/Zoom, reproduced in bench/speed/lib/vtk-scene.mjs and checked against the camera VTK records.",
  );
  // bench/speed/profile.sh's perf report of the same scenes, when it ran today.
  const prof = path.join(outDir, `profile-${new Date().toISOString().slice(0, 10)}.md`);
  if (existsSync(prof)) {
    const body = readFileSync(prof, 'utf8').replace(/^# .*\n/, '');
    L.push('', '## perf profile (bench/speed/profile.sh, same scenes)', '', body.trim().replace(/^## /gm, '### '));
  }
  if (notes.length) L.push('', '## Notes', '', ...notes.map((n) => `- ${n}`));
  return L.join('\n') + '\n';
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
