/** VTU: every encoding variant, the real FEA file (quadratic tets), hand-written and bad files. */
import { zlibSync } from 'fflate';
import { describe, expect, it } from 'vitest';
import { loadMesh, parseVtu } from '../../web/loaders/index';
import {
  MODEL_CELLS,
  MODEL_CELL_SCALARS,
  MODEL_POINTS,
  MODEL_POINT_SCALARS,
  MODEL_TYPES,
  NP,
  VTU_VARIANTS,
  vtuModel,
} from './fixtures';
import { enc, expectSameArray, expectReadme, expectZError, minMax, readFixture, readShared } from './helpers';
import type { VtuMesh } from './serialize';
import { encodeValues, writeVtu } from './serialize';

function cellToPoint(values: ArrayLike<number>, cells: number[][], np: number): number[] {
  const sum = new Array<number>(np).fill(0);
  const cnt = new Array<number>(np).fill(0);
  cells.forEach((c, ci) => c.forEach((p) => ((sum[p] += values[ci]), cnt[p]++)));
  return sum.map((s, i) => Math.fround(s / cnt[i]));
}

describe.each(Object.keys(VTU_VARIANTS))('VTU fixture %s', (name) => {
  const bytes = readFixture(name);
  const m = loadMesh(bytes, { fileName: name });

  it('reads points, cells and types exactly', () => {
    expect(m.report.format).toBe('vtu');
    expect(Array.from(m.points)).toEqual(MODEL_POINTS);
    expect(Array.from(m.cellTypes)).toEqual(MODEL_TYPES);
    expect(Array.from(m.connectivity)).toEqual(MODEL_CELLS.flat());
    expect(m.report.cellCounts).toEqual({ tetra: 2, pyramid: 1, wedge: 1, hexahedron: 1 });
    expect(m.bounds).toEqual([0, 2.25, 0, 1, -1, 2]);
    // The 3-component 'vel' is offered by magnitude and component.
    expect(m.report.availableScalars).toEqual([
      'temp',
      'vel (Magnitude)',
      'vel (X)',
      'vel (Y)',
      'vel (Z)',
      'pressure',
      'mat',
      'quality',
    ]);
    expect(m.report.warnings).toEqual([]);
  });

  it.each([...MODEL_POINT_SCALARS, ...MODEL_CELL_SCALARS].map((a) => a.name))('loads scalar %s exactly', (scalar) => {
    const s = loadMesh(bytes, { format: 'vtu', scalar });
    const pa = MODEL_POINT_SCALARS.find((a) => a.name === scalar);
    const want = pa
      ? Array.from(pa.values, Math.fround)
      : cellToPoint(MODEL_CELL_SCALARS.find((a) => a.name === scalar)!.values, MODEL_CELLS, NP);
    expect(Array.from(s.scalars)).toEqual(want);
  });
});

