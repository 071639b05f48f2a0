/**
 * Inputs the loader fuzzers once broke the invariant with (fuzz/regressions/loaders; see
 * fuzz/README.md for what each one did), replayed through the same invariant.
 */
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { REPO } from '../loaders/helpers';
import { FORMATS, type MeshFormat } from '../../web/loaders/index';
import { checkLoad } from './invariants';

const dir = join(REPO, 'fuzz/regressions/loaders');
const files = readdirSync(dir)
  .filter((f) => !f.startsWith('.'))
  .sort();

describe('loader fuzz regressions', () => {
  it('are there', () => expect(files.length).toBeGreaterThan(0));
  for (const f of files) {
    it(f, () => {
      const bytes = readFileSync(join(dir, f));
      checkLoad(bytes, { fileName: f }, /\.(p?vt[uisr]|vtm|pvd)$/.test(f));
      for (const format of Object.keys(FORMATS) as MeshFormat[]) checkLoad(bytes, { format }, true);
    });
  }
});
