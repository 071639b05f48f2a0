// One set of limits and one layout for JS and the core (issue 17): the module's
// zs_layout_json against web/core/abi.ts, the JS validation against the core's
// own verdict on hostile cameras and transfer functions, far orthographic eyes
// giving the near eye's image bit for bit, and the mesh warnings of setMesh.
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import createZSweepModule, { type ZSweepWasmExports } from '#zsweep-core';
import { LIMITS, WRAPPER_LAYOUT, layoutMismatch, type CoreLayout } from '../../web/core/abi';
import { ZSweepError } from '../../web/core/errors';
import { ZSweepRenderer } from '../../web/core/renderer';
import { parseCamera, parseTransferFunction } from '../../web/core/validate';
import type { CameraJSON, MeshData, TransferFunctionJSON } from '../../web/core/types';
import { loadMesh } from '../../web/loaders';
import { REPO, sharedData, unitCube } from './scenes';

/** The raw module, to ask the core without the wrapper's checks. */
let m: ZSweepWasmExports;
let handle = 0;
let scratch = 0;
beforeAll(async () => {
  m = await createZSweepModule({ wasmBinary: readFileSync(`${REPO}dist/wasm/zsweep_core.wasm`) });
  handle = m._zs_create();
  scratch = m._malloc(8 * 64);
});
afterAll(() => {
  m._free(scratch);
  m._zs_destroy(handle);
});

function cString(ptr: number): string {
  let end = ptr;
  while (m.HEAPU8[end] !== 0) end++;
  return new TextDecoder().decode(m.HEAPU8.slice(ptr, end));
}

function coreLayout(): CoreLayout {
  return JSON.parse(cString(m._zs_layout_json!() >>> 0)) as CoreLayout;
}

/** The core's verdict on a camera given as the contract's fields (no JS checks). */
function coreAcceptsCamera(c: {
  eye: number[];
  target: number[];
  up: number[];
  projection: string;
  height?: number;
  fovy?: number;
}): string | null {
  const L = WRAPPER_LAYOUT.camera;
  const v = new Float64Array(L.length);
  L.forEach((name, i) => {
    const xyz = { X: 0, Y: 1, Z: 2 }[name.slice(-1)] ?? -1;
    if (name.startsWith('eye')) v[i] = c.eye[xyz];
    else if (name.startsWith('target')) v[i] = c.target[xyz];
    else if (name.startsWith('up')) v[i] = c.up[xyz];
    else if (name === 'projection') v[i] = c.projection === 'orthographic' ? 0 : 1;
    else if (name === 'height') v[i] = c.height ?? 2;
    else if (name === 'fovy') v[i] = c.fovy ?? 30;
  });
  m.HEAPU8.set(new Uint8Array(v.buffer), scratch);
  return m._zs_set_camera(handle, scratch) === 0 ? null : cString(m._zs_last_error_message(handle) >>> 0);
}

function jsAccepts(f: () => unknown): string | null {
  try {
    f();
    return null;
  } catch (e) {
    expect(e).toBeInstanceOf(ZSweepError);
    return (e as Error).message;
  }
}

describe('one layout', () => {
  test("the module's layouts, limits and defaults are the wrapper's", () => {
    expect(coreLayout()).toEqual(WRAPPER_LAYOUT);
    expect(layoutMismatch(coreLayout())).toBeNull();
  });

  test('a module that differs by one field name is named', () => {
    const core = coreLayout();
    core.stats = [...core.stats];
    [core.stats[1], core.stats[2]] = [core.stats[2], core.stats[1]];
    expect(layoutMismatch(core)).toBe('stats[1] is sortMs, expected renderMs');
    const lim = coreLayout();
    lim.limits.maxTransferFunctionPoints += 1;
    expect(layoutMismatch(lim)).toMatch(/^limits\.maxTransferFunctionPoints is /);
  });
});

