// Benchmark scenes: bench/speed/scenes/scenes.json (vtk-anchor terms) loaded
// with the package's own loader and turned into the contract's TF and cameras.
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseMeshBin } from './mesh-bin.mjs';
import { vtkCameraFrames, vtkTransferFunction } from './vtk-scene.mjs';

export const ROOT = path.resolve(fileURLToPath(new URL('../../..', import.meta.url)));
export const CACHE = path.join(ROOT, '.cache');
export const BENCH_CACHE = path.join(CACHE, 'bench-speed');
export const ANCHOR = path.join(CACHE, 'vtk-anchor');
export const DATA = process.env.ZSWEEP_DATA ?? path.resolve(ROOT, '..', 'shared', 'data');

export function expand(p) {
  const s = p.replace('$DATA', DATA).replace('$CACHE', CACHE).replace('$ANCHOR', ANCHOR);
  return path.isAbsolute(s) ? s : path.join(ROOT, s);
}

export function readScenes() {
  return JSON.parse(readFileSync(path.join(ROOT, 'bench/speed/scenes/scenes.json'), 'utf8'));
}

/** The library as built (npm run build:ts): loadMesh, ZSweepRenderer. */
export async function library() {
  const p = path.join(ROOT, 'dist/lib/index.js');
  if (!existsSync(p)) throw new Error('dist/lib/index.js missing: run "npm run build:ts"');
  return import(p);
}

/**
 * Loads a scene: the mesh (our loader), the contract TF and one camera per
 * frame (VTK's set-up, turned by rotateDeg about the view up before each frame
 * after the first).
 */
export async function loadScene(spec, { frames, size, rotateDeg }) {
  const { loadMesh } = await library();
  const meshPath = expand(spec.mesh);
  if (!existsSync(meshPath)) throw new Error(`mesh ${meshPath} missing (bench/speed/setup-vtk.sh makes the generated ones)`);
  const mesh = loadMesh(readFileSync(meshPath), { fileName: meshPath, scalar: spec.scalar });
  const tfPath = expand(spec.tf);
  const camPath = expand(spec.camera);
  const tf = vtkTransferFunction(JSON.parse(readFileSync(tfPath, 'utf8')), mesh.scalarRange, spec.unitDistance);
  const camSpec = JSON.parse(readFileSync(camPath, 'utf8'));
  const cams = vtkCameraFrames(camSpec, mesh.bounds, size, frames, rotateDeg);
  return {
    spec,
    meshPath,
    tfPath,
    camPath,
    camSpec,
    mesh,
    tf,
    cameras: cams.map((c) => c.camera),
    vtkCameras: cams.map((c) => c.vtk),
  };
}

/** ZSMESH01 (bench/speed/native/bench_native.cpp), written once per mesh into the cache. */
export function writeMeshBin(scene) {
  mkdirSync(BENCH_CACHE, { recursive: true });
  const file = path.join(BENCH_CACHE, `${scene.spec.name}.mesh.bin`);
  const m = scene.mesh;
  const hdr = Buffer.alloc(20);
  hdr.write('ZSMESH01', 0, 'latin1');
  hdr.writeUInt32LE(m.scalars.length, 8);
  hdr.writeUInt32LE(m.cellTypes.length, 12);
  hdr.writeUInt32LE(m.connectivity.length, 16);
  const parts = [hdr, m.points, m.scalars, m.cellTypes, m.connectivity].map((a) =>
    Buffer.isBuffer(a) ? a : Buffer.from(a.buffer, a.byteOffset, a.byteLength),
  );
  writeFileSync(file, Buffer.concat(parts));
  return file;
}

/** The mesh of a writeMeshBin file, as the library's setMesh takes it. */
export function readMeshBin(file) {
  const buf = readFileSync(file);
  return parseMeshBin(buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength), file);
}

/** PARAMS.txt of bench_native.cpp. */
export function writeParams(scene, { size, threads, fullSort, tag }) {
  const lines = [`size ${size[0]} ${size[1]}`, `threads ${threads}`, 'integrator exact', 'background 0 0 0'];
  const pts = scene.tf.contract.points;
  lines.push(`tf ${pts.length}`, ...pts.map((p) => p.map((v) => v.toPrecision(17)).join(' ')), 'tfscale 1');
  lines.push(`fullsort ${fullSort ? 1 : 0}`, `frames ${scene.cameras.length}`);
  for (const c of scene.cameras) {
    const persp = c.projection === 'perspective';
    const v = persp ? c.fovy : c.height;
    lines.push(
      [...c.eye, ...c.target, ...c.up].map((x) => x.toPrecision(17)).join(' ') + ` ${persp ? 1 : 0} ${v.toPrecision(17)}`,
    );
  }
  const file = path.join(BENCH_CACHE, `${scene.spec.name}-${tag}.params.txt`);
  writeFileSync(file, lines.join('\n') + '\n');
  return file;
}
