/**
 * Legacy VTK structured datasets (STRUCTURED_POINTS, RECTILINEAR_GRID, STRUCTURED_GRID), multi-
 * component attributes, blanking, and the project's real legacy files. Fixtures: written by VTK
 * itself (tests/loaders/gen/legacy_vtk.py), each structured one with VTK's own conversion to an
 * unstructured grid (<name>_ug.vtk); arrays.json and real.json hold what VTK's reader reads.
 */
import { describe, expect, it } from 'vitest';
import { loadMesh, parseLegacyVtk } from '../../web/loaders/index';
import type { MeshData } from '../../web/core/types';
import { expectSameArray, expectZError, readFixture, readShared } from './helpers';

const fixture = (name: string) => readFixture(`legacy/${name}`);
const json = <T>(name: string): T => JSON.parse(new TextDecoder().decode(fixture(name))) as T;

interface RefArray {
  components: number;
  values: number[];
}
const ARRAYS = json<Record<string, Record<string, RefArray>>>('arrays.json');

/** The candidate scalars every structured fixture offers (add_point_arrays / add_cell_arrays). */
const LABELS = [
  // CELL_DATA comes first in VTK's files.
  'material',
  'flux (Magnitude)',
  'flux (X)',
  'flux (Y)',
  'flux (Z)',
  'strain (Magnitude)',
  'strain (XX)',
  'strain (YY)',
  'strain (ZZ)',
  'strain (XY)',
  'strain (YZ)',
  'strain (XZ)',
  'temperature',
  'velocity (Magnitude)',
  'velocity (X)',
  'velocity (Y)',
  'velocity (Z)',
  'normal (Magnitude)',
  'normal (X)',
  'normal (Y)',
  'normal (Z)',
  'stress (Magnitude)',
  'stress (XX)',
  'stress (XY)',
  'stress (XZ)',
  'stress (YX)',
  'stress (YY)',
  'stress (YZ)',
  'stress (ZX)',
  'stress (ZY)',
  'stress (ZZ)',
  'pair (Magnitude)',
  'pair (X)',
  'pair (Y)',
];

function sameMesh(a: MeshData, b: MeshData): void {
  expectSameArray(a.points, b.points, 'points');
  expectSameArray(a.cellTypes, b.cellTypes, 'cellTypes');
  expectSameArray(a.connectivity, b.connectivity, 'connectivity');
  expectSameArray(a.scalars, b.scalars, 'scalars');
  expect(a.bounds).toEqual(b.bounds);
  expect(a.report.cellCounts).toEqual(b.report.cellCounts);
}

const STRUCTURED: [string, number, number][] = [
  // name, file cell type (voxel or hexahedron), cells rendered
  ['image', 11, 24],
  ['rectilinear', 11, 24],
  ['curvilinear', 12, 24],
  ['blanked', 12, 15],
];

