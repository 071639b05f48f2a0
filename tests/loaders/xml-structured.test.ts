/**
 * VTK XML structured datasets (.vti/.vts/.vtr) and .vtu polyhedra, on files VTK's own writers
 * produced (tests/loaders/gen/xml_vtk.py): every encoding gives the same mesh as VTK's
 * conversion of the dataset to an unstructured grid (vtkAppendFilter), pieces merge into the
 * whole grid, blanked cells are left out; the real multicomb_0.vts against VTK's conversion.
 */
import { describe, expect, it } from 'vitest';
import type { MeshData } from '../../web/core/types';
import { loadMesh } from '../../web/loaders/index';
import type { LoadMeshOptions } from '../../web/loaders/index';
import { readFixture, readShared } from './helpers';

const xml = (name: string) => readFixture(`xml/${name}`);
const load = (name: string, o: LoadMeshOptions = {}) => loadMesh(xml(name), { fileName: name, ...o });

const ENCODINGS = [
  'ascii',
  'binary',
  'binary_zlib',
  'binary_zlib_uint64',
  'appended_raw',
  'appended_raw_zlib',
  'appended_base64_uint64',
  'bigendian_appended_raw_zlib',
  'bigendian_binary_uint64',
];

/** Every scalar label's values, by label. */
function allScalars(bytes: Uint8Array, name: string, labels: string[]): Map<string, number[]> {
  return new Map(labels.map((l) => [l, Array.from(loadMesh(bytes, { fileName: name, scalar: l }).scalars)]));
}

/** The same mesh: points (within `tol`, relative to the bounds), cells, every scalar exactly. */
function expectSameMesh(a: MeshData, b: MeshData, tol = 0): void {
  expect(a.report.points).toBe(b.report.points);
  if (tol === 0) expect(Array.from(a.points)).toEqual(Array.from(b.points));
  else {
    const scale = Math.max(...b.bounds.map(Math.abs));
    let worst = 0;
    for (let i = 0; i < a.points.length; i++) worst = Math.max(worst, Math.abs(a.points[i] - b.points[i]));
    expect(worst).toBeLessThanOrEqual(tol * scale);
  }
  expect(Array.from(a.cellTypes)).toEqual(Array.from(b.cellTypes));
  expect(Array.from(a.connectivity)).toEqual(Array.from(b.connectivity));
  // vtkAppendFilter reorders the arrays: the same labels, in any order.
  expect([...a.report.availableScalars].sort()).toEqual([...b.report.availableScalars].sort());
  expect(Array.from(a.scalars)).toEqual(Array.from(b.scalars));
}

describe.each([
  ['vti', 'i', 'voxel'],
  ['vts', 's', 'hexahedron'],
  ['vtr', 'r', 'voxel'],
] as const)('.%s written by VTK', (ext, prefix, fileCell) => {
  const ref = load(`${prefix}_ref.vtu`);
  const labels = ref.report.availableScalars;
  const refScalars = allScalars(xml(`${prefix}_ref.vtu`), `${prefix}_ref.vtu`, labels);

  it('the reference offers point, vector, tensor and cell arrays', () => {
    expect([...labels].sort()).toEqual(
      [
        'temp',
        'vel (Magnitude)',
        'vel (X)',
        'vel (Y)',
        'vel (Z)',
        'stress (Magnitude)',
        'stress (XX)',
        'stress (YY)',
        'stress (ZZ)',
        'stress (XY)',
        'stress (YZ)',
        'stress (XZ)',
        'mat',
      ].sort(),
    );
    expect(ref.report.fileCellCounts).toEqual({ [fileCell]: ref.report.fileCells });
  });

  it.each(ENCODINGS)("%s: the same mesh and scalars as VTK's conversion to .vtu", (enc) => {
    const name = `${prefix}_${enc}.${ext}`;
    const m = load(name);
    expect(m.report.format).toBe(ext);
    expectSameMesh(m, ref);
    expect(m.report.fileCellCounts).toEqual(ref.report.fileCellCounts);
    expect(m.report.warnings).toEqual([]);
    const got = allScalars(xml(name), name, labels);
    for (const l of labels) expect(got.get(l), l).toEqual(refScalars.get(l));
  });
});

