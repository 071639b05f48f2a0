/**
 * Loading the module with options that cannot work gives a ZSweepError (issue 17: a missing
 * wasmUrl was a raw ENOENT), and a failed load does not stop a later good one. Its own file:
 * the module is cached per realm, so this must run before anything else loads it.
 */
import { describe, expect, test } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import { ZSweepRenderer } from '../../web/core/renderer';

describe('module loading errors', () => {
  test('a wasmUrl naming no file is INVALID_ARGUMENT naming it; the next create() still works', async () => {
    let err: unknown;
    try {
      await ZSweepRenderer.create({ wasmUrl: '/nonexistent/zsweep_core.wasm' });
    } catch (e) {
      err = e;
    }
    expect(err).toBeInstanceOf(ZSweepError);
    expect((err as ZSweepError).code).toBe('INVALID_ARGUMENT');
    expect((err as ZSweepError).message).toContain(
      'cannot read the WebAssembly module file:///nonexistent/zsweep_core.wasm: no such file',
    );
    const r = await ZSweepRenderer.create({ build: 'single' });
    expect(r.build).toBe('single');
    r.dispose();
  });
});
