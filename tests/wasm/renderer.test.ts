// The WASM module under Node through the TS wrapper: loading, an analytic image,
// argument checks (ZSweepError codes) and keeping the previous state on failure.
import { readFileSync } from 'node:fs';
import { afterEach, beforeEach, describe, expect, test } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import { ZSweepRenderer } from '../../web/core/renderer';
import { loadMesh } from '../../web/loaders';
import type { CameraJSON, MeshData, TransferFunctionJSON } from '../../web/core/types';
import { GRAY_TF, REPO, mixedCells, unitCube } from './scenes';

/** Orthographic view of the unit cube straight down -z; the cube covers the middle half. */
const TOP: CameraJSON = { eye: [0.5, 0.5, 5], target: [0.5, 0.5, 0], up: [0, 1, 0], projection: 'orthographic', height: 2 };
const TAU = 2;
const UNIFORM: TransferFunctionJSON = { points: [[0, 1, 0.5, 0.25, TAU]] };

function codeOf(f: () => unknown): string {
  try {
    f();
  } catch (e) {
    expect(e).toBeInstanceOf(ZSweepError);
    return (e as ZSweepError).code;
  }
  throw new Error('expected a ZSweepError, nothing was thrown');
}

function errorOf(f: () => unknown): ZSweepError {
  try {
    f();
  } catch (e) {
    expect(e).toBeInstanceOf(ZSweepError);
    return e as ZSweepError;
  }
  throw new Error('expected a ZSweepError, nothing was thrown');
}

let r: ZSweepRenderer;
beforeEach(async () => {
  r = await ZSweepRenderer.create();
});
afterEach(() => r.dispose());

function cubeScene(size = 64): void {
  r.setMesh(unitCube());
  r.setTransferFunction(UNIFORM);
  r.setCamera(TOP);
  r.setOptions({ width: size, height: size });
}