describe('one validation: JS refuses exactly what the core refuses', () => {
  const base = { eye: [0, 0, 5], target: [0, 0, 0], up: [0, 1, 0] };
  const cameras: Record<string, Record<string, unknown>> = {
    'up of length 1e-300': { ...base, up: [0, 1e-300, 0], projection: 'orthographic', height: 2 },
    'up zero': { ...base, up: [0, 0, 0], projection: 'orthographic', height: 2 },
    'up at sine 1e-11': { ...base, up: [0, 1e-11, 1], projection: 'orthographic', height: 2 },
    'up at sine 1e-13': { ...base, up: [0, 1e-13, 1], projection: 'orthographic', height: 2 },
    'fovy 0.9e-6': { ...base, projection: 'perspective', fovy: 0.9e-6 },
    'fovy 1e-6': { ...base, projection: 'perspective', fovy: 1e-6 },
    'fovy 179.9': { ...base, projection: 'perspective', fovy: 179.9 },
    'fovy 180': { ...base, projection: 'perspective', fovy: 180 },
    'height 1e-300': { ...base, projection: 'orthographic', height: 1e-300 },
    'eye at 1e100': { ...base, eye: [0, 0, 1e100], projection: 'orthographic', height: 2 },
    'eye at 1.1e100': { ...base, eye: [0, 0, 1.1e100], projection: 'orthographic', height: 2 },
    'target at -2e100': { ...base, target: [0, 0, -2e100], projection: 'orthographic', height: 2 },
    'eye = target': { ...base, eye: [0, 0, 0], projection: 'orthographic', height: 2 },
    'eye 1e-200 from target': { ...base, eye: [0, 0, 1e-200], projection: 'orthographic', height: 2 },
  };
  for (const [name, cam] of Object.entries(cameras)) {
    test(name, () => {
      const js = jsAccepts(() => parseCamera(cam));
      const core = coreAcceptsCamera(cam as Parameters<typeof coreAcceptsCamera>[0]);
      expect({ js: js !== null, core: core !== null }).toEqual({ js: core !== null, core: core !== null });
      if (js) expect(js).not.toMatch(/0\.000000/);
    });
  }

  test('the transfer-function limit is the same in JS and in the core', () => {
    const pts = (n: number): number[] => Array.from({ length: n * 5 }, (_, i) => (i % 5 === 0 ? i / 5 : 0.5));
    for (const n of [LIMITS.maxTransferFunctionPoints, LIMITS.maxTransferFunctionPoints + 1]) {
      const flat = new Float64Array(pts(n));
      const p = m._malloc(flat.byteLength);
      m.HEAPU8.set(new Uint8Array(flat.buffer), p);
      const status = m._zs_set_transfer_function(handle, p, n, 1);
      m._free(p);
      const tf: TransferFunctionJSON = { points: [] };
      for (let i = 0; i < n; i++) tf.points.push([i, 0.5, 0.5, 0.5, 0.5]);
      const js = jsAccepts(() => parseTransferFunction(tf));
      expect({ n, js: js === null, core: status === 0 }).toEqual({
        n,
        js: n <= LIMITS.maxTransferFunctionPoints,
        core: n <= LIMITS.maxTransferFunctionPoints,
      });
      if (js) expect(js).toBe(`transfer function has ${n} points, more than the limit of ${LIMITS.maxTransferFunctionPoints}`);
      if (status !== 0) expect(cString(m._zs_last_error_message(handle) >>> 0)).toBe(js);
    }
  });
});

