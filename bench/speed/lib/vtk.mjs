// VTK's mappers through vtk-anchor's render.py (.cache/vtk-anchor, set up by
// bench/speed/setup-vtk.sh), offscreen through Mesa EGL.
import { execFile } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { promisify } from 'node:util';
import { ANCHOR, BENCH_CACHE } from './scene.mjs';

const run = promisify(execFile);
export const VTK_PYTHON = path.join(ANCHOR, '.venv/bin/python');

export function vtkAvailable() {
  return existsSync(VTK_PYTHON) && existsSync(path.join(ANCHOR, 'render.py'));
}

/** One render.py run; returns its result.json and the path of its PNG. */
export async function runVtk(scene, { mapper, frames, size, rotateDeg, threads, timeLimitS, timeoutS = 1800 }) {
  const out = path.join(BENCH_CACHE, 'vtk');
  mkdirSync(out, { recursive: true });
  const tag = `${scene.spec.name}-${mapper}`;
  const args = [
    path.join(ANCHOR, 'render.py'),
    scene.meshPath,
    '--mapper',
    mapper,
    '--size',
    String(size[0]),
    String(size[1]),
    '--tf',
    scene.tfPath,
    '--camera',
    scene.camPath,
    '--unit-distance',
    String(scene.spec.unitDistance),
    '--scalar',
    scene.spec.scalar,
    '--frames',
    String(frames),
    '--rotate',
    String(rotateDeg),
    '--window',
    'egl',
    '--out',
    path.join(out, `${tag}.png`),
    '--json',
    path.join(out, `${tag}.json`),
  ];
  if (threads) args.push('--threads', String(threads));
  if (timeLimitS) args.push('--time-limit', String(timeLimitS));
  await run(VTK_PYTHON, args, { timeout: timeoutS * 1000, maxBuffer: 1 << 24 });
  return { result: JSON.parse(readFileSync(path.join(out, `${tag}.json`), 'utf8')), png: path.join(out, `${tag}.png`) };
}

/** RGB bytes of a PNG (VTK's output), through the venv's Pillow. */
export async function readPngRgb(file) {
  const { stdout } = await run(
    VTK_PYTHON,
    [
      '-c',
      'import sys,numpy as n;from PIL import Image;sys.stdout.buffer.write(n.asarray(Image.open(sys.argv[1]).convert("RGB")).tobytes())',
      file,
    ],
    {
      encoding: 'buffer',
      maxBuffer: 1 << 26,
    },
  );
  return new Uint8Array(stdout);
}