describe.each(STRUCTURED.flatMap(([n, t, c]) => ['ascii', 'binary'].map((e) => [`${n}_${e}`, t, c] as const)))(
  "%s.vtk and VTK's own conversion to an unstructured grid",
  (name, fileType, cells) => {
    const sBytes = fixture(`${name}.vtk`);
    const uBytes = fixture(`${name}_ug.vtk`);
    const s = parseLegacyVtk(sBytes);
    const u = parseLegacyVtk(uBytes);

    it('parse to the same points, cells (of the file type), arrays and hidden cells', () => {
      expect(Array.from(new Set(s.cellTypes))).toEqual([fileType]);
      expectSameArray(s.points, u.points, 'points');
      // VTK's conversion writes blanked cells as empty cells (type 0); both files hide them.
      expectSameArray(
        s.cellTypes.map((t, c) => (s.hiddenCells?.[c] ? 0 : t)),
        u.cellTypes,
        'cellTypes',
      );
      expectSameArray(s.offsets, u.offsets, 'offsets');
      expectSameArray(s.connectivity, u.connectivity, 'connectivity');
      expect(s.arrays.map((a) => [a.name, a.association, a.components ?? 1])).toEqual(
        u.arrays.map((a) => [a.name, a.association, a.components ?? 1]),
      );
      s.arrays.forEach((a, i) => expectSameArray(a.read(), u.arrays[i].read(), a.name));
      expect(s.hiddenCells && Array.from(s.hiddenCells)).toEqual(u.hiddenCells && Array.from(u.hiddenCells));
    });

    it('load to the same mesh for every scalar; the ghost array is not a scalar', () => {
      const a = loadMesh(sBytes, { fileName: `${name}.vtk` });
      const b = loadMesh(uBytes, { fileName: `${name}_ug.vtk` });
      expect(a.report.availableScalars).toEqual(LABELS);
      expect(b.report.availableScalars).toEqual(LABELS);
      expect(a.report.cells).toBe(cells);
      expect(a.report.cellCounts.hexahedron).toBe(cells);
      expect(a.report.scalarName).toBe('temperature');
      sameMesh(a, b);
      for (const scalar of ['velocity (Magnitude)', 'stress (YZ)', 'flux (Y)', 'strain (Magnitude)']) {
        sameMesh(loadMesh(sBytes, { scalar }), loadMesh(uBytes, { scalar }));
      }
    });
  },
);

