// The WASM build under Node gives the same images as the native build, to within
// 1/255: each scene is rendered by the wrapper and, from a dump of the same
// scene, by tests/native-render/render_native.cpp (built by npm run build:native).
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, expect, test } from 'vitest';
import { ZSweepRenderer } from '../../web/core/renderer';
import type { CameraJSON, MeshData, RenderOptions, TransferFunctionJSON } from '../../web/core/types';
import { loadMesh } from '../../web/loaders';
import { GRAY_TF, REPO, dumpScene, frame, mixedCells, nativeRenderer, sharedData } from './scenes';

let dir: string;
let r: ZSweepRenderer;
beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'zsweep-parity-'));
  r = await ZSweepRenderer.create();
});
afterAll(() => {
  r?.dispose();
  rmSync(dir, { recursive: true, force: true });
});

function rangeTf(mesh: MeshData): TransferFunctionJSON {
  const [lo, hi] = mesh.scalarRange;
  const d = Math.hypot(mesh.bounds[1] - mesh.bounds[0], mesh.bounds[3] - mesh.bounds[2], mesh.bounds[5] - mesh.bounds[4]);
  const s = (t: number): number => lo + t * (hi - lo);
  return {
    points: [
      [s(0), 0.23, 0.3, 0.75, 0],
      [s(0.3), 0.23, 0.3, 0.75, 0.4],
      [s(0.5), 0.87, 0.87, 0.87, 1.2],
      [s(0.5), 0.9, 0.6, 0.2, 0.3],
      [s(1), 0.7, 0.02, 0.15, 2],
    ],
    scale: 4 / d,
  };
}

function compare(name: string, mesh: MeshData, tf: TransferFunctionJSON, cam: CameraJSON, opts: Partial<RenderOptions>): void {
  r.setMesh(mesh);
  r.setTransferFunction(tf);
  r.setCamera(cam);
  r.setOptions({ width: 96, height: 80, integrator: 'exact', background: [0, 0, 0], ...opts });
  r.render();
  const wasm = r.readPixels();
  const wasmF = r.readFloatPixels();

  const scene = join(dir, `${name}.bin`);
  writeFileSync(scene, dumpScene(mesh, tf, cam, r.options));
  execFileSync(nativeRenderer(), [scene, join(dir, `${name}.rgba`), join(dir, `${name}.f32`)], { stdio: 'pipe' });
  const native = new Uint8Array(readFileSync(join(dir, `${name}.rgba`)));
  const nb = readFileSync(join(dir, `${name}.f32`));
  const nativeF = new Float32Array(nb.buffer, nb.byteOffset, nb.byteLength / 4);

  expect(native.length).toBe(wasm.length);
  let maxDiff = 0;
  let maxDiffF = 0;
  let lit = 0;
  for (let i = 0; i < wasm.length; i++) {
    maxDiff = Math.max(maxDiff, Math.abs(wasm[i] - native[i]));
    maxDiffF = Math.max(maxDiffF, Math.abs(wasmF[i] - nativeF[i]));
    if (i % 4 !== 3 && wasm[i] > 8) lit++;
  }
  // The scene must show something, or the comparison proves nothing.
  expect(lit).toBeGreaterThan(wasm.length / 40);
  expect(maxDiff).toBeLessThanOrEqual(1);
  expect(maxDiffF).toBeLessThanOrEqual(1 / 255);
}

test('SPX (TOFF, tetrahedra), orthographic', () => {
  const mesh = loadMesh(readFileSync(`${REPO}public/data/spx.off`), { fileName: 'spx.off' });
  compare('spx-ortho', mesh, rangeTf(mesh), frame(mesh.bounds, [0.3, 0.4, 1], 'orthographic'), {});
});

test('SPX, perspective, paper integrator, background', () => {
  const mesh = loadMesh(readFileSync(`${REPO}public/data/spx.off`), { fileName: 'spx.off' });
  compare('spx-persp', mesh, rangeTf(mesh), frame(mesh.bounds, [-1, 0.5, 0.7], 'perspective'), {
    integrator: 'paper',
    background: [0.1, 0.2, 0.3],
  });
});

test('mixed cells (tetra, pyramid, wedge, warped hexahedron), perspective', () => {
  const mesh = mixedCells();
  compare('mixed', mesh, GRAY_TF, frame(mesh.bounds, [0.4, -0.6, 1], 'perspective'), { width: 120, height: 60 });
});

test('notch stress (real hexahedra + wedges), perspective', () => {
  const path = sharedData('notch_stress/notch_stress.vtk');
  const mesh = loadMesh(readFileSync(path), { fileName: path });
  const [lo, hi] = mesh.scalarRange;
  const s = (t: number): number => lo + t * (hi - lo);
  // A 0.4 x 0.1 x 0.01 plate seen face on: tau ~ 100 per unit shows its 0.01 thickness.
  const tf: TransferFunctionJSON = {
    points: [
      [s(0), 0.2, 0.3, 0.8, 60],
      [s(0.1), 0.3, 0.8, 0.5, 120],
      [s(0.4), 0.9, 0.8, 0.2, 200],
      [s(1), 0.9, 0.1, 0.1, 400],
    ],
  };
  compare('notch', mesh, tf, frame(mesh.bounds, [0.1, -0.3, 1], 'perspective'), { width: 160, height: 64 });
});
