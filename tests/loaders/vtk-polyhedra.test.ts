/**
 * Legacy VTK polyhedra (VTK 42): the 4.2 form (a CELLS entry [n, nFaces, nPts0, ids...]) and
 * the 5.1 form vtkUnstructuredGridWriter 9.x writes (the same face stream inside
 * CONNECTIVITY), ASCII and binary. Fixtures by tests/loaders/gen/legacy_vtk.py, with the faces
 * VTK's own reader sees in each (<name>.faces.json).
 */
import { describe, expect, it } from 'vitest';
import { loadMesh, parseLegacyVtk } from '../../web/loaders/index';
import { enc, expectSameArray, expectZError, readFixture } from './helpers';

const FILES = ['poly_ascii_4.2.vtk', 'poly_binary_4.2.vtk', 'poly_ascii_5.1.vtk', 'poly_binary_5.1.vtk'];

describe.each(FILES)('%s', (name) => {
  const p = parseLegacyVtk(readFixture(`legacy/${name}`));
  const faces = JSON.parse(new TextDecoder().decode(readFixture(`legacy/${name.replace('.vtk', '.faces.json')}`))) as Record<
    string,
    number[][]
  >;

  it('has the faces VTK reads, by cell', () => {
    expect(Array.from(p.cellTypes)).toEqual([42, 42, 42, 42, 42, 10]);
    expect(Object.fromEntries([...(p.polyhedra ?? new Map())].map(([c, f]) => [String(c), f]))).toEqual(faces);
  });

  it("a polyhedron's connectivity is its distinct points in first-use order; other cells are unchanged", () => {
    for (const [c, f] of Object.entries(faces)) {
      const cell = Number(c);
      const want = [...new Set(f.flat())];
      expect(Array.from(p.connectivity.subarray(p.offsets[cell], p.offsets[cell + 1]))).toEqual(want);
    }
    // The tetra (legacy_vtk.py: pid(1,1,1), pid(2,1,1), pid(1,2,1), apex).
    expect(Array.from(p.connectivity.subarray(p.offsets[5], p.offsets[6]))).toEqual([13, 14, 16, 27]);
    expect(p.offsets[6]).toBe(p.connectivity.length);
    expect(p.arrays.map((a) => a.name)).toEqual(['height']);
  });
});

describe('polyhedra: the four encodings agree', () => {
  it('4.2 and 5.1, ASCII and binary give the same cells and faces', () => {
    const [a, ...rest] = FILES.map((f) => parseLegacyVtk(readFixture(`legacy/${f}`)));
    for (const b of rest) {
      expectSameArray(a.offsets, b.offsets, 'offsets');
      expectSameArray(a.connectivity, b.connectivity, 'connectivity');
      expect([...b.polyhedra!]).toEqual([...a.polyhedra!]);
    }
  });
});

describe('polyhedra: bad face streams', () => {
  const file = (cells: string, ncells = 1, types = '42') =>
    enc(
      '# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 float\n0 0 0 1 0 0 0 1 0 0 0 1 1 1 1\n' +
        `CELLS ${ncells} ${cells.trim().split(/\s+/).length}\n${cells}\nCELL_TYPES ${ncells}\n${types}\n`,
    );
  const tet = '17 4 3 0 1 2 3 0 1 3 3 1 2 3 3 2 0 3';

  it('a good one-tetrahedron polyhedron parses', () => {
    const p = parseLegacyVtk(file(tet));
    expect([...p.polyhedra!]).toEqual([
      [
        0,
        [
          [0, 1, 2],
          [0, 1, 3],
          [1, 2, 3],
          [2, 0, 3],
        ],
      ],
    ]);
    expect(Array.from(p.connectivity)).toEqual([0, 1, 2, 3]);
  });

  it('counts that do not match the stream are PARSE_ERRORs naming the cell and face', () => {
    expectZError(
      () => parseLegacyVtk(file('17 40 3 0 1 2 3 0 1 3 3 1 2 3 3 2 0 3')),
      'PARSE_ERROR',
      'polyhedron cell 0 declares 40 faces in a face stream of 17 values',
    );
    expectZError(
      () => parseLegacyVtk(file('17 4 3 0 1 2 3 0 1 3 3 1 2 3 9 2 0 3')),
      'PARSE_ERROR',
      'polyhedron cell 0: face 3 of 4 declares 9 points, but 3 values of its face stream remain',
    );
    expectZError(
      () => parseLegacyVtk(file('18 4 3 0 1 2 3 0 1 3 3 1 2 3 3 2 0 3 4')),
      'PARSE_ERROR',
      'polyhedron cell 0: its 4 faces use 17 of the 18 values of its face stream',
    );
    expectZError(
      () => parseLegacyVtk(file('17 4 2 0 1 3 3 0 1 3 3 1 2 3 3 2 0 3')),
      'PARSE_ERROR',
      'face 0 of 4 declares 2 points',
    );
    expectZError(
      () => parseLegacyVtk(file('17 4 3 0 1 2 3 0 1 3 3 1 2 3 -3 2 0 3')),
      'PARSE_ERROR',
      'face 3 of 4 declares -3 points',
    );
  });

  it('a bad point id in a face keeps its value as written for the message', () => {
    const p = parseLegacyVtk(file('17 4 3 0 1 2 3 0 1 -7 3 1 2 3 3 2 0 3'));
    expect(p.polyhedra!.get(0)![1]).toEqual([0, 1, -7]);
    // The distinct-points list holds the bad id where badId says, so the range check names -7.
    expect(p.badId?.value).toBe(-7);
    expect(p.connectivity[p.badId!.position]).toBe(0xffffffff);
  });
});

describe('polyhedra: loadMesh', () => {
  it('every encoding loads to the same mesh, with the polyhedra decomposed (cells.ts)', () => {
    const [a, ...rest] = FILES.map((f) => loadMesh(readFixture(`legacy/${f}`), { fileName: f }));
    expect(a.report.fileCellCounts).toEqual({ polyhedron: 5, tetra: 1 });
    expect(a.report.cells).toBeGreaterThan(6);
    expect(a.report.scalarName).toBe('height');
    // legacy_vtk.py polyhedra(): 27 grid points and the apex, in 0..2 x 0..2 x 0..2.4.
    expect(a.bounds).toEqual([0, 2, 0, 2, 0, 2.4]);
    for (const b of rest) {
      expectSameArray(b.cellTypes, a.cellTypes, 'cellTypes');
      expectSameArray(b.connectivity, a.connectivity, 'connectivity');
    }
    // Values: exactly equal within ASCII (4.2, 5.1) and within binary; ASCII prints 6 digits.
    const [asc42, bin42, asc51, bin51] = [a, ...rest];
    for (const [x, y] of [
      [asc42, asc51],
      [bin42, bin51],
    ]) {
      expectSameArray(x.points, y.points, 'points');
      expectSameArray(x.scalars, y.scalars, 'scalars');
    }
    asc42.points.forEach((v, i) => expect(Math.abs(v - bin42.points[i])).toBeLessThan(1e-6));
  });
});