describe('structured datasets: geometry and values against VTK', () => {
  it('STRUCTURED_POINTS: points from ORIGIN and SPACING, x fastest; voxels in VTK order', () => {
    const p = parseLegacyVtk(fixture('image_ascii.vtk'));
    // DIMENSIONS 5 4 3, ORIGIN -1 0.5 2, SPACING 0.5 0.75 1.25 (legacy_vtk.py image()).
    expect(p.points.length).toBe(60 * 3);
    const at = (i: number, j: number, k: number) =>
      Array.from(p.points.subarray(3 * (i + 5 * (j + 4 * k)), 3 * (i + 5 * (j + 4 * k)) + 3));
    expect(at(0, 0, 0)).toEqual([-1, 0.5, 2]);
    expect(at(4, 3, 2)).toEqual([1, 2.75, 4.5]);
    expect(at(1, 2, 1)).toEqual([-0.5, 2, 3.25]);
    expect(p.cellTypes.length).toBe(24);
    // Cell (1, 0, 0): voxel order, x then y then z.
    const id = (i: number, j: number, k: number) => i + 5 * (j + 4 * k);
    expect(Array.from(p.connectivity.subarray(8, 16))).toEqual([
      id(1, 0, 0),
      id(2, 0, 0),
      id(1, 1, 0),
      id(2, 1, 0),
      id(1, 0, 1),
      id(2, 0, 1),
      id(1, 1, 1),
      id(2, 1, 1),
    ]);
  });

  it.each(['image_ascii.vtk', 'curvilinear_binary.vtk'])('%s: every array has the components and values VTK reads', (name) => {
    const p = parseLegacyVtk(fixture(name));
    const ref = ARRAYS[name];
    const ours = new Map(p.arrays.map((a) => [`${a.association}:${a.name}`, a]));
    expect(new Set(ours.keys())).toEqual(new Set(Object.keys(ref).filter((k) => !k.endsWith(':vtkGhostType'))));
    for (const [key, r] of Object.entries(ref)) {
      const a = ours.get(key);
      if (!a) continue;
      expect(a.components ?? 1, key).toBe(r.components);
      // VTK reads float arrays as float32; the loader keeps what the file says, so compare as float32.
      expectSameArray(Array.from(a.read(), Math.fround), r.values.map(Math.fround), key);
    }
  });

  it('ASCII, BINARY, 4.2 and 5.1 files of one grid load the same (to float32 precision of the ASCII text)', () => {
    sameMesh(loadMesh(fixture('image_ascii.vtk')), loadMesh(fixture('image_ascii_4.2.vtk')));
    sameMesh(loadMesh(fixture('curvilinear_binary.vtk')), loadMesh(fixture('curvilinear_binary_4.2.vtk')));
    const a = loadMesh(fixture('rectilinear_ascii.vtk'));
    const b = loadMesh(fixture('rectilinear_binary.vtk'));
    expectSameArray(Array.from(a.points, Math.fround), b.points, 'points (float32 axes; ASCII prints them exactly)');
    expectSameArray(a.connectivity, b.connectivity, 'connectivity');
    const rel = a.scalars.reduce((m, v, i) => Math.max(m, Math.abs(v - b.scalars[i]) / Math.max(1, Math.abs(b.scalars[i]))), 0);
    expect(rel).toBeLessThan(1e-5); // ASCII holds 6 significant digits
  });

  it('RECTILINEAR_GRID: points from the axis coordinates', () => {
    const p = parseLegacyVtk(fixture('rectilinear_binary.vtk'));
    // float32 axes (legacy_vtk.py rectilinear())
    const x = [0.0, 0.3, 1.0, 1.1, 2.5].map(Math.fround);
    const y = [-1.0, 0.0, 0.25, 2.0];
    const z = [0.0, 0.5, 3.0];
    const want: number[] = [];
    for (const c of z) for (const b of y) for (const a of x) want.push(a, b, c);
    expect(Array.from(p.points)).toEqual(want);
  });

  it('blanking: vtkGhostType hides blanked cells and the cells of a blanked point', () => {
    // legacy_vtk.py blanked(): 4 x 4 x 3 points, cells 0 and 7 blanked, the last point blanked;
    // that point (3, 3, 2) belongs to the last cell only, (2, 2, 1) = 17.
    for (const enc of ['ascii', 'binary']) {
      const p = parseLegacyVtk(fixture(`blanked_${enc}.vtk`));
      const hidden = Array.from(p.hiddenCells ?? []).flatMap((h, c) => (h ? [c] : []));
      expect(hidden).toEqual([0, 7, 17]);
      expect(p.arrays.some((a) => a.name === 'vtkGhostType')).toBe(false);
      const m = loadMesh(fixture(`blanked_${enc}.vtk`));
      expect(m.report.warnings).toContain('3 hidden or duplicate ghost cells left out');
    }
  });

  it('COLOR_SCALARS: bytes as VTK stores them, ASCII floats scaled to 0-255; SCALARS with 3 components', () => {
    const a = parseLegacyVtk(fixture('colors_ascii.vtk')).arrays;
    const b = parseLegacyVtk(fixture('colors_binary.vtk')).arrays;
    // legacy_vtk.py colors(): cell scalars uvw (float, 3), point colour scalars rgb (uint8, 3).
    expect(a.map((x) => [x.name, x.association, x.components])).toEqual([
      ['uvw', 'cell', 3],
      ['rgb', 'point', 3],
    ]);
    expect(b.map((x) => [x.name, x.association, x.components])).toEqual([
      ['uvw', 'cell', 3],
      ['rgb', 'point', 3],
    ]);
    const rgb = Array.from({ length: 18 }, (_, i) => [(i * 13) % 256, 255 - i * 7, 100 + i]).flat();
    expect(Array.from(a[1].read())).toEqual(rgb);
    expect(Array.from(b[1].read())).toEqual(rgb);
    const uvw = Array.from({ length: 4 }, (_, i) => [i + 0.5, 0 - i, 2 * i]).flat(); // 0 - i: Python writes 0, not -0
    expect(Array.from(a[0].read())).toEqual(uvw);
    expect(Array.from(b[0].read())).toEqual(uvw);
    const m = loadMesh(fixture('colors_binary.vtk'));
    expect(m.report.availableScalars).toEqual([
      'uvw (Magnitude)',
      'uvw (X)',
      'uvw (Y)',
      'uvw (Z)',
      'rgb (Magnitude)',
      'rgb (X)',
      'rgb (Y)',
      'rgb (Z)',
    ]);
    // Default: the magnitude of the first point vector, before any cell array.
    expect(m.report.scalarName).toBe('rgb (Magnitude)');
    expect(m.scalars[0]).toBe(Math.fround(Math.hypot(0, 255, 100)));
  });

  it('a grid one layer thick has quads only and is refused with one line', () => {
    expectZError(
      () => loadMesh(fixture('flat_ascii.vtk'), { fileName: 'flat_ascii.vtk' }),
      'UNSUPPORTED_FORMAT',
      /^flat_ascii\.vtk: the file has no 3D cells \(6 quads\)/,
    );
  });
});

