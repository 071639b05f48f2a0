/** Legacy VTK: every block kind in every variant, ASCII from binary, and bad files. */
import { describe, expect, it } from 'vitest';
import { loadMesh, parseLegacyVtk } from '../../web/loaders/index';
import type { MeshData } from '../../web/core/types';
import { LEGACY_SCALARS, LEGACY_VARIANTS, MODEL_CELLS, MODEL_POINTS, MODEL_TYPES, NP } from './fixtures';
import { enc, expectSameArray, expectZError, readFixture, readShared } from './helpers';
import type { LegacyBlock, NamedArray, NumType, SerialMesh } from './serialize';
import { writeLegacyVtk } from './serialize';

/** Mean of the cell values around each point, computed here independently. */
function cellToPoint(values: ArrayLike<number>): number[] {
  const sum = new Array<number>(NP).fill(0);
  const cnt = new Array<number>(NP).fill(0);
  MODEL_CELLS.forEach((c, ci) => c.forEach((p) => ((sum[p] += values[ci]), cnt[p]++)));
  return sum.map((s, i) => Math.fround(s / cnt[i]));
}

describe.each(Object.keys(LEGACY_VARIANTS))('legacy fixture %s', (name) => {
  const bytes = readFixture(name);
  const m = loadMesh(bytes, { fileName: name });

  it('reads points, cells and types exactly', () => {
    expect(m.report.format).toBe(LEGACY_VARIANTS[name].binary ? 'vtk-binary' : 'vtk-ascii');
    expect(Array.from(m.points)).toEqual(MODEL_POINTS);
    expect(Array.from(m.cellTypes)).toEqual(MODEL_TYPES);
    expect(Array.from(m.connectivity)).toEqual(MODEL_CELLS.flat());
    expect(m.report.cellCounts).toEqual({ tetra: 2, pyramid: 1, wedge: 1, hexahedron: 1 });
    expect(m.bounds).toEqual([0, 2.25, 0, 1, -1, 2]);
  });

  it('finds exactly the one-component arrays, skipping every other block by its size', () => {
    // Multi-component arrays (vectors, tensors, colours) are offered too: tests/loaders/vtk-structured.test.ts.
    expect(m.report.arrays!.filter((a) => a.components === 1).map((a) => a.name)).toEqual(LEGACY_SCALARS.map((s) => s.label));
    expect(m.report.warnings).toEqual(["FIELD array 'wrong' has 3 tuples, not the 12 of its POINT_DATA; ignored"]);
  });

  it.each(LEGACY_SCALARS)('loads scalar $label with its exact values', ({ label, assoc, values }) => {
    const s = loadMesh(bytes, { format: 'vtk', scalar: label });
    expect(s.report.scalarName).toBe(label);
    const want = assoc === 'point' ? Array.from(values, Math.fround) : cellToPoint(values);
    expect(Array.from(s.scalars)).toEqual(want);
    expect(s.scalarRange).toEqual([Math.min(...want), Math.max(...want)]);
    if (assoc === 'cell')
      expect(s.report.conversions).toEqual([
        `cell scalar '${label}' averaged to points (mean of the cells around each point, as ParaView's Cell Data to Point Data)`,
      ]);
  });
});

