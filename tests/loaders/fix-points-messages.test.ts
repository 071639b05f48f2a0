/** finalizeMesh's messages: every cell hidden, plural cell counts, a time step of a one-step file. */
import { describe, expect, it } from 'vitest';
import { cellTypeCount } from '../../web/loaders/celltypes';
import { loadMesh } from '../../web/loaders/index';
import { finalizeMesh } from '../../web/loaders/mesh';
import { tetMesh as tet } from './fix-points-mesh';
import { enc, expectZError } from './helpers';

describe('messages', () => {
  it('one tetra with vtkGhostType 32: "all 1 3D cells are hidden", not "no 3D cells"', () => {
    const head =
      '# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n';
    const ghost = `${head}CELL_DATA 1\nFIELD FieldData 1\nvtkGhostType 1 1 unsigned_char\n32\n`;
    expectZError(
      () => loadMesh(enc(ghost), { fileName: 'g.vtk' }),
      'INVALID_MESH',
      'g.vtk: all 1 3D cells are hidden (blanked or ghost cells)',
    );
    // A hidden triangle beside hidden tetras: only the 3D cells are counted.
    const m = tet({
      cellTypes: Uint8Array.from([10, 10, 5]),
      offsets: Uint32Array.from([0, 4, 8, 11]),
      connectivity: Uint32Array.from([0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2]),
      hiddenCells: Uint8Array.from([1, 1, 1]),
    });
    expectZError(() => finalizeMesh(m, {}), 'INVALID_MESH', 'all 2 3D cells are hidden (blanked or ghost cells)');
  });

  it('cell counts in messages are plural', () => {
    const lines = tet({
      cellTypes: new Uint8Array(127).fill(3),
      offsets: Uint32Array.from({ length: 128 }, (_, i) => 2 * i),
      connectivity: new Uint32Array(254),
    });
    expectZError(() => finalizeMesh(lines, {}), 'UNSUPPORTED_FORMAT', 'the file has no 3D cells (127 lines)');
    expect([
      cellTypeCount(1, 3),
      cellTypeCount(2, 12),
      cellTypeCount(3, 1),
      cellTypeCount(2, 24),
      cellTypeCount(2, 42),
      cellTypeCount(2, 200),
    ]).toEqual([
      '1 line',
      '2 hexahedra',
      '3 vertices',
      '2 quadratic tetras',
      '2 polyhedra',
      '2 of type 200 (not a VTK cell type)',
    ]);
    const m = finalizeMesh(
      tet({
        cellTypes: Uint8Array.from([10, 5, 5]),
        offsets: Uint32Array.from([0, 4, 7, 10]),
        connectivity: Uint32Array.from([0, 1, 2, 3, 0, 1, 2, 1, 2, 3]),
      }),
      {},
    );
    expect(m.report.warnings).toContain('2 lower-dimensional cells left out (2 triangles): zsweep renders volumes');
  });

  it('a time step past 0 of a file with one is refused with the Gmsh wording', () => {
    expectZError(() => finalizeMesh(tet(), { timeStep: 5 }), 'INVALID_ARGUMENT', 'time step 5: the file has one (0)');
    expect(finalizeMesh(tet(), { timeStep: 0 }).report.cells).toBe(1);
    const off = enc('4 1\n0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n0 1 2 3\n');
    expectZError(
      () => loadMesh(off, { fileName: 't.off', timeStep: 5 }),
      'INVALID_ARGUMENT',
      't.off: time step 5: the file has one (0)',
    );
  });
});