interface RealRef {
  dataset: string;
  points: number;
  cellTypes: Record<string, number>;
  bounds: number[];
  arrays: { name: string; association: 'point' | 'cell'; components: number; first: number[]; min: number; max: number }[];
}
const REAL = json<Record<string, RealRef>>('real.json');

describe.each(Object.keys(REAL))("real file %s (../shared/data/formats) against VTK's reader", (name) => {
  const bytes = readShared(`formats/${name}`);
  const ref = REAL[name];
  const p = parseLegacyVtk(bytes);

  it("has VTK's points, cell types and arrays", () => {
    expect(p.points.length / 3).toBe(ref.points);
    const types: Record<string, number> = {};
    for (const t of p.cellTypes) types[t] = (types[t] ?? 0) + 1;
    expect(types).toEqual(ref.cellTypes);
    expect(p.arrays.map((a) => [a.name, a.association, a.components ?? 1])).toEqual(
      ref.arrays.map((a) => [a.name, a.association, a.components]),
    );
    p.arrays.forEach((a, i) => {
      const v = Array.from(a.read());
      expect(v.slice(0, 8).map(Math.fround)).toEqual(ref.arrays[i].first.map(Math.fround));
      expect(Math.fround(Math.min(...v))).toBe(Math.fround(ref.arrays[i].min));
      expect(Math.fround(Math.max(...v))).toBe(Math.fround(ref.arrays[i].max));
    });
    for (let a = 0; a < 3; a++) {
      let lo = Infinity;
      let hi = -Infinity;
      for (let i = a; i < p.points.length; i += 3) [lo, hi] = [Math.min(lo, p.points[i]), Math.max(hi, p.points[i])];
      // VTK's bounds of float points are float32.
      expect([lo, hi].map(Math.fround)).toEqual([ref.bounds[2 * a], ref.bounds[2 * a + 1]].map(Math.fround));
    }
  });

  const only = Object.keys(ref.cellTypes).map(Number);
  if (only.every((t) => [10, 12, 13, 14].includes(t))) {
    it('loads and renders as it is', () => {
      const m = loadMesh(bytes, { fileName: name });
      expect(m.report.cells).toBe(Object.values(ref.cellTypes).reduce((a, b) => a + b, 0));
      expect(m.report.warnings).toEqual(
        ref.arrays.length
          ? []
          : ['the file has no data array: the mesh renders with the constant scalar 0, so the transfer function shows its shape'],
      );
    });
  } else if (only.every((t) => t < 10)) {
    it('has no 3D cell and is refused with one line naming the file', () => {
      const err = expectZError(
        () => loadMesh(bytes, { fileName: name }),
        'UNSUPPORTED_FORMAT',
        `${name}: the file has no 3D cells`,
      );
      expect(err.message).not.toContain('\n');
    });
  }
});

describe('real STRUCTURED_POINTS files: COLOR_SCALARS with two components', () => {
  it("texThres.vtk offers texture (Magnitude), (X), (Y) with VTK's byte values", () => {
    const p = parseLegacyVtk(readShared('formats/texThres.vtk'));
    expect(p.arrays.map((a) => [a.name, a.components])).toEqual([['texture', 2]]);
    const v = p.arrays[0].read();
    // "1.0 0" on every line: 255 and 0, as VTK's reader stores it.
    expect([v[0], v[1]]).toEqual([255, 0]);
  });
});
