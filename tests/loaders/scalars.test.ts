/** scalars.ts: ParaView's labels, the default choice, and bounds on what a file may claim. */
import { describe, expect, it } from 'vitest';
import { finalizeMesh } from '../../web/loaders/mesh';
import type { ParsedMesh, ScalarArrayInfo } from '../../web/loaders/mesh';
import { loadMesh } from '../../web/loaders/index';
import { tetMesh } from './fix-points-mesh';
import { expectZError } from './helpers';

const tet = (arrays: ScalarArrayInfo[]): ParsedMesh => tetMesh({ arrays });

describe('scalar labels and choice', () => {
  const U: ScalarArrayInfo = {
    name: 'U',
    association: 'point',
    components: 3,
    read: () => Float64Array.from([3, 4, 0, 0, 0, 0, 1, 0, 0, 0, 0, 2]),
  };
  const T: ScalarArrayInfo = { name: 'T', association: 'point', components: 6, read: () => new Float64Array(24).fill(1) };
  const c: ScalarArrayInfo = { name: 'c', association: 'cell', read: () => Float64Array.from([7]) };
  it('a vector offers its magnitude and X/Y/Z, a symmetric tensor its six components, as ParaView names them', () => {
    const m = finalizeMesh(tet([U, T, c]), {});
    expect(m.report.availableScalars).toEqual([
      'U (Magnitude)',
      'U (X)',
      'U (Y)',
      'U (Z)',
      'T (Magnitude)',
      'T (XX)',
      'T (YY)',
      'T (ZZ)',
      'T (XY)',
      'T (YZ)',
      'T (XZ)',
      'c',
    ]);
    // No one-component point array: the first vector's magnitude.
    expect(m.report.scalarName).toBe('U (Magnitude)');
    expect(Array.from(m.scalars)).toEqual([5, 0, 1, 2]);
    expect(Array.from(finalizeMesh(tet([U, c]), { scalar: 'U (Y)' }).scalars)).toEqual([4, 0, 0, 0]);
    // A plain vector name picks its magnitude.
    expect(Array.from(finalizeMesh(tet([U]), { scalar: 'U' }).scalars)).toEqual([5, 0, 1, 2]);
  });
  it('a one-component point array comes before a vector; a cell array is averaged only when nothing else exists', () => {
    const p: ScalarArrayInfo = { name: 'p', association: 'point', read: () => Float64Array.from([1, 2, 3, 4]) };
    expect(finalizeMesh(tet([U, p, c]), {}).report.scalarName).toBe('p');
    const onlyCell = finalizeMesh(tet([c]), {});
    expect(onlyCell.report.scalarName).toBe('c');
    expect(Array.from(onlyCell.scalars)).toEqual([7, 7, 7, 7]);
  });
  it('an array claiming more components than the limit is refused before any label is made', () => {
    const huge: ScalarArrayInfo = { name: 'h', association: 'point', components: 1e12, read: () => new Float64Array(0) };
    expectZError(
      () => finalizeMesh(tet([huge]), {}),
      'UNSUPPORTED_FORMAT',
      "array 'h' has 1000000000000 components; zsweep reads 1 to 1024",
    );
  });
  it('a tuple count that does not match the points is an error naming the array', () => {
    const short: ScalarArrayInfo = { name: 'U', association: 'point', components: 3, read: () => new Float64Array(9) };
    expectZError(
      () => finalizeMesh(tet([short]), {}),
      'INVALID_MESH',
      "array 'U (Magnitude)' has 9 values for 4 tuples of 3 components",
    );
  });
});

describe('a long run of letters where a number is expected', () => {
  it('is refused quickly without reading the run whole', () => {
    const head = '# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n';
    const bytes = new TextEncoder().encode(head + 'n'.repeat(20_000_000));
    const t = performance.now();
    expectZError(() => loadMesh(bytes), 'PARSE_ERROR', 'expected');
    console.log(`20 MB of letters refused in ${(performance.now() - t).toFixed(0)} ms`);
  });
});
