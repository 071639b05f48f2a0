import { describe, expect, it } from 'vitest';
import { loadMesh } from '../../web/loaders/index';
import { enc, expectSig, expectZError, minMax, readPublic, readShared } from './helpers';

/** An independent reading of CLEANSPX.OFF: its layout is plain (2 header lines, no comments). */
function naiveToff(text: string): { pts: number[][]; cells: number[][] } {
  const lines = text.split('\n').filter((l) => l.trim() !== '');
  const np = Number(lines[0]);
  const nc = Number(lines[1]);
  const pts = lines.slice(2, 2 + np).map((l) => l.trim().split(/\s+/).map(Number));
  const cells = lines.slice(2 + np, 2 + np + nc).map((l) => l.trim().split(/\s+/).map(Number));
  return { pts, cells };
}

describe('TOFF: the SPX dataset', () => {
  const bytes = readShared('spx/CLEANSPX.OFF');
  const mesh = loadMesh(bytes, { fileName: 'CLEANSPX.OFF' });

  it('has the README counts, ranges and bounds', () => {
    expect(mesh.report.format).toBe('toff');
    expect(mesh.report.points).toBe(2896);
    expect(mesh.points.length).toBe(2896 * 3);
    expect(mesh.report.cells).toBe(12936);
    expect(mesh.report.cellCounts).toEqual({ tetra: 12936, pyramid: 0, wedge: 0, hexahedron: 0 });
    expect(mesh.cellTypes.every((t) => t === 10)).toBe(true);
    expect(mesh.connectivity.length).toBe(12936 * 4);
    expect(minMax(mesh.connectivity)).toEqual([0, 2895]);
    expect(mesh.scalarRange).toEqual([Math.fround(0.2), 1]);
    const [x0, x1, y0, y1, z0, z1] = mesh.bounds;
    expectSig(x0, 4.06, 3);
    expectSig(x1, 10.0, 3);
    expect(y0).toBe(0);
    expectSig(y1, 6.95, 3);
    expectSig(z0, -8.67, 3);
    expectSig(z1, 0.725, 3);
    expect(mesh.report.scalarName).toBe('scalar');
    expect(mesh.report.availableScalars).toEqual(['scalar']);
    expect(mesh.report.warnings).toEqual([]);
  });

  it('matches an independent split()-based reading exactly', () => {
    const ref = naiveToff(new TextDecoder().decode(bytes));
    for (let i = 0; i < ref.pts.length; i++) {
      const [x, y, z, s] = ref.pts[i];
      expect([mesh.points[3 * i], mesh.points[3 * i + 1], mesh.points[3 * i + 2]]).toEqual([x, y, z]);
      expect(mesh.scalars[i]).toBe(Math.fround(s));
    }
    expect(Array.from(mesh.connectivity)).toEqual(ref.cells.flat());
  });

  it('public/data/spx.off is the same file', () => {
    expect(Buffer.from(readPublic('spx.off')).equals(Buffer.from(bytes))).toBe(true);
  });
});

describe('TOFF: layout variants', () => {
  const body = '0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n1 1 1 5\n0 1 1 6\n';
  it('takes the header on one line or two, comments, blank lines, CRLF and CR-only line ends', () => {
    const a = loadMesh(enc(`6 1\n${body}0 1 2 3\n`), { format: 'toff' });
    const b = loadMesh(enc(`# a comment\n\n6\n   \n# another\n1\n${body}\n0 1 2 3\n`), { format: 'toff' });
    const c = loadMesh(enc(`6 1\r\n${body.replace(/\n/g, '\r\n')}0 1 2 3\r\n`), { format: 'toff' });
    const d = loadMesh(enc(`# old Mac\r6\r1\r${body.replace(/\n/g, '\r')}0 1 2 3\r`), { format: 'toff' });
    for (const m of [b, c, d]) {
      expect(Array.from(m.points)).toEqual(Array.from(a.points));
      expect(Array.from(m.scalars)).toEqual([1, 2, 3, 4, 5, 6]);
      expect(Array.from(m.connectivity)).toEqual([0, 1, 2, 3]);
    }
    // Points 4 and 5 (values 5, 6) are in no cell: ignored by the range.
    expect(a.scalarRange).toEqual([1, 4]);
    expect(a.bounds).toEqual([0, 1, 0, 1, 0, 1]);
  });

  it('gives cell types by id count: 4 tetra, 5 pyramid, 6 wedge, 8 hexahedron', () => {
    const pts = Array.from({ length: 8 }, (_, i) => `${i & 1} ${(i >> 1) & 1} ${(i >> 2) & 1} ${i}`).join('\n');
    const m = loadMesh(enc(`8 4\n${pts}\n0 1 2 4\n0 1 3 2 4\n0 1 2 4 5 6\n0 1 3 2 4 5 7 6\n`), { format: 'toff' });
    expect(Array.from(m.cellTypes)).toEqual([10, 14, 13, 12]);
    expect(m.report.cellCounts).toEqual({ tetra: 1, pyramid: 1, wedge: 1, hexahedron: 1 });
    expect(m.connectivity.length).toBe(4 + 5 + 6 + 8);
  });

  it('is chosen by content when there is no file name', () => {
    expect(loadMesh(enc(`4 1\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 1 2 3\n`)).report.format).toBe('toff');
  });
});