describe('module and analytic image', () => {
  test('renders the uniform cube: alpha = 1 - exp(-tau L) inside, 0 outside', () => {
    cubeScene(64);
    const stats = r.render();
    expect(r.width).toBe(64);
    expect(r.height).toBe(64);
    expect(stats.cellsTotal).toBe(1);
    expect(stats.renderMs).toBeGreaterThanOrEqual(0);
    const f = r.readFloatPixels();
    const px = r.readPixels();
    expect(f.length).toBe(64 * 64 * 4);
    expect(px.length).toBe(64 * 64 * 4);
    const alpha = 1 - Math.exp(-TAU);
    for (let j = 0; j < 64; j++) {
      for (let i = 0; i < 64; i++) {
        const k = (j * 64 + i) * 4;
        const inside = i >= 17 && i <= 46 && j >= 17 && j <= 46;
        const outside = i < 15 || i > 48 || j < 15 || j > 48;
        if (inside) {
          expect(f[k + 3]).toBeCloseTo(alpha, 4);
          expect(f[k + 0]).toBeCloseTo(1 * alpha, 4);
          expect(f[k + 1]).toBeCloseTo(0.5 * alpha, 4);
          expect(f[k + 2]).toBeCloseTo(0.25 * alpha, 4);
          expect(px[k]).toBe(Math.floor(255 * alpha + 0.5));
        } else if (outside) {
          expect([f[k], f[k + 1], f[k + 2], f[k + 3]]).toEqual([0, 0, 0, 0]);
        }
      }
    }
  });

  test('the background shows through: colour = C + (1 - alpha) * background', () => {
    cubeScene(32);
    r.setOptions({ background: [0, 0, 1] });
    r.render();
    const px = r.readPixels();
    const centre = (16 * 32 + 16) * 4;
    const alpha = 1 - Math.exp(-TAU);
    expect(px[centre + 2]).toBe(Math.floor(255 * (0.25 * alpha + (1 - alpha)) + 0.5));
    expect(px[2]).toBe(255); // corner: background only
  });

  test('setMesh reports what the core counted', () => {
    const rep = r.setMesh(mixedCells());
    expect(rep.points).toBe(mixedCells().scalars.length);
    expect(rep.cells).toBe(9);
    expect(rep.cellCounts).toEqual({ tetra: 6, pyramid: 1, wedge: 1, hexahedron: 1 });
    expect(rep.triangles).toBeGreaterThan(0);
    expect(r.loadReport()).toEqual(rep);
  });

  test("skipInvisible leaves the image unchanged; threads are capped at the build's maxThreads", () => {
    const spx = loadMesh(readFileSync(`${REPO}public/data/spx.off`), { fileName: 'spx.off' });
    r.setMesh(spx);
    // tau = 0 below s = 0.6: the interior cells there are invisible.
    r.setTransferFunction({
      points: [
        [0.6, 1, 1, 1, 0],
        [0.6, 1, 0.5, 0, 1],
        [1, 0, 0.5, 1, 2],
      ],
    });
    r.setCamera({ eye: [20, 10, 14], target: [7.03, 3.47, -3.97], up: [0, 1, 0], projection: 'perspective', fovy: 40 });
    r.setOptions({ width: 64, height: 48, skipInvisible: true, threads: 4 });
    const skipping = r.render();
    const a = r.readFloatPixels();
    r.setOptions({ skipInvisible: false });
    const all = r.render();
    expect(r.readFloatPixels()).toEqual(a);
    expect(skipping.cellsSkippedInvisible).toBeGreaterThan(0);
    expect(all.cellsSkippedInvisible).toBe(0);
    // 1 in the single-thread module, 4 in the pthread one (Node picks it when dist/wasm-mt is built).
    expect(skipping.threadsUsed).toBe(Math.min(4, r.maxThreads));
    expect(codeOf(() => r.setOptions({ skipInvisible: 'no' as unknown as boolean }))).toBe('INVALID_ARGUMENT');
    expect(codeOf(() => r.setOptions({ threads: 0 }))).toBe('INVALID_ARGUMENT');
  });

  test('readPixels returns a fresh copy each time', () => {
    cubeScene(16);
    r.render();
    const a = r.readPixels();
    a.fill(7);
    const b = r.readPixels();
    expect(b[0]).toBe(0);
    expect(b.buffer).not.toBe(a.buffer);
  });

  test('heap views are re-read after memory growth', () => {
    cubeScene(32);
    r.render();
    const small = r.readPixels();
    r.setOptions({ width: 1600, height: 1600 }); // ~50 MB of framebuffers: memory must grow
    r.render();
    const big = r.readPixels();
    expect(big.length).toBe(1600 * 1600 * 4);
    const centre = (800 * 1600 + 800) * 4;
    expect(big[centre]).toBe(Math.floor(255 * (1 - Math.exp(-TAU)) + 0.5));
    r.setOptions({ width: 32, height: 32 });
    r.render();
    expect(r.readPixels()).toEqual(small);
  });

  test('two renderers in one module are independent', async () => {
    const other = await ZSweepRenderer.create();
    try {
      cubeScene(16);
      other.setMesh(unitCube());
      other.setTransferFunction({ points: [[0, 0, 1, 0, 0.5]] });
      other.setCamera(TOP);
      other.setOptions({ width: 8, height: 8 });
      other.render();
      r.render();
      expect(r.width).toBe(16);
      expect(other.width).toBe(8);
      expect(r.readPixels()[(8 * 16 + 8) * 4 + 1]).not.toBe(other.readPixels()[(4 * 8 + 4) * 4 + 1]);
    } finally {
      other.dispose();
    }
  });

  test('the glue uses no eval or new Function (runs under a strict CSP)', () => {
    const glue = readFileSync(`${REPO}dist/wasm/zsweep_core.js`, 'utf8');
    expect(glue).not.toMatch(/\beval\s*\(/);
    expect(glue).not.toMatch(/new\s+Function\b/);
    expect(glue).not.toMatch(/embind/i);
  });
});

describe('argument checks', () => {
  const tfCases: [string, unknown, RegExp][] = [
    ['NaN s', { points: [[NaN, 1, 1, 1, 1]] }, /points\[0\]\[0\]/],
    [
      'NaN tau',
      {
        points: [
          [0, 1, 1, 1, 1],
          [1, 1, 1, 1, NaN],
        ],
      },
      /points\[1\]\[4\]/,
    ],
    [
      'unsorted',
      {
        points: [
          [0.5, 1, 1, 1, 1],
          [0.2, 1, 1, 1, 1],
        ],
      },
      /sorted/,
    ],
    ['empty', { points: [] }, /non-empty/],
    ['colour above 1', { points: [[0, 1.5, 0, 0, 1]] }, /points\[0\]\[1\] \(r\)/],
    ['negative tau', { points: [[0, 1, 0, 0, -1]] }, /tau/],
    ['short point', { points: [[0, 1, 0, 0]] }, /points\[0\]/],
    ['string value', { points: [[0, '1', 0, 0, 1]] }, /points\[0\]\[1\]/],
    ['negative scale', { points: [[0, 1, 0, 0, 1]], scale: -2 }, /scale/],
    ['not an object', [1, 2], /object/],
  ];
  test.each(tfCases)('transfer function: %s', (_name, tf, message) => {
    const e = errorOf(() => r.setTransferFunction(tf as TransferFunctionJSON));
    expect(e.code).toBe('INVALID_TRANSFER_FUNCTION');
    expect(e.message).toMatch(message);
  });

  const camCases: [string, unknown, RegExp][] = [
    ['eye == target', { ...TOP, eye: [0.5, 0.5, 0] }, /differ/],
    ['up parallel', { ...TOP, up: [0, 0, 1] }, /parallel/],
    ['NaN eye', { ...TOP, eye: [0, NaN, 1] }, /"eye"\[1\]/],
    ['two-component target', { ...TOP, target: [0, 0] }, /"target"/],
    ['no height', { eye: [0, 0, 1], target: [0, 0, 0], up: [0, 1, 0], projection: 'orthographic' }, /"height"/],
    ['zero height', { ...TOP, height: 0 }, /"height"/],
    ['fovy 180', { eye: [0, 0, 1], target: [0, 0, 0], up: [0, 1, 0], projection: 'perspective', fovy: 180 }, /"fovy"/],
    ['unknown projection', { ...TOP, projection: 'fisheye' }, /"projection"/],
  ];
  test.each(camCases)('camera: %s', (_name, cam, message) => {
    const e = errorOf(() => r.setCamera(cam as CameraJSON));
    expect(e.code).toBe('INVALID_CAMERA');
    expect(e.message).toMatch(message);
  });

  test('render before any mesh is NO_MESH (from the core)', () => {
    r.setTransferFunction(UNIFORM);
    r.setCamera(TOP);
    const e = errorOf(() => r.render());
    expect(e.code).toBe('NO_MESH');
    expect(e.message.length).toBeGreaterThan(0);
    expect(codeOf(() => r.readPixels())).toBe('NO_MESH');
  });

  test('mesh: out-of-range vertex id, wrong sizes, wrong types, bad cell type, NaN', () => {
    const good = unitCube();
    const bad = (patch: Partial<MeshData>): MeshData => ({ ...good, ...patch });
    const e = errorOf(() => r.setMesh(bad({ connectivity: new Uint32Array([0, 1, 2, 3, 4, 5, 6, 8]) })));
    expect(e.code).toBe('INVALID_MESH');
    expect(e.message).toMatch(/connectivity\[7\] = 8/);
    expect(codeOf(() => r.setMesh(bad({ connectivity: new Uint32Array([0, 1, 2, 3]) })))).toBe('INVALID_MESH');
    expect(codeOf(() => r.setMesh(bad({ scalars: new Float32Array(7) })))).toBe('INVALID_MESH');
    expect(codeOf(() => r.setMesh(bad({ cellTypes: new Uint8Array([11]) })))).toBe('INVALID_MESH');
    const nanPoints = good.points.slice();
    nanPoints[4] = NaN;
    expect(errorOf(() => r.setMesh(bad({ points: nanPoints }))).message).toMatch(/points\[4\]/);
    const e2 = errorOf(() => r.setMesh(bad({ points: Array.from(good.points) as unknown as Float64Array })));
    expect(e2.code).toBe('INVALID_ARGUMENT');
    expect(e2.message).toMatch(/mesh\.points must be a Float64Array/);
    expect(codeOf(() => r.setMesh(null as unknown as MeshData))).toBe('INVALID_ARGUMENT');
  });

  test('options: bad values are INVALID_ARGUMENT; the core rejects what TS lets through', () => {
    expect(codeOf(() => r.setOptions({ width: 0 }))).toBe('INVALID_ARGUMENT');
    expect(codeOf(() => r.setOptions({ height: 1.5 }))).toBe('INVALID_ARGUMENT');
    expect(codeOf(() => r.setOptions({ integrator: 'fast' as 'exact' }))).toBe('INVALID_ARGUMENT');
    expect(codeOf(() => r.setOptions({ background: [0, 2, 0] }))).toBe('INVALID_ARGUMENT');
    expect(codeOf(() => r.setOptions({ reuseOrder: 1 as unknown as boolean }))).toBe('INVALID_ARGUMENT');
    expect(codeOf(() => r.setOptions({ widht: 3 } as never))).toBe('INVALID_ARGUMENT');
    // A size the TS side passes but the core refuses: the message comes back from C++.
    const e = errorOf(() => r.setOptions({ width: 100000 }));
    expect(['INVALID_ARGUMENT', 'OUT_OF_MEMORY']).toContain(e.code);
    expect(e.message.length).toBeGreaterThan(0);
    expect(r.options.width).toBe(512);
  });

  test('a disposed renderer throws', () => {
    const e = errorOf(() => {
      r.dispose();
      r.render();
    });
    expect(e.code).toBe('INVALID_ARGUMENT');
    expect(e.message).toMatch(/disposed/);
    r.dispose(); // twice is harmless
  });
});

describe('failed calls keep the previous state', () => {
  test('render after a failed setMesh / setTransferFunction / setCamera / setOptions gives the same image', () => {
    r.setMesh(mixedCells());
    r.setTransferFunction(GRAY_TF);
    r.setCamera({ eye: [2.75, 1.25, 9], target: [2.75, 1.25, 0.5], up: [0, 1, 0], projection: 'perspective', fovy: 40 });
    r.setOptions({ width: 48, height: 40 });
    r.render();
    const before = r.readPixels();
    const beforeF = r.readFloatPixels();
    expect(before.some((v, i) => i % 4 !== 3 && v > 0)).toBe(true);

    const bad = mixedCells();
    bad.connectivity[3] = 10_000;
    expect(codeOf(() => r.setMesh(bad))).toBe('INVALID_MESH');
    r.render();
    expect(r.readPixels()).toEqual(before);

    expect(
      codeOf(() =>
        r.setTransferFunction({
          points: [
            [1, 0, 0, 0, 1],
            [0, 0, 0, 0, 1],
          ],
        }),
      ),
    ).toBe('INVALID_TRANSFER_FUNCTION');
    expect(codeOf(() => r.setCamera({ ...TOP, projection: 'perspective' } as unknown as CameraJSON))).toBe('INVALID_CAMERA');
    expect(codeOf(() => r.setOptions({ width: 64, height: -1 }))).toBe('INVALID_ARGUMENT');
    expect(codeOf(() => r.setOptions({ width: 200000 }))).not.toBe('INTERNAL');
    r.render();
    expect(r.width).toBe(48);
    expect(r.height).toBe(40);
    expect(r.readPixels()).toEqual(before);
    expect(r.readFloatPixels()).toEqual(beforeF);
  });
});