describe('VTU: the FEA bracket (quadratic tetrahedra, compressed, cell scalar only)', () => {
  const bytes = readShared('fea_bracket/original/dataset.vtu');

  it('subdivides by default: 8 tetras per quadratic tetra at its nodes, every file point kept', () => {
    const m = loadMesh(bytes, { fileName: 'dataset.vtu' });
    expect(m.report.points).toBe(102578);
    expect(m.report.cellCounts).toEqual({ tetra: 8 * 56786, pyramid: 0, wedge: 0, hexahedron: 0 });
    expect(m.report.conversions).toEqual([
      '56786 quadratic tetra cells (VTK 24) subdivided at their nodes into 454288 tetra',
      "cell scalar 'Equivalent (von-Mises) Stress (psi)' averaged to points (mean of the cells around each point, as ParaView's Cell Data to Point Data)",
    ]);
    // Every node is a vertex of some piece; the corners' positions are the file's.
    const used = new Uint8Array(m.report.points);
    for (const v of m.connectivity) used[v] = 1;
    expect(used.every((u) => u === 1)).toBe(true);
    const p = parseVtu(bytes);
    expectSameArray(m.points, p.points, 'points');
    ['-2', '2', '-2', '2', '0', '3.25'].forEach((b, i) => expectReadme(m.bounds[i], b));
  });

  it('with higherOrder: corners equals the README derivation, fea_bracket_tet.vtk, exactly (linearizeQuadratic the same)', () => {
    const m = loadMesh(bytes, { higherOrder: 'corners' });
    const ref = loadMesh(readShared('fea_bracket/fea_bracket_tet.vtk'));
    expect(m.report.points).toBe(16468);
    expect(m.report.cellCounts).toEqual({ tetra: 56786, pyramid: 0, wedge: 0, hexahedron: 0 });
    expectSameArray(m.points, ref.points, 'points');
    expectSameArray(m.connectivity, ref.connectivity, 'connectivity');
    expectSameArray(m.cellTypes, ref.cellTypes, 'cellTypes');
    expectSameArray(m.scalars, ref.scalars, 'scalars');
    expect(m.report.scalarName).toBe('Equivalent (von-Mises) Stress (psi)');
    expect(m.report.conversions).toEqual([
      '56786 quadratic tetra cells (VTK 24) reduced to their corner nodes: 56786 tetra',
      'dropped 86110 points that no rendered cell uses; points renumbered in file order',
      "cell scalar 'Equivalent (von-Mises) Stress (psi)' averaged to points (mean of the cells around each point, as ParaView's Cell Data to Point Data)",
    ]);
    // 102,578 file points - 86,110 mid-edge nodes = 16,468, as the README says.
    expect(102578 - 86110).toBe(16468);
    ['-2', '2', '-2', '2', '0', '3.25'].forEach((b, i) => expectReadme(m.bounds[i], b));
    const old = loadMesh(bytes, { linearizeQuadratic: true });
    expectSameArray(old.connectivity, m.connectivity, 'connectivity (linearizeQuadratic)');
    expectSameArray(old.scalars, m.scalars, 'scalars (linearizeQuadratic)');
  });

  it('holds the README counts and cell-scalar range before linearisation', () => {
    const p = parseVtu(bytes);
    expect(p.points.length / 3).toBe(102578);
    expect(p.cellTypes.length).toBe(56786);
    expect(p.cellTypes.every((t) => t === 24)).toBe(true);
    expect(p.connectivity.length).toBe(56786 * 10);
    expect(p.arrays.map((a) => `${a.name} (${a.association})`)).toEqual(['Equivalent (von-Mises) Stress (psi) (cell)']);
    const [lo, hi] = minMax(p.arrays[0].read());
    expectReadme(lo, '0.014035');
    expectReadme(hi, '23.269');
  });

  it('fails cleanly when truncated at several points', () => {
    for (const frac of [0.001, 0.01, 0.2, 0.5, 0.9, 0.999]) {
      const cut = bytes.subarray(0, Math.floor(bytes.length * frac));
      const e = expectZError(() => loadMesh(cut, { format: 'vtu', linearizeQuadratic: true }), 'PARSE_ERROR');
      expect(e.message).toMatch(/^VTU /);
    }
  });
});

describe('VTU: hand-written file with two pieces', () => {
  const m = loadMesh(readFixture('hand_two_pieces.vtu'));
  it('merges the pieces, decodes entities, skips the InformationKey', () => {
    expect(m.report.points).toBe(9);
    expect(Array.from(m.cellTypes)).toEqual([10, 14]);
    expect(Array.from(m.connectivity)).toEqual([0, 1, 2, 3, 4, 5, 6, 7, 8]);
    expect(Array.from(m.scalars)).toEqual([1.5, 2.5, 3.5, 4.5, 10, 20, 30, 40, 50]);
    expect(m.report.scalarName).toBe('T & p');
    expect(m.report.availableScalars).toEqual(['T & p', 'region']);
    // 'v' is only in piece 0 (issue 17: it must not become 0 in piece 1 silently).
    expect(m.report.warnings).toEqual(["the point array 'v' is left out: it is missing from 1 of 2 parts ('piece 1')"]);
    expect(m.report.conversions).toContain('2 pieces merged into one mesh');
    expect(m.bounds).toEqual([0, 3, 0, 1, 0, 1]);
    const r = loadMesh(readFixture('hand_two_pieces.vtu'), { scalar: 'region' });
    expect(Array.from(r.scalars)).toEqual([7, 7, 7, 7, 9, 9, 9, 9, 9]);
  });
});

// ---------------------------------------------------------------------------------------
// Bad files

const tet: VtuMesh = {
  points: [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1],
  cellTypes: [10],
  cells: [[0, 1, 2, 3]],
  pointData: [{ name: 's', type: 'float32', ncomp: 1, values: [1, 2, 3, 4] }],
};
const asText = (b: Uint8Array) => new TextDecoder('latin1').decode(b);
const fromText = (s: string) => Uint8Array.from(s, (c) => c.charCodeAt(0));
const edit = (b: Uint8Array, from: string | RegExp, to: string) => {
  const t = asText(b);
  const out = t.replace(from, to);
  if (out === t) throw new Error(`test edit found no ${String(from)}`);
  return fromText(out);
};
const load =
  (b: Uint8Array, o = {}) =>
  () =>
    loadMesh(b, { format: 'vtu', ...o });