describe('renders', () => {
  let r: ZSweepRenderer;
  let notch: MeshData;
  beforeAll(async () => {
    r = await ZSweepRenderer.create({ build: 'single' });
    const path = sharedData('notch_stress/notch_stress.vtk');
    notch = loadMesh(readFileSync(path), { fileName: path });
  });
  afterAll(() => r.dispose());

  function tfOf(mesh: MeshData, n: number, tau: number): TransferFunctionJSON {
    const [lo, hi] = mesh.scalarRange;
    const points: TransferFunctionJSON['points'] = [];
    for (let i = 0; i < n; i++) {
      const t = n === 1 ? 0 : i / (n - 1);
      points.push([lo + t * (hi - lo), t, 0.6 - 0.4 * t, 1 - t, tau * (0.3 + t)]);
    }
    return { points };
  }

  /** An orthographic camera on the axis through the mesh's centre along dir, dist from it. */
  function axisCamera(mesh: MeshData, dir: number[], dist: number): CameraJSON {
    const b = mesh.bounds;
    const c = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2];
    const l = Math.hypot(...dir);
    const radius = Math.hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]) / 2;
    return {
      eye: c.map((v, i) => v - (dir[i] / l) * dist),
      target: c,
      up: [0, 1, 0],
      projection: 'orthographic',
      height: 1.1 * radius,
    };
  }

  test('far orthographic eyes (1e3 to 1e20) give the near eye image bit for bit', () => {
    const b = notch.bounds;
    const radius = Math.hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]) / 2;
    r.setMesh(notch);
    r.setTransferFunction(tfOf(notch, 4, 100));
    r.setOptions({ width: 96, height: 48 });
    for (const dir of [
      [0.2, 0.3, -1],
      [0, 0, -1],
    ]) {
      r.setCamera(axisCamera(notch, dir, 1.5 * radius)); // just outside the bounding sphere
      r.render();
      const near8 = r.readPixels();
      const nearF = r.readFloatPixels();
      const lit = near8.filter((v, i) => i % 4 === 0 && v > 0).length;
      expect(lit).toBeGreaterThan(96 * 48 * 0.3); // the plate, seen face on, covers much of the image
      for (const dist of [1e3, 1e13, 1e16, 1e20]) {
        r.setCamera(axisCamera(notch, dir, dist));
        r.render();
        expect({ dir, dist, same8: Buffer.compare(Buffer.from(r.readPixels()), Buffer.from(near8)) === 0 }).toEqual({
          dir,
          dist,
          same8: true,
        });
        expect({
          dir,
          dist,
          sameFloat: Buffer.compare(Buffer.from(r.readFloatPixels().buffer), Buffer.from(nearF.buffer)) === 0,
        }).toEqual({ dir, dist, sameFloat: true });
      }
    }
  });

  // The worst case per pixel: the cube seen along its diagonal, where the scalar
  // (x + y + z) / 3 runs through all of [0, 1], so a central ray crosses every point.
  test('a transfer function at the limit renders (cost printed); one more point is refused', () => {
    const cube = unitCube();
    r.setMesh(cube);
    r.setOptions({ width: 128, height: 128 });
    r.setCamera({ eye: [3, 3, 3], target: [0.5, 0.5, 0.5], up: [0, 0, 1], projection: 'orthographic', height: 1.8 });
    const tf = tfOf(cube, LIMITS.maxTransferFunctionPoints, 2);
    r.setTransferFunction(tf);
    const t0 = performance.now();
    const stats = r.render();
    const ms = performance.now() - t0;
    console.log(
      `transfer function of ${LIMITS.maxTransferFunctionPoints} points, 128x128 unit cube along its diagonal: ${ms.toFixed(0)} ms (render ${stats.renderMs.toFixed(0)} ms)`,
    );
    expect(r.readPixels().filter((v, i) => i % 4 === 0 && v > 0).length).toBeGreaterThan(128 * 128 * 0.3);
    tf.points.push([tf.points[tf.points.length - 1][0] + 1, 1, 1, 1, 1]);
    expect(() => r.setTransferFunction(tf)).toThrow(/more than the limit of/);
  }, 120_000);

  test('setMesh warns of zero-volume cells and of cells that overlap and cancel, not of a real mesh', () => {
    expect(r.setMesh(notch).warnings).toEqual([]);
    const cube = unitCube();
    const twice: MeshData = {
      ...cube,
      cellTypes: new Uint8Array([12, 12]),
      connectivity: new Uint32Array([...cube.connectivity, ...cube.connectivity]),
    };
    const rep = r.setMesh(twice);
    expect(rep.enclosedVolume).toBeCloseTo(0, 12);
    expect(rep.cellsVolume).toBeCloseTo(2, 12);
    expect(rep.warnings?.join('\n')).toMatch(/encloses 0(\.00)?% of its cells' volume .*overlap and cancel/);
    const flat: MeshData = { ...cube, points: cube.points.map((v, i) => (i % 3 === 2 ? 0 : v)) };
    expect(r.setMesh(flat).warnings).toEqual(['every cell (1) has zero volume: the image shows only the background']);
  });
});