describe('ImageData geometry', () => {
  it('a Direction matrix and an extent not starting at 0 place the points as VTK does', () => {
    const m = load('i_rotated.vti');
    const ref = load('i_rotated_ref.vtu');
    // VTK multiplies (Direction * Spacing) by the index; zsweep Direction by (index * Spacing):
    // the same point up to rounding.
    expectSameMesh(m, ref, 1e-14);
    expect(m.bounds[0]).not.toBeCloseTo(ref.bounds[0] + 100); // (sanity: bounds are real numbers)
  });

  it('blanked cells and a hidden point leave their cells out; vtkGhostType is not a scalar', () => {
    const m = load('blanked.vti');
    const full = load('i_binary_zlib.vti');
    // Cells 3 and 10 blanked, and the one cell using the last point (cell 23 of 4 x 3 x 2).
    expect(m.report.cells).toBe(full.report.cells - 3);
    expect(m.report.warnings).toEqual(['3 hidden or duplicate ghost cells left out']);
    expect(m.report.availableScalars).not.toContain('vtkGhostType');
    const keptCells = [...Array(full.report.cells).keys()].filter((c) => c !== 3 && c !== 10 && c !== 23);
    const want = keptCells.flatMap((c) => Array.from(full.connectivity.subarray(8 * c, 8 * c + 8)));
    expect(Array.from(m.connectivity)).toEqual(want);
  });
});

describe('pieces', () => {
  const whole = load('wavelet.vti');

  it('three Pieces of one .vti merge into the whole grid', () => {
    const m = load('wavelet_3pieces.vti');
    expectSameMesh(m, whole);
    expect(m.report.blocks).toEqual(['piece 0', 'piece 1', 'piece 2']);
  });

  it('a piece outside the WholeExtent, or pieces that leave a gap, are errors', () => {
    const t = new TextDecoder().decode(xml('wavelet_3pieces.vti'));
    const bad = (s: string) => () => loadMesh(new TextEncoder().encode(s), { fileName: 'x.vti' });
    expect(bad(t.replace('<Piece Extent="2 6 0 2 0 4">', '<Piece Extent="2 7 0 2 0 4">'))).toThrow(
      /piece 1's Extent 2 7 0 2 0 4 lies outside the WholeExtent 0 6 0 5 0 4/,
    );
    expect(bad(t.replace('WholeExtent="0 6 0 5 0 4"', 'WholeExtent="0 6 0 6 0 4"'))).toThrow(
      /the pieces do not cover the WholeExtent 0 6 0 6 0 4/,
    );
    expect(bad(t.replace('WholeExtent="0 6 0 5 0 4"', 'WholeExtent="0 6 0 5 4"'))).toThrow(/needs WholeExtent of 6 numbers/);
  });
});

describe('the real multicomb_0.vts (../shared/data/formats)', () => {
  it("equals VTK's conversion of it to .vtu", () => {
    const m = loadMesh(readShared('formats/multicomb_0.vts'), { fileName: 'multicomb_0.vts' });
    const ref = load('multicomb_0_ref.vtu');
    expect(m.report.format).toBe('vts');
    expect(m.report.fileCellCounts).toEqual({ hexahedron: ref.report.fileCells });
    expectSameMesh(m, ref);
    for (const l of m.report.availableScalars) {
      const a = loadMesh(readShared('formats/multicomb_0.vts'), { fileName: 'multicomb_0.vts', scalar: l });
      const b = load('multicomb_0_ref.vtu', { scalar: l });
      expect(Array.from(a.scalars), l).toEqual(Array.from(b.scalars));
    }
  });

  it('multicomb_2.vts loads', () => {
    const m = loadMesh(readShared('formats/multicomb_2.vts'), { fileName: 'multicomb_2.vts' });
    expect(m.report.cells).toBeGreaterThan(0);
    expect(m.report.cellCounts.hexahedron).toBe(m.report.cells);
  });
});

describe('.vtu polyhedra', () => {
  it("VTK 9.4+'s face_connectivity/face_offsets/polyhedron_to_faces/polyhedron_offsets", () => {
    for (const name of ['poly_vtk94.vtu', 'poly_vtk94_appended_zlib.vtu']) {
      const m = load(name);
      expect(m.report.fileCellCounts).toEqual({ polyhedron: 2, tetra: 1 });
      expect(m.report.cells).toBeGreaterThan(1);
      // The same volume as the cubes given as hexahedra: the same bounds and scalar range.
      const hex = load('poly_as_hex.vtu');
      expect(m.bounds).toEqual(hex.bounds);
      expect(m.scalarRange).toEqual(hex.scalarRange);
    }
  });

  it("meshio's older faces/faceoffsets", () => {
    const m = load('poly_legacy.vtu');
    expect(m.report.fileCellCounts).toEqual({ polyhedron: 2 });
    // The same two cubes as the 9.4 file, which has a tetrahedron after them: the same cells
    // (fanned the same way), points (centroids included) and scalars, less that tetrahedron.
    const v94 = load('poly_vtk94.vtu');
    expect(m.report.cells).toBe(v94.report.cells - 1);
    expect(Array.from(m.connectivity)).toEqual(Array.from(v94.connectivity.subarray(0, v94.connectivity.length - 4)));
    expect(Array.from(m.points)).toEqual(Array.from(v94.points));
    expect(Array.from(m.scalars)).toEqual(Array.from(v94.scalars));
  });
});