describe('VTU: bad files', () => {
  it('the good tiny files load', () => {
    for (const o of Object.values(VTU_VARIANTS)) expect(Array.from(loadMesh(writeVtu(tet, o)).scalars)).toEqual([1, 2, 3, 4]);
  });

  it('truncated files fail with PARSE_ERROR at many cut points, for each encoding', () => {
    for (const [name, o] of Object.entries(VTU_VARIANTS)) {
      const full = writeVtu(vtuModel(), o);
      for (const frac of [0.05, 0.3, 0.5, 0.7, 0.85, 0.95]) {
        const cut = full.subarray(0, Math.floor(full.length * frac));
        const e = expectZError(load(cut), 'PARSE_ERROR');
        expect(e.message, `${name} cut at ${cut.length}`).toMatch(/^VTU /);
      }
    }
  });

  it('counts that disagree with the data', () => {
    // Points come first in the reading order, so they are the array found wrong.
    const bin = writeVtu(tet, { format: 'binary' });
    expectZError(
      load(edit(bin, 'NumberOfPoints="4"', 'NumberOfPoints="5"')),
      'PARSE_ERROR',
      "DataArray 'Points'",
      'its header says 48 bytes, but 15 Float32 values need 60',
    );
    const asc = writeVtu(tet, { format: 'ascii' });
    expectZError(
      load(edit(asc, 'NumberOfPoints="4"', 'NumberOfPoints="5"')),
      'PARSE_ERROR',
      /VTU line \d+/,
      'unexpected end of file, expected value 12 of 15 of Points',
    );
    expectZError(
      load(edit(asc, 'NumberOfPoints="4"', 'NumberOfPoints="3"')),
      'PARSE_ERROR',
      /VTU line \d+/,
      'Points holds more than the 9 values expected',
    );
    expectZError(load(edit(asc, 'NumberOfCells="1"', 'NumberOfCells="2"')), 'PARSE_ERROR', /VTU line \d+/, "DataArray 'offsets'");
    const zl = writeVtu(tet, { format: 'binary', compressed: true });
    expectZError(
      load(edit(zl, 'NumberOfPoints="4"', 'NumberOfPoints="6"')),
      'PARSE_ERROR',
      "DataArray 'Points'",
      'compression header gives 48 bytes',
      'need 72',
    );
    const app = writeVtu(tet, { format: 'appended', encoding: 'raw' });
    expectZError(
      load(edit(app, 'NumberOfPoints="4"', 'NumberOfPoints="7"')),
      'PARSE_ERROR',
      "DataArray 'Points'",
      'header says 48 bytes, but 21 Float32 values need 84',
    );
    // The point data's own count check, with the Points left consistent.
    const sOnly = edit(
      bin,
      /(<DataArray type="Float32" Name="s" format="binary">\s*)\S+/,
      (() => {
        const raw = new Uint8Array([...encodeValues([20], 'uint32', true), ...encodeValues([1, 2, 3, 4, 5], 'float32', true)]);
        return '$1' + btoa(String.fromCharCode(...raw));
      })(),
    );
    expectZError(load(sOnly), 'PARSE_ERROR', "DataArray 's'", 'its header says 20 bytes, but 4 Float32 values need 16');
  });

  it('a huge declared count fails fast', () => {
    const asc = writeVtu(tet, { format: 'ascii' });
    expectZError(
      load(edit(asc, 'NumberOfPoints="4"', 'NumberOfPoints="1000000000000"')),
      'PARSE_ERROR',
      'NumberOfPoints="1000000000000" is more than zsweep supports',
    );
    expectZError(
      load(edit(asc, 'NumberOfPoints="4"', 'NumberOfPoints="4000000000"')),
      'PARSE_ERROR',
      /12000000000 values need at least 23999999999 bytes of text/,
    );
    // A header that claims a huge array, consistent with the huge count: refused before inflating.
    const hugeHeader = (n: number) => {
      const z = zlibSync(new Uint8Array(16));
      const h = encodeValues([1, 12 * n, 0, z.length], 'uint32', true);
      const b64 = btoa(String.fromCharCode(...h)) + btoa(String.fromCharCode(...z));
      return fromText(
        `<VTKFile type="UnstructuredGrid" byte_order="LittleEndian" compressor="vtkZLibDataCompressor"><UnstructuredGrid><Piece NumberOfPoints="${n}" NumberOfCells="0"><Points><DataArray type="Float32" NumberOfComponents="3" format="binary">${b64}</DataArray></Points></Piece></UnstructuredGrid></VTKFile>`,
      );
    };
    expectZError(load(hugeHeader(300000000)), 'PARSE_ERROR', /compressed bytes cannot inflate to the 3600000000 bytes declared/);
    const raw = writeVtu(tet, { format: 'appended', encoding: 'raw', headerType: 'UInt64' });
    expectZError(
      load(edit(raw, 'NumberOfPoints="4"', 'NumberOfPoints="4000000000"')),
      'PARSE_ERROR',
      "DataArray 'Points'",
      'but 12000000000 Float32 values need 48000000000',
    );
  });

  it('bad point ids: out of range and negative', () => {
    for (const o of [{ format: 'ascii' }, { format: 'binary' }, { format: 'appended', compressed: true }] as const) {
      expectZError(
        load(writeVtu({ ...tet, cells: [[0, 1, 2, 4]] }, o)),
        'INVALID_MESH',
        'cell 0 (tetra) refers to point 4 at vertex 3, but the mesh has 4 points',
      );
      expectZError(
        load(writeVtu({ ...tet, cells: [[0, -3, 2, 1]] }, o)),
        'INVALID_MESH',
        'cell 0 (tetra) has a negative point id -3 at vertex 1',
      );
    }
    expectZError(
      load(writeVtu({ ...tet, cells: [[0, 1, 2, 9]] }, { format: 'binary', idType: 'int32', byteOrder: 'BigEndian' })),
      'INVALID_MESH',
      'refers to point 9 at vertex 3',
    );
  });

  it('NaN and Inf in coordinates and scalars', () => {
    for (const o of [
      { format: 'ascii' },
      { format: 'binary' },
      { format: 'appended', encoding: 'base64', compressed: true },
    ] as const) {
      expectZError(
        load(writeVtu({ ...tet, points: [0, 0, 0, 1, 0, 0, 0, NaN, 0, 0, 0, 1] }, o)),
        'INVALID_MESH',
        'point 2 has a non-finite coordinate: y = NaN',
      );
      expectZError(
        load(writeVtu({ ...tet, points: [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, -Infinity] }, o)),
        'INVALID_MESH',
        'point 3 has a non-finite coordinate: z = -Infinity',
      );
      expectZError(
        load(writeVtu({ ...tet, pointData: [{ name: 's', type: 'float32', ncomp: 1, values: [1, Infinity, 3, 4] }] }, o)),
        'INVALID_MESH',
        "scalar 's' at point 1 is Infinity",
      );
      expectZError(
        load(writeVtu({ ...tet, pointData: [], cellData: [{ name: 'c', type: 'float64', ncomp: 1, values: [NaN] }] }, o)),
        'INVALID_MESH',
        "cell scalar 'c' at cell 0 is NaN",
      );
    }
  });

  it('cells zsweep does not render: lower-dimensional alone, a polyhedron without faces, a short wedge', () => {
    expectZError(
      load(writeVtu({ ...tet, cellTypes: [5], cells: [[0, 1, 2]] }, { format: 'binary' })),
      'UNSUPPORTED_FORMAT',
      'the file has no 3D cells (1 triangle)',
    );
    expectZError(load(writeVtu({ ...tet, cellTypes: [42] }, { format: 'ascii' })), 'PARSE_ERROR', /polyhedr/);
    expectZError(
      load(writeVtu({ ...tet, cellTypes: [13] }, { format: 'ascii' })),
      'INVALID_MESH',
      'cell 0 has VTK type 13 (wedge) with 4 point ids; a wedge has 6',
    );
    expectZError(
      load(writeVtu({ ...tet, cellTypes: [80], cells: [[0, 1, 2, 3, 0, 1]] }, { format: 'ascii' })),
      'UNSUPPORTED_FORMAT',
      'cell 0 has VTK type 80 (Bezier wedge), which zsweep does not render',
    );
  });

  it('quadratic cells: 25 -> 8 hexahedra (7 derived centres), 24 -> 8 tetras; corners: 24 -> 10, 25 -> 12, unused mid-edge nodes dropped', () => {
    const pts = Array.from({ length: 20 * 3 }, (_, i) => i / 10);
    const q: VtuMesh = {
      points: pts,
      cellTypes: [25, 24],
      cells: [Array.from({ length: 20 }, (_, i) => i), [0, 1, 2, 4, 10, 11, 12, 13, 14, 15]],
      pointData: [{ name: 's', type: 'float32', ncomp: 1, values: Array.from({ length: 20 }, (_, i) => i) }],
    };
    const bytes = writeVtu(q, { format: 'binary', compressed: true });
    const d = load(bytes)();
    expect(Array.from(d.cellTypes)).toEqual([...new Array(8).fill(12), ...new Array(8).fill(10)]);
    expect(d.report.points).toBe(27);
    expect(d.report.conversions).toEqual([
      '1 quadratic hexahedron cells (VTK 25) subdivided at their nodes into 8 hexahedron',
      '1 quadratic tetra cells (VTK 24) subdivided at their nodes into 8 tetra',
    ]);
    // The first piece: corner 0, mid-edges 8 and 11, the -z face centre (derived), and above them
    // mid-edge 16, the -y and -x face centres and the body centre.
    expect(Array.from(d.connectivity.subarray(0, 8))).toEqual([0, 8, 24, 11, 16, 22, 26, 20]);
    // The -z face centre: -1/4 of corners 0..3 and 1/2 of mid-edges 8..11 (serendipity).
    expect(d.scalars[24]).toBeCloseTo(-0.25 * (0 + 1 + 2 + 3) + 0.5 * (8 + 9 + 10 + 11), 5);
    const m = loadMesh(bytes, { linearizeQuadratic: true });
    expect(Array.from(m.cellTypes)).toEqual([12, 10]);
    expect(Array.from(m.connectivity)).toEqual([0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 4]);
    expect(Array.from(m.scalars)).toEqual([0, 1, 2, 3, 4, 5, 6, 7]);
    expect(m.points.length).toBe(24);
    expect(m.report.conversions).toEqual([
      '1 quadratic hexahedron cells (VTK 25) reduced to their corner nodes: 1 hexahedron',
      '1 quadratic tetra cells (VTK 24) reduced to their corner nodes: 1 tetra',
      'dropped 12 points that no rendered cell uses; points renumbered in file order',
    ]);
  });

  it('an empty mesh is INVALID_MESH', () => {
    expectZError(
      load(writeVtu({ points: [], cellTypes: [], cells: [] }, { format: 'binary' })),
      'INVALID_MESH',
      'empty mesh: the file has no points',
    );
    expectZError(
      load(writeVtu({ ...tet, cellTypes: [], cells: [] }, { format: 'appended' })),
      'INVALID_MESH',
      'empty mesh: the file has no cells',
    );
  });

  it('garbage bytes, corrupt data and malformed XML', () => {
    const g = new Uint8Array(400);
    for (let i = 0; i < g.length; i++) g[i] = (i * 97 + 13) & 255;
    expectZError(load(g), 'PARSE_ERROR', /^VTU line \d+: /);
    expectZError(
      load(enc('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid">\n<UnstructuredGrid>\n</Piece>')),
      'PARSE_ERROR',
      'line 4',
      '</Piece> closes <UnstructuredGrid>',
    );
    expectZError(
      load(enc('<?xml version="1.0"?>\n<VTKFile type="PolyData"></VTKFile>')),
      'UNSUPPORTED_FORMAT',
      'VTKFile type "PolyData" is not supported',
    );
    expectZError(load(enc('<Foo/>')), 'PARSE_ERROR', 'root element is <Foo>');
    const bin = writeVtu(tet, { format: 'binary' });
    expectZError(
      load(edit(bin, /format="binary">\s+\S/, 'format="binary">\n  *')),
      'PARSE_ERROR',
      "invalid base64 character '*'",
    );
    const zl = writeVtu(tet, { format: 'binary', compressed: true });
    expectZError(load(edit(zl, /eJ[A-Za-z0-9+/]{4}/, 'eJAAAA')), 'PARSE_ERROR', /zlib block 0 of 1 (is corrupt|inflates to)/);
    expectZError(
      load(edit(zl, 'vtkZLibDataCompressor', 'vtkLZ4DataCompressor')),
      'UNSUPPORTED_FORMAT',
      'compressor "vtkLZ4DataCompressor" is not supported',
    );
    expectZError(
      load(edit(bin, 'type="Float32" Name="s"', 'type="Float17" Name="s"'), { scalar: 's' }),
      'PARSE_ERROR',
      "DataArray 's' has an unknown type 'Float17'",
    );
    expectZError(
      load(
        edit(
          bin,
          '<DataArray type="UInt8" Name="types" format="binary"',
          '<DataArray type="UInt8" Name="types" format="appended" offset="0"',
        ),
      ),
      'PARSE_ERROR',
      'DataArray \'types\' is format="appended" but the file has no <AppendedData>',
    );
  });

  it('a missing scalar name lists the available ones', () => {
    expectZError(
      load(readFixture('binary_zlib.vtu'), { scalar: 'nosuch' }),
      'INVALID_ARGUMENT',
      "no scalar named 'nosuch'",
      "available: 'temp', 'vel (Magnitude)', 'vel (X)', 'vel (Y)', 'vel (Z)', 'pressure', 'mat', 'quality'",
    );
  });
});