/** Re-writes a binary file's mesh and one-component arrays as ASCII with the test writer. */
function toAscii(bytes: Uint8Array, version: '4.2' | '5.1'): { ascii: Uint8Array; labels: string[] } {
  const p = parseLegacyVtk(bytes);
  const cells: number[][] = [];
  for (let c = 0; c < p.cellTypes.length; c++) cells.push(Array.from(p.connectivity.subarray(p.offsets[c], p.offsets[c + 1])));
  const block = (a: (typeof p.arrays)[number]): LegacyBlock => {
    const v = a.read();
    const type: NumType = v instanceof Float32Array ? 'float32' : v instanceof Float64Array ? 'float64' : 'int32';
    const array: NamedArray = { name: a.name, type, ncomp: a.components ?? 1, values: v };
    return array.ncomp > 4 ? { kind: 'FIELD', name: 'FieldData', arrays: [array] } : { kind: 'SCALARS', array };
  };
  const mesh: SerialMesh = {
    points: p.points,
    cellTypes: p.cellTypes,
    cells,
    pointData: p.arrays.filter((a) => a.association === 'point').map(block),
    cellData: p.arrays.filter((a) => a.association === 'cell').map(block),
  };
  if (!mesh.cellData!.length) delete mesh.cellData;
  // double points keep float32 values exact; float32 is what the binary files hold
  const doublePoints = p.points.some((v) => Math.fround(v) !== v);
  return {
    ascii: writeLegacyVtk(mesh, { binary: false, version, pointType: doublePoints ? 'float64' : 'float32' }),
    labels: p.arrays.map((a) => a.name),
  };
}

function sameMesh(a: MeshData, b: MeshData): void {
  expectSameArray(a.points, b.points, 'points');
  expectSameArray(a.cellTypes, b.cellTypes, 'cellTypes');
  expectSameArray(a.connectivity, b.connectivity, 'connectivity');
  expectSameArray(a.scalars, b.scalars, 'scalars');
  expect(a.scalarRange).toEqual(b.scalarRange);
  expect(a.bounds).toEqual(b.bounds);
  expect(a.report.availableScalars).toEqual(b.report.availableScalars);
}

describe('ASCII written from a binary file reads back to identical arrays', () => {
  it.each([
    ['lox_post_small/post_small_tet.vtk', '4.2'],
    ['notch_stress/original/notch_stress_fixed.vtk', '5.1'],
    ['slac_pillbox/slac_pillbox.vtk', '4.2'],
    ['fea_bracket/fea_bracket_tet.vtk', '5.1'],
    ['disk_out_ref/disk_out_ref.vtk', '4.2'],
  ] as const)('%s (as ASCII %s)', (file, version) => {
    const bin = readShared(file);
    const { ascii, labels } = toAscii(bin, version);
    expect(new TextDecoder().decode(ascii.subarray(0, 60))).toContain('ASCII');
    for (const scalar of labels) {
      const a = loadMesh(ascii, { scalar });
      const b = loadMesh(bin, { scalar });
      expect(a.report.format).toBe('vtk-ascii');
      sameMesh(a, b);
    }
  });
});

// ---------------------------------------------------------------------------------------
// Bad files

const tiny = (o: { points?: string; cells?: string; types?: string; data?: string; head?: string } = {}) =>
  enc(
    (o.head ?? '# vtk DataFile Version 4.2\ntiny\nASCII\nDATASET UNSTRUCTURED_GRID\n') +
      (o.points ?? 'POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\n') +
      (o.cells ?? 'CELLS 1 5\n4 0 1 2 3\n') +
      (o.types ?? 'CELL_TYPES 1\n10\n') +
      (o.data ?? 'POINT_DATA 4\nSCALARS s float 1\nLOOKUP_TABLE default\n1 2 3 4\n'),
  );

/** A one-tet binary file with its parts editable. */
function tinyBinary(
  o: { pts?: number[]; conn?: number[]; type?: number; scalar?: number[]; version?: '4.2' | '5.1' } = {},
): Uint8Array {
  return writeLegacyVtk(
    {
      points: o.pts ?? [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1],
      cellTypes: [o.type ?? 10],
      cells: [o.conn ?? [0, 1, 2, 3]],
      pointData: [{ kind: 'SCALARS', array: { name: 's', type: 'float32', ncomp: 1, values: o.scalar ?? [1, 2, 3, 4] } }],
    },
    { binary: true, version: o.version ?? '4.2' },
  );
}

