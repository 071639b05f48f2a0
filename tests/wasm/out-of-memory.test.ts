// Exhausting the 4 GB WebAssembly memory comes back as OUT_OF_MEMORY (a status,
// not an abort), and the renderer goes on working with its previous state.
// Its own file: vitest gives it a fresh module whose memory stays grown after.
import { expect, test } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import { ZSweepRenderer } from '../../web/core/renderer';
import { GRAY_TF, mixedCells } from './scenes';

test('an image too large for WebAssembly memory is OUT_OF_MEMORY, then rendering goes on', async () => {
  const r = await ZSweepRenderer.create();
  try {
    r.setMesh(mixedCells());
    r.setTransferFunction(GRAY_TF);
    r.setCamera({ eye: [2.75, 1.25, 9], target: [2.75, 1.25, 0.5], up: [0, 1, 0], projection: 'perspective', fovy: 40 });
    r.setOptions({ width: 40, height: 30 });
    r.render();
    const before = r.readPixels();

    // Two sizes: one whose buffers exceed what a 32-bit std::vector can hold, one
    // that fits the address space but not the memory left to grow into.
    for (const size of [16384, 7000]) {
      let error: unknown;
      try {
        r.setOptions({ width: size, height: size });
        r.render();
      } catch (e) {
        error = e;
      }
      expect(error).toBeInstanceOf(ZSweepError);
      expect((error as ZSweepError).code).toBe('OUT_OF_MEMORY');
    }

    r.setOptions({ width: 40, height: 30 });
    r.render();
    expect(r.readPixels()).toEqual(before);
    // A second renderer in the same module still works too.
    const other = await ZSweepRenderer.create();
    other.dispose();
  } finally {
    r.dispose();
  }
}, 120_000);
