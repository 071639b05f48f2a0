// The pthread module (dist/wasm-mt) under Node: image tiles on Worker threads
// give exactly the single-thread module's image, threads are capped at the
// pool, typed C++ exceptions still map to OUT_OF_MEMORY, and reading the image
// works after a Worker grew the shared memory.
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, test } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import { ZSweepRenderer } from '../../web/core/renderer';
import { loadMesh } from '../../web/loaders';
import type { MeshData } from '../../web/core/types';
import { REPO } from './scenes';

const TF = {
  points: [
    [0.2, 0.1, 0.3, 1, 0.05],
    [0.6, 1, 0.8, 0.1, 0.6],
    [1, 1, 0.1, 0, 1.5],
  ] as [number, number, number, number, number][],
};
const CAMERA = { eye: [20, 10, 14], target: [7.03, 3.47, -3.97], up: [0, 1, 0], projection: 'perspective', fovy: 40 } as const;

let spx: MeshData;
let mt: ZSweepRenderer;
let st: ZSweepRenderer;

function setup(r: ZSweepRenderer, width: number, height: number): void {
  r.setMesh(spx);
  r.setTransferFunction(TF);
  r.setCamera({ ...CAMERA, eye: [...CAMERA.eye], target: [...CAMERA.target], up: [...CAMERA.up] });
  r.setOptions({ width, height });
}

beforeAll(async () => {
  spx = loadMesh(readFileSync(`${REPO}public/data/spx.off`), { fileName: 'spx.off' });
  mt = await ZSweepRenderer.create({ build: 'pthreads' });
  st = await ZSweepRenderer.create({ build: 'single' });
}, 60_000);
afterAll(() => {
  mt?.dispose();
  st?.dispose();
});

describe('pthread module', () => {
  test('is the build asked for, with the calling thread plus a pool of 4 Workers', () => {
    expect(mt.build).toBe('pthreads');
    expect(mt.maxThreads).toBe(5);
    expect(st.build).toBe('single');
    expect(st.maxThreads).toBe(1);
  });

  test('1, 2, 4 threads give the single-thread image exactly; more are capped', () => {
    setup(st, 160, 120);
    st.setOptions({ threads: 4 });
    expect(st.render().threadsUsed).toBe(1);
    const ref = st.readFloatPixels();
    setup(mt, 160, 120);
    for (const threads of [1, 2, 4, 9]) {
      mt.setOptions({ threads });
      const stats = mt.render();
      expect(stats.threadsUsed).toBe(Math.min(threads, 5));
      expect(mt.readFloatPixels()).toEqual(ref);
    }
  });

  test('a buffer too large for 32-bit memory is OUT_OF_MEMORY (a typed catch) and the state is kept', () => {
    setup(mt, 40, 30);
    mt.render();
    const before = mt.readPixels();
    let err: unknown;
    try {
      mt.setOptions({ width: 16384, height: 16384 });
      mt.render();
    } catch (e) {
      err = e;
    }
    expect(err).toBeInstanceOf(ZSweepError);
    expect((err as ZSweepError).code).toBe('OUT_OF_MEMORY');
    mt.setOptions({ width: 40, height: 30 });
    mt.render();
    expect(mt.readPixels()).toEqual(before);
  });

  test('pixels read after Workers grew the shared memory are the whole image', () => {
    // Large enough that the tiles' pixel lists grow memory while Workers run.
    setup(st, 1000, 800);
    st.render();
    const ref = st.readPixels();
    setup(mt, 1000, 800);
    mt.setOptions({ threads: 4 });
    mt.render();
    const px = mt.readPixels();
    expect(px.length).toBe(1000 * 800 * 4);
    expect(px).toEqual(ref);
  }, 60_000);
});
