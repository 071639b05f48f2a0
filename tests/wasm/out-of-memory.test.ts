// Exhausting the 4 GB WebAssembly memory comes back as OUT_OF_MEMORY (a status,
// not an abort), and the renderers go on working with their previous state.
// Its own file: vitest gives it a fresh module, whose memory stays grown after.
import { expect, test } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import { ZSweepRenderer } from '../../web/core/renderer';
import { GRAY_TF, mixedCells } from './scenes';

const CAMERA = { eye: [2.75, 1.25, 9], target: [2.75, 1.25, 0.5], up: [0, 1, 0], projection: 'perspective', fovy: 40 } as const;

async function scene(): Promise<ZSweepRenderer> {
  const r = await ZSweepRenderer.create();
  r.setMesh(mixedCells());
  r.setTransferFunction(GRAY_TF);
  r.setCamera({ ...CAMERA, eye: [...CAMERA.eye], target: [...CAMERA.target], up: [...CAMERA.up] });
  r.setOptions({ width: 40, height: 30 });
  return r;
}

function oomOf(f: () => unknown): ZSweepError | undefined {
  try {
    f();
  } catch (e) {
    expect(e).toBeInstanceOf(ZSweepError);
    expect((e as ZSweepError).code).toBe('OUT_OF_MEMORY');
    return e as ZSweepError;
  }
  return undefined;
}

test('buffers larger than a 32-bit std::vector holds are OUT_OF_MEMORY', async () => {
  const r = await scene();
  try {
    r.render();
    const before = r.readPixels();
    const memBefore = r.memoryBytes;
    // 16384^2 float RGBA is 4 GiB: more than the whole address space.
    const e = oomOf(() => {
      r.setOptions({ width: 16384, height: 16384 });
      r.render();
    });
    expect(e).toBeDefined();
    expect(e!.message).toMatch(/16384x16384.*memory/);
    // Refused before allocating: no half-grown 1 GiB 8-bit framebuffer is left behind.
    expect(r.memoryBytes - memBefore).toBeLessThan(64 * 2 ** 20);
    r.setOptions({ width: 40, height: 30 });
    r.render();
    expect(r.readPixels()).toEqual(before);
  } finally {
    r.dispose();
  }
}, 120_000);

test('memory that cannot grow any further is OUT_OF_MEMORY, and rendering goes on', async () => {
  // Each renderer keeps a 7000 x 7000 image (~1 GB of framebuffers): four of them
  // cannot fit in 4 GB, so some render must fail to grow memory.
  const first = await scene();
  first.render();
  const before = first.readPixels();
  const big: ZSweepRenderer[] = [];
  let failure: ZSweepError | undefined;
  try {
    for (let i = 0; i < 5 && !failure; i++) {
      const r = await scene();
      big.push(r);
      r.setOptions({ width: 7000, height: 7000 });
      failure = oomOf(() => r.render());
    }
    expect(failure).toBeDefined();
    expect(failure!.message.length).toBeGreaterThan(0);
    // Every renderer is still usable; the small one renders exactly as before.
    first.render();
    expect(first.readPixels()).toEqual(before);
    for (const r of big) {
      r.setOptions({ width: 40, height: 30 });
      r.render();
      expect(r.readPixels()).toEqual(before);
    }
  } finally {
    for (const r of big) r.dispose();
    first.dispose();
  }
}, 180_000);

test('a frame over memoryBudgetBytes is refused before allocating, and nothing is lost', async () => {
  const r = await scene();
  try {
    r.render();
    const before = r.readPixels();
    const memBefore = r.memoryBytes;
    r.setOptions({ memoryBudgetBytes: 1024 });
    expect(r.options.memoryBudgetBytes).toBe(1024);
    const e = oomOf(() => r.render());
    expect(e).toBeDefined();
    expect(e!.message).toMatch(/needs about \d+ MiB, more than the memory budget of 1024 bytes/);
    expect(r.memoryBytes).toBe(memBefore);
    expect(r.readPixels()).toEqual(before);
    // A budget the frame fits in, then none: the same image as before.
    r.setOptions({ memoryBudgetBytes: 2 ** 30 });
    r.render();
    expect(r.readPixels()).toEqual(before);
    r.setOptions({ memoryBudgetBytes: 0 });
    r.render();
    expect(r.readPixels()).toEqual(before);
    for (const bad of [-1, Number.NaN, Infinity, '1e6']) {
      expect(() => r.setOptions({ memoryBudgetBytes: bad as number })).toThrow(/memoryBudgetBytes/);
    }
    expect(r.options.memoryBudgetBytes).toBe(0);
  } finally {
    r.dispose();
  }
}, 120_000);