describe('TOFF: bad files', () => {
  const good = '4 1\n0 0 0 0\n1 0 0 1\n0 1 0 2\n0 0 1 3\n0 1 2 3\n';
  const load = (s: string) => () => loadMesh(enc(s), { format: 'toff' });

  it('rejects a cell with an id count that is no cell type, naming the line', () => {
    expectZError(load('4 1\n0 0 0 0\n1 0 0 1\n0 1 0 2\n0 0 1 3\n0 1 2\n'), 'PARSE_ERROR', 'line 6', 'cell 0 has 3 point ids');
    expectZError(load('7 1\n' + '0 0 0 0\n'.repeat(7) + '0 1 2 3 4 5 6\n'), 'PARSE_ERROR', 'line 9', 'cell 0 has 7 point ids');
    expectZError(load('9 1\n' + '0 0 0 0\n'.repeat(9) + '0 1 2 3 4 5 6 7 8\n'), 'PARSE_ERROR', 'line 11', 'more than 8');
  });

  it('rejects truncation at several points', () => {
    expectZError(load(''), 'PARSE_ERROR', 'the file is empty');
    expectZError(load('# only a comment\n'), 'PARSE_ERROR', 'no header');
    expectZError(load('4\n'), 'PARSE_ERROR', 'cell count');
    expectZError(load('4 1\n0 0 0 0\n1 0 0 1\n'), 'PARSE_ERROR', 'ends after 2 of 4 points');
    expectZError(load(good.slice(0, good.indexOf('0 1 2 3'))), 'PARSE_ERROR', 'ends after 0 of 1 cells');
    expectZError(load('1000 1\n0 0 0 0\n'), 'PARSE_ERROR', 'line 1', 'need at least 2001 bytes', 'only 8 bytes follow');
    expectZError(load(good.slice(0, good.length - 3)), 'PARSE_ERROR', 'the file is truncated: 0 of 1 cells present');
    expectZError(load(good.replace('0 0 1 3\n', '0 0 1\n')), 'PARSE_ERROR', 'line 5', 'point 3 has 3 values');
  });

  it('rejects a header that declares more than is present', () => {
    // Long lines so that the byte-count check passes and the real end of data is found.
    const long = '4 2\n' + '0.000000 0.000000 0.000000 0.000000\n'.repeat(4) + '0 1 2 3\n';
    expectZError(load(long), 'PARSE_ERROR', 'ends after 1 of 2 cells');
    const morePts = '5 1\n' + '0.000000 0.000000 0.000000 0.000000\n'.repeat(4) + '0 1 2 3\n';
    // The cell line is read as point 4; then no cell is left.
    expectZError(load(morePts), 'PARSE_ERROR', 'ends after 0 of 1 cells');
  });

  it('fails fast on a huge declared count', () => {
    expectZError(load('1000000000000 5\n0 0 0 0\n'), 'PARSE_ERROR', 'more than zsweep supports');
    expectZError(load('4000000000 4000000000\n0 0 0 0\n'), 'PARSE_ERROR', 'need at least', 'bytes follow');
  });

  it('rejects bad ids: out of range, negative, fractional', () => {
    expectZError(load(good.replace('0 1 2 3\n', '0 1 2 4\n')), 'INVALID_MESH', 'line 6', 'cell 0 refers to point 4', 'ids 0..3');
    expectZError(load(good.replace('0 1 2 3\n', '0 -1 2 3\n')), 'INVALID_MESH', 'line 6', 'negative point id -1');
    expectZError(load(good.replace('0 1 2 3\n', '0 1.5 2 3\n')), 'PARSE_ERROR', 'line 6', '1.5');
  });

  it('rejects NaN and Inf in coordinates and scalars, naming line and point', () => {
    expectZError(load(good.replace('1 0 0 1', 'nan 0 0 1')), 'INVALID_MESH', 'line 3', 'point 1', 'coordinate x = NaN');
    expectZError(load(good.replace('0 1 0 2', '0 1 inf 2')), 'INVALID_MESH', 'line 4', 'point 2', 'coordinate z = Infinity');
    expectZError(load(good.replace('0 0 1 3', '0 0 1 -Infinity')), 'INVALID_MESH', 'line 5', 'point 3', 'scalar = -Infinity');
    expectZError(load(good.replace('0 0 1 3', '0 0 1 NaN')), 'INVALID_MESH', 'line 5', 'scalar = NaN');
    expectZError(load(good.replace('0 0 1 3', '0 0 1 1e999')), 'INVALID_MESH', 'line 5', 'scalar = Infinity');
  });

  it('rejects an empty mesh', () => {
    expectZError(load('0 0\n'), 'INVALID_MESH', 'empty mesh', 'no points');
    expectZError(load('4 0\n0 0 0 0\n1 0 0 1\n0 1 0 2\n0 0 1 3\n'), 'INVALID_MESH', 'empty mesh', 'no cells');
  });

  it('rejects garbage bytes with a parse error naming the line and the token', () => {
    expectZError(load('4 1\n0 0 0 0\n1 0 zz 1\n'), 'PARSE_ERROR', 'line 3', "'zz'");
    const garbage = new Uint8Array(256);
    for (let i = 0; i < garbage.length; i++) garbage[i] = (i * 73 + 19) & 255;
    expectZError(() => loadMesh(garbage, { format: 'toff' }), 'PARSE_ERROR', 'TOFF line');
    expectZError(load('OFF\n4 1\n'), 'PARSE_ERROR', 'line 1', "'OFF'");
  });

  it('rejects a scalar name TOFF does not have, listing the available one', () => {
    expectZError(
      () => loadMesh(enc(good), { format: 'toff', scalar: 'Pressure' }),
      'INVALID_ARGUMENT',
      "'Pressure'",
      "available: 'scalar'",
    );
  });
});
