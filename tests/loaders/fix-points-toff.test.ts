/** An empty file, and a TOFF file cut short, say so. */
import { describe, it } from 'vitest';
import { loadMesh } from '../../web/loaders/index';
import { enc, expectZError } from './helpers';

describe('files that end early', () => {
  it('an empty file of any format: "the file is empty"', () => {
    for (const name of ['e.vtk', 'e.off', 'e.vtu', 'e.vti', 'e.msh', 'e.pvd']) {
      expectZError(() => loadMesh(new Uint8Array(0), { fileName: name }), 'PARSE_ERROR', `${name}: the file is empty`);
    }
  });

  it('a TOFF whose header promises more cells than the file holds, cut inside a cell line', () => {
    const pts = '0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n1 1 1 5\n';
    const cut = enc(`5 3\n${pts}0 1 2 3\n1 2 3`);
    expectZError(
      () => loadMesh(cut, { fileName: 'c.off' }),
      'PARSE_ERROR',
      'c.off: TOFF: the file is truncated: 1 of 3 cells present',
    );
    // Cut at the end of the last cell's line, without its line end: also cut.
    expectZError(
      () => loadMesh(enc(`5 2\n${pts}0 1 2 3\n1 2 3`), { fileName: 'd.off' }),
      'PARSE_ERROR',
      'd.off: TOFF: the file is truncated: 1 of 2 cells present',
    );
    // A short line with more lines after it is a malformed cell, not a cut.
    expectZError(
      () => loadMesh(enc(`5 3\n${pts}0 1 2 3\n1 2 3\n1 2 3 4\n`), { fileName: 'e.off' }),
      'PARSE_ERROR',
      'e.off: TOFF line 8: cell 1 has 3 point ids',
    );
  });
});