describe('legacy VTK: bad files', () => {
  it('the good tiny files load', () => {
    expect(Array.from(loadMesh(tiny()).scalars)).toEqual([1, 2, 3, 4]);
    expect(Array.from(loadMesh(tinyBinary()).scalars)).toEqual([1, 2, 3, 4]);
    expect(Array.from(loadMesh(tinyBinary({ version: '5.1' })).scalars)).toEqual([1, 2, 3, 4]);
  });

  it('truncated binary files fail with PARSE_ERROR naming the section, at many cut points', () => {
    const full = readShared('lox_post_small/post_small_tet.vtk');
    const text = new TextDecoder('latin1').decode(full);
    const at = (kw: string) => text.indexOf('\n' + kw) + 1;
    const cuts: [number, RegExp][] = [
      [10, /not a legacy VTK file|expected ASCII or BINARY|DATASET/],
      [at('BINARY') + 3, /expected ASCII or BINARY/],
      [at('DATASET') + 5, /expected DATASET, found 'DATAS'/],
      [at('POINTS') + 8, /point count|POINTS/],
      [at('POINTS') + 100, /POINTS: 6864 float32 values need 27456 bytes, but only \d+ bytes remain/],
      [at('CELLS ') - 1, /no CELLS section/],
      [at('CELLS ') + 3, /unknown keyword 'CEL'/],
      [at('CELLS ') + 5000, /CELLS: 43750 int32 values need 175000 bytes/],
      [at('CELL_TYPES') + 200, /CELL_TYPES: 8750 int32 values need 35000 bytes/],
      [at('CELL_TYPES') - 1, /no CELL_TYPES section/],
      [at('SCALARS') + 10, /expected the data type of SCALARS 'Pr'/],
      [at('LOOKUP_TABLE') + 30, /POINT_DATA SCALARS 'Pressure': 2288 float32 values need 9152 bytes/],
      [full.length - 2, /POINT_DATA SCALARS 'Pressure': 2288 float32 values need 9152 bytes, but only 9151 bytes remain/],
    ];
    for (const [cut, re] of cuts) {
      const err = expectZError(() => loadMesh(full.subarray(0, cut), { format: 'vtk' }), 'PARSE_ERROR');
      expect(err.message, `cut at ${cut}`).toMatch(re);
    }
  });

  it('truncated ASCII files fail with PARSE_ERROR naming the line', () => {
    const good = new TextDecoder().decode(tiny());
    expectZError(
      () => loadMesh(enc(good.slice(0, good.indexOf('CELLS') + 15))),
      'PARSE_ERROR',
      /line 7/,
      'CELLS: 5 values need at least 9 bytes of text, but only 6 bytes remain',
    );
    expectZError(
      () => loadMesh(enc(good.slice(0, good.indexOf('CELLS') + 18))),
      'PARSE_ERROR',
      /line 8/,
      'unexpected end of file, expected value 4 of the CELLS list',
    );
    expectZError(() => loadMesh(enc(good.slice(0, good.indexOf('CELL_TYPES')))), 'PARSE_ERROR', 'no CELL_TYPES section');
    expectZError(
      () => loadMesh(enc(good.slice(0, good.indexOf('0 0 1\nCELLS')))),
      'PARSE_ERROR',
      /line 5/,
      'POINTS: 12 values need at least 23 bytes of text, but only 19 bytes remain',
    );
    const longPts = 'POINTS 4 float\n' + '0.000000 '.repeat(11);
    expectZError(
      () => loadMesh(enc(good.slice(0, good.indexOf('POINTS')) + longPts)),
      'PARSE_ERROR',
      /line 6/,
      'unexpected end of file, expected coordinate z of point 3',
    );
    expectZError(
      () => loadMesh(enc(good.slice(0, good.length - 4))),
      'PARSE_ERROR',
      /line 13/,
      "POINT_DATA SCALARS 's': 4 values need at least 7 bytes of text, but only 5 bytes remain",
    );
    expectZError(
      () => loadMesh(enc(good.slice(0, good.length - 8) + '1.0000 2.0000\n')),
      'PARSE_ERROR',
      /line 15/,
      "unexpected end of file, expected value 2 of 4 of POINT_DATA SCALARS 's'",
    );
  });

  it('counts larger than the data present fail before allocating', () => {
    expectZError(
      () => loadMesh(tiny({ points: 'POINTS 5 float\n0 0 0 1 0 0 0 1 0 0 0 1\n' })),
      'PARSE_ERROR',
      /line 7/,
      "expected coordinate x of point 4, found 'CELLS'",
    );
    expectZError(() => loadMesh(tiny({ cells: 'CELLS 2 10\n4 0 1 2 3\n' })), 'PARSE_ERROR', /CELLS/);
    expectZError(
      () => loadMesh(tiny({ types: 'CELL_TYPES 2\n10 10\n' })),
      'PARSE_ERROR',
      /line 9/,
      'CELL_TYPES declares 2 cells, but CELLS has 1',
    );
    expectZError(
      () => loadMesh(tiny({ data: 'POINT_DATA 5\nSCALARS s float 1\nLOOKUP_TABLE default\n1 2 3 4 5\n' })),
      'PARSE_ERROR',
      'POINT_DATA declares 5 values, but POINTS has 4 points',
    );
    expectZError(
      () => loadMesh(tiny({ cells: 'CELLS 1 5\n5 0 1 2 3\n' })),
      'PARSE_ERROR',
      'cell 0 declares 5 point ids, but only 4 values',
    );
    expectZError(
      () => loadMesh(tiny({ cells: 'CELLS 1 6\n4 0 1 2 3 3\n' })),
      'PARSE_ERROR',
      'CELLS declares size 6, but its 1 cells use 5 values',
    );
    const bin = tinyBinary();
    const edit = (from: string, to: string) =>
      Uint8Array.from(new TextDecoder('latin1').decode(bin).replace(from, to), (c) => c.charCodeAt(0));
    expectZError(
      () => loadMesh(edit('POINTS 4 float', 'POINTS 40 float')),
      'PARSE_ERROR',
      /POINTS: 120 float32 values need 480 bytes, but only \d+ bytes remain/,
    );
    // Binary data has no delimiters: a count a little too large reads into the next section.
    expectZError(() => loadMesh(edit('POINTS 4 float', 'POINTS 9 float')), 'PARSE_ERROR', /VTK byte \d+: unknown keyword/);
    expectZError(
      () => loadMesh(edit('CELL_TYPES 1', 'CELL_TYPES 9')),
      'PARSE_ERROR',
      'CELL_TYPES declares 9 cells, but CELLS has 1',
    );
    expectZError(
      () => loadMesh(edit('POINT_DATA 4', 'POINT_DATA 3')),
      'PARSE_ERROR',
      'POINT_DATA declares 3 values, but POINTS has 4 points',
    );
  });

  it('a huge declared count fails fast', () => {
    expectZError(
      () => loadMesh(tiny({ points: 'POINTS 1000000000000 float\n0 0 0\n' })),
      'PARSE_ERROR',
      /point count 1000000000000 is larger than zsweep supports/,
    );
    expectZError(
      () => loadMesh(tiny({ points: 'POINTS 1000000000 float\n0 0 0\n' })),
      'PARSE_ERROR',
      /3000000000 values need at least 5999999999 bytes/,
    );
    const binHead = '# vtk DataFile Version 4.2\nx\nBINARY\nDATASET UNSTRUCTURED_GRID\n';
    expectZError(
      () => loadMesh(enc(binHead + 'POINTS 1000000000 float\n\x00\x00')),
      'PARSE_ERROR',
      /3000000000 float32 values need 12000000000 bytes, but only 2 bytes remain/,
    );
    expectZError(
      () => loadMesh(enc(binHead + 'POINTS 1 float\n' + '\x00'.repeat(12) + '\nCELLS 4000000000 4000000000\n')),
      'PARSE_ERROR',
      /CELLS: 4000000000 int32 values need 16000000000 bytes/,
    );
    expectZError(
      () => loadMesh(tiny({ data: 'POINT_DATA 4000000000\nSCALARS s float 1\nLOOKUP_TABLE default\n1 2 3 4\n' })),
      'PARSE_ERROR',
      'POINT_DATA declares 4000000000 values, but POINTS has 4 points',
    );
    // Sections in an order that defers the cross-check: the size check still stops it.
    expectZError(
      () => loadMesh(enc(binHead + 'POINT_DATA 4000000000\nSCALARS s float 1\nLOOKUP_TABLE default\n\x00\x00\x00\x00')),
      'PARSE_ERROR',
      /4000000000 float32 values need 16000000000 bytes, but only 4 bytes remain/,
    );
  });

  it('bad point ids: out of range and negative, in ASCII, binary and 5.1', () => {
    expectZError(
      () => loadMesh(tiny({ cells: 'CELLS 1 5\n4 0 1 2 4\n' })),
      'INVALID_MESH',
      'cell 0 (tetra) refers to point 4 at vertex 3, but the mesh has 4 points (ids 0..3)',
    );
    expectZError(
      () => loadMesh(tiny({ cells: 'CELLS 1 5\n4 0 -1 2 3\n' })),
      'INVALID_MESH',
      'cell 0 (tetra) has a negative point id -1 at vertex 1',
    );
    expectZError(() => loadMesh(tinyBinary({ conn: [0, 1, 7, 3] })), 'INVALID_MESH', 'refers to point 7 at vertex 2');
    expectZError(() => loadMesh(tinyBinary({ conn: [0, 1, 2, -5] })), 'INVALID_MESH', 'negative point id -5 at vertex 3');
    expectZError(
      () => loadMesh(tinyBinary({ conn: [0, 1, 2, -5], version: '5.1' })),
      'INVALID_MESH',
      'negative point id -5 at vertex 3',
    );
    expectZError(
      () => loadMesh(tinyBinary({ conn: [9, 1, 2, 3], version: '5.1' })),
      'INVALID_MESH',
      'refers to point 9 at vertex 0',
    );
    expectZError(
      () => loadMesh(tiny({ cells: 'CELLS 1 5\n4 0 1.5 2 3\n' })),
      'PARSE_ERROR',
      /line 8/,
      'point id 1.5 of cell 0 is not an integer',
    );
  });

  it('NaN and Inf in coordinates and scalars', () => {
    expectZError(
      () => loadMesh(tiny({ points: 'POINTS 4 float\n0 0 0 1 0 0 0 nan 0 0 0 1\n' })),
      'INVALID_MESH',
      'point 2 has a non-finite coordinate: y = NaN',
    );
    expectZError(
      () => loadMesh(tiny({ points: 'POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 -inf\n' })),
      'INVALID_MESH',
      'point 3 has a non-finite coordinate: z = -Infinity',
    );
    expectZError(
      () => loadMesh(tinyBinary({ pts: [0, 0, 0, Infinity, 0, 0, 0, 1, 0, 0, 0, 1] })),
      'INVALID_MESH',
      'point 1 has a non-finite coordinate: x = Infinity',
    );
    expectZError(
      () => loadMesh(tiny({ data: 'POINT_DATA 4\nSCALARS s float 1\nLOOKUP_TABLE default\n1 NaN 3 4\n' })),
      'INVALID_MESH',
      "scalar 's' at point 1 is NaN",
    );
    expectZError(
      () => loadMesh(tinyBinary({ scalar: [1, 2, 3, -Infinity] })),
      'INVALID_MESH',
      "scalar 's' at point 3 is -Infinity",
    );
    expectZError(
      () => loadMesh(tiny({ data: 'POINT_DATA 4\nSCALARS s double 1\nLOOKUP_TABLE default\n1 2 1e300 4\n' })),
      'INVALID_MESH',
      "scalar 's' at point 2 is 1e+300, outside the float32 range",
    );
    expectZError(
      () => loadMesh(tiny({ data: 'CELL_DATA 1\nSCALARS c float 1\nLOOKUP_TABLE default\ninf\n' })),
      'INVALID_MESH',
      "cell scalar 'c' at cell 0 is Infinity",
    );
    // A non-finite value in an array that is not rendered does not matter.
    const m = loadMesh(
      tiny({
        data: 'POINT_DATA 4\nSCALARS s float 1\nLOOKUP_TABLE default\n1 2 3 4\nSCALARS t float 1\nLOOKUP_TABLE default\n1 nan 3 4\n',
      }),
    );
    expect(m.report.scalarName).toBe('s');
  });

  it('cell types: a quadratic tet subdivides, a voxel converts, a triangle alone is no volume, wrong counts are named', () => {
    const q = loadMesh(tinyBinary({ type: 24, conn: [0, 1, 2, 3, 0, 1, 2, 3, 0, 1] }));
    expect(q.report.conversions[0]).toBe('1 quadratic tetra cells (VTK 24) subdivided at their nodes into 8 tetra');
    expect(q.report.cellCounts.tetra).toBe(8);
    const v = loadMesh(tiny({ types: 'CELL_TYPES 1\n11\n', cells: 'CELLS 1 9\n8 0 1 2 3 0 1 2 3\n' }));
    expect(Array.from(v.connectivity)).toEqual([0, 1, 3, 2, 0, 1, 3, 2]);
    expect(v.report.conversions[0]).toBe('1 voxel cells (VTK 11) converted to 1 hexahedron');
    expectZError(
      () => loadMesh(tiny({ types: 'CELL_TYPES 1\n5\n', cells: 'CELLS 1 4\n3 0 1 2\n' })),
      'UNSUPPORTED_FORMAT',
      'the file has no 3D cells (1 triangle)',
    );
    expectZError(
      () => loadMesh(tiny({ types: 'CELL_TYPES 1\n300\n' })),
      'UNSUPPORTED_FORMAT',
      'cell 0 has VTK type 300, which is not a VTK cell type',
    );
    expectZError(
      () => loadMesh(tiny({ types: 'CELL_TYPES 1\n12\n' })),
      'INVALID_MESH',
      'cell 0 has VTK type 12 (hexahedron) with 4 point ids; a hexahedron has 8',
    );
    expectZError(
      () => loadMesh(tiny({ types: 'CELL_TYPES 1\n24\n' })),
      'INVALID_MESH',
      'cell 0 has VTK type 24 (quadratic tetra) with 4 point ids; a quadratic tetra has 10',
    );
  });

  it('linearizeQuadratic keeps the corners of a quadratic tet in a legacy file', () => {
    const m = loadMesh(tinyBinary({ type: 24, conn: [0, 1, 2, 3, 0, 1, 2, 3, 0, 1] }), { linearizeQuadratic: true });
    expect(Array.from(m.cellTypes)).toEqual([10]);
    expect(Array.from(m.connectivity)).toEqual([0, 1, 2, 3]);
    expect(m.report.conversions).toEqual(['1 quadratic tetra cells (VTK 24) reduced to their corner nodes: 1 tetra']);
  });

  it('an empty mesh is INVALID_MESH', () => {
    expectZError(
      () => loadMesh(tiny({ points: 'POINTS 0 float\n', cells: 'CELLS 0 0\n', types: 'CELL_TYPES 0\n', data: '' })),
      'INVALID_MESH',
      'empty mesh: the file has no points',
    );
    expectZError(
      () => loadMesh(tiny({ cells: 'CELLS 0 0\n', types: 'CELL_TYPES 0\n', data: '' })),
      'INVALID_MESH',
      'empty mesh: the file has no cells',
    );
  });

  it('garbage bytes and other formats', () => {
    const g = new Uint8Array(300);
    for (let i = 0; i < g.length; i++) g[i] = (i * 151 + 7) & 255;
    expectZError(() => loadMesh(g, { format: 'vtk' }), 'PARSE_ERROR', 'VTK line 1: not a legacy VTK file');
    const head = '# vtk DataFile Version 4.2\nx\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n';
    const withGarbage = new Uint8Array([...enc(head), ...new Uint8Array(48), ...g]);
    expectZError(() => loadMesh(withGarbage), 'PARSE_ERROR', /VTK byte \d+: unknown keyword/);
    expectZError(
      () => loadMesh(tiny({ head: '# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\n' })),
      'UNSUPPORTED_FORMAT',
      'DATASET POLYDATA is not supported',
    );
    expectZError(
      () => loadMesh(tiny({ head: '# vtk DataFile Version 4.2\nx\nTEXT\n' })),
      'PARSE_ERROR',
      "line 3: expected ASCII or BINARY, found 'TEXT'",
    );
    expectZError(
      () => loadMesh(tiny({ points: 'POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1x\n' })),
      'PARSE_ERROR',
      /line 6/,
      "found '1x'",
    );
    expectZError(
      () => loadMesh(tiny({ data: 'POINT_DATA 4\nSCALARS s float 1\n1 2 3 4\n' })),
      'PARSE_ERROR',
      /line 13/,
      "SCALARS 's' must be followed by LOOKUP_TABLE, found '1'",
    );
    expectZError(
      () => loadMesh(tiny({ data: 'POINT_DATA 4\nSCALARS s float 7\nLOOKUP_TABLE default\n' })),
      'PARSE_ERROR',
      /line 12/,
      "SCALARS 's': expected a component count (1-4) or LOOKUP_TABLE, found '7'",
    );
    expectZError(
      () => loadMesh(tiny({ data: 'POINT_DATA 4\nBOGUS s float\n' })),
      'PARSE_ERROR',
      "unknown keyword 'BOGUS' in POINT_DATA",
    );
  });

  it('scalar choice: a missing name lists the available ones; no scalar gives 0 with a warning', () => {
    expectZError(
      () => loadMesh(readFixture('blocks_binary_4.2.vtk'), { scalar: 'Density' }),
      'INVALID_ARGUMENT',
      "no scalar named 'Density'",
      "available: 'temp', 'vel (Magnitude)', 'vel (X)'",
      "'my var', 'mat'",
    );
    const none = loadMesh(tiny({ data: '' }));
    expect(Array.from(none.scalars)).toEqual([0, 0, 0, 0]);
    expect(none.scalarRange).toEqual([0, 0]);
    expect(none.report.scalarName).toBe('');
    expect(none.report.availableScalars).toEqual([]);
    expect(none.report.warnings).toEqual([
      'the file has no data array: the mesh renders with the constant scalar 0, so the transfer function shows its shape',
    ]);
    expectZError(() => loadMesh(tiny({ data: '' }), { scalar: 'x' }), 'INVALID_ARGUMENT', 'none (the file has no data arrays)');
  });

  it('a name used by a point and a cell array is listed qualified and picked either way', () => {
    const m = tiny({
      data: 'POINT_DATA 4\nSCALARS s float\nLOOKUP_TABLE default\n1 2 3 4\nCELL_DATA 1\nSCALARS s float\nLOOKUP_TABLE default\n9\n',
    });
    const d = loadMesh(m);
    expect(d.report.availableScalars).toEqual(['s (point)', 's (cell)']);
    expect(Array.from(d.scalars)).toEqual([1, 2, 3, 4]);
    expect(Array.from(loadMesh(m, { scalar: 's' }).scalars)).toEqual([1, 2, 3, 4]);
    expect(Array.from(loadMesh(m, { scalar: 's (cell)' }).scalars)).toEqual([9, 9, 9, 9]);
  });

  it('only cell scalars: averaged by default', () => {
    const d = loadMesh(tiny({ data: 'CELL_DATA 1\nSCALARS c float\nLOOKUP_TABLE default\n2.5\n' }));
    expect(d.report.scalarName).toBe('c');
    expect(Array.from(d.scalars)).toEqual([2.5, 2.5, 2.5, 2.5]);
    expect(d.report.conversions[0]).toContain("cell scalar 'c' averaged to points");
  });
});
