/**
 * Legacy VTK against hostile input (issue 17): truncated files at every byte, CR-only and CRLF
 * line ends, words and lines over the scanner's limits, grids declared larger than their file,
 * and reading time linear in the input.
 */
import { describe, expect, it } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import { loadMesh, parseLegacyVtk } from '../../web/loaders/index';
import { MAX_LINE_LENGTH, MAX_TOKEN_LENGTH } from '../../web/loaders/text';
import { enc, expectSameArray, expectZError, readFixture } from './helpers';

const fixture = (name: string) => readFixture(`legacy/${name}`);
const latin1 = (b: Uint8Array) => new TextDecoder('latin1').decode(b);
const bytesOf = (s: string) => Uint8Array.from(s, (c) => c.charCodeAt(0));

describe('truncated files', () => {
  it.each([
    'curvilinear_binary.vtk',
    'rectilinear_binary.vtk',
    'image_binary.vtk',
    'poly_binary_5.1.vtk',
    'poly_binary_4.2.vtk',
    'blanked_ascii.vtk',
  ])('%s cut at every byte: a PARSE_ERROR that says so, or a file that ends between sections', (name) => {
    const full = fixture(name);
    const text = latin1(full);
    let failed = 0;
    for (let cut = 0; cut < full.length; cut++) {
      let err: unknown;
      try {
        parseLegacyVtk(full.subarray(0, cut));
      } catch (e) {
        err = e;
      }
      if (err === undefined) {
        // Only a cut between sections (the rest starts with a keyword) or inside the last
        // number of an ASCII block (which looks like a shorter number) reads without error.
        const next = text.slice(cut).trimStart();
        const inNumber = /[-+.\deE]$/.test(text.slice(0, cut)) && /^[-+.\deE]/.test(text.slice(cut));
        expect(
          /^[A-Z_]{4,}/.test(next) || next === '' || inNumber,
          `cut at ${cut} read without error before ${JSON.stringify(next.slice(0, 30))}`,
        ).toBe(true);
        continue;
      }
      failed++;
      expect(err, `cut at ${cut}`).toBeInstanceOf(ZSweepError);
      const msg = (err as ZSweepError).message;
      expect((err as ZSweepError).code, `cut at ${cut}: ${msg}`).toBe('PARSE_ERROR');
      expect(msg, `cut at ${cut}`).toMatch(/truncated|unexpected end of file|not a legacy VTK file/);
      expect(msg).not.toContain('\n');
    }
    expect(failed).toBeGreaterThan(full.length * 0.9);
  });

  it('a cut inside a binary block names the block, the bytes it needs and the bytes present', () => {
    const full = fixture('curvilinear_binary.vtk');
    const text = latin1(full);
    const head = /SCALARS temperature float *\nLOOKUP_TABLE default\n/.exec(text)!;
    const at = head.index + head[0].length;
    expectZError(
      () => parseLegacyVtk(full.subarray(0, at + 100)),
      'PARSE_ERROR',
      "POINT_DATA SCALARS 'temperature': 60 float32 values need 240 bytes, but only 100 bytes remain (truncated file or wrong count?)",
    );
    const pts = text.indexOf('POINTS 60 float\n') + 'POINTS 60 float\n'.length;
    expectZError(
      () => parseLegacyVtk(full.subarray(0, pts + 7)),
      'PARSE_ERROR',
      'POINTS: 180 float32 values need 720 bytes, but only 7 bytes remain',
    );
  });

  it("a cut inside LOOKUP_TABLE says the file is truncated, not only found 'LOOKUP_T'", () => {
    const full = fixture('curvilinear_binary.vtk');
    const cut = latin1(full).indexOf('LOOKUP_TABLE') + 8;
    expectZError(
      () => loadMesh(full.subarray(0, cut), { fileName: 'c.vtk' }),
      'PARSE_ERROR',
      /^c\.vtk: VTK byte \d+: the file is truncated: SCALARS 'material'.* LOOKUP_TABLE, found 'LOOKUP_T'$/,
    );
  });
});

describe('line ends', () => {
  it.each(['image_ascii.vtk', 'blanked_ascii_ug.vtk', 'poly_ascii_4.2.vtk'])(
    '%s with CR-only (old Mac) and CRLF line ends reads the same',
    (name) => {
      const lf = latin1(fixture(name));
      const want = parseLegacyVtk(bytesOf(lf));
      for (const eol of ['\r', '\r\n']) {
        const p = parseLegacyVtk(bytesOf(lf.replace(/\n/g, eol)));
        expectSameArray(p.points, want.points, 'points');
        expectSameArray(p.connectivity, want.connectivity, 'connectivity');
        expect(p.arrays.map((a) => a.name)).toEqual(want.arrays.map((a) => a.name));
        p.arrays.forEach((a, i) => expectSameArray(a.read(), want.arrays[i].read(), a.name));
      }
    },
  );

  it('errors in a CR-only file name the right line', () => {
    const lf = latin1(fixture('image_ascii.vtk')).replace('ORIGIN -1 0.5 2', 'ORIGIN -1 x 2');
    expectZError(
      () => parseLegacyVtk(bytesOf(lf.replace(/\n/g, '\r'))),
      'PARSE_ERROR',
      "VTK line 7: expected ORIGIN y, found 'x'",
    );
  });

  it('a binary file with CR-only line ends: the data after a header line starts after its CR, even at a 0x0A byte', () => {
    const be = (f: (d: DataView) => void, n: number) => {
      const b = new Uint8Array(n);
      f(new DataView(b.buffer));
      return latin1(b);
    };
    // The first coordinate's bytes are 0a 00 00 00 (a tiny float): an LF right after the CR.
    const pts = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1];
    const coords = be((d) => pts.forEach((v, i) => d.setFloat32(4 * i, v, false)), 48);
    const first = '\x0a\x00\x00\x00';
    const cells = be((d) => [4, 0, 1, 2, 3].forEach((v, i) => d.setInt32(4 * i, v, false)), 20);
    const file = `# vtk DataFile Version 4.2\rx\rBINARY\rDATASET UNSTRUCTURED_GRID\rPOINTS 4 float\r${first}${coords.slice(4)}\rCELLS 1 5\r${cells}\rCELL_TYPES 1\r${be((d) => d.setInt32(0, 10, false), 4)}\r`;
    const p = parseLegacyVtk(bytesOf(file));
    expect(p.points[0]).toBe(new DataView(bytesOf(first).buffer).getFloat32(0, false));
    expect(Array.from(p.points.subarray(1))).toEqual(pts.slice(1));
    expect(Array.from(p.connectivity)).toEqual([0, 1, 2, 3]);
  });
});

describe('limits on words and lines', () => {
  const head = '# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\n';
  it('a word over the limit is a ZSweepError, not "Invalid string length"', () => {
    expectZError(
      () => parseLegacyVtk(enc(head + 'POINTS 4 ' + 'f'.repeat(MAX_TOKEN_LENGTH + 1) + '\n')),
      'PARSE_ERROR',
      `a word of more than ${MAX_TOKEN_LENGTH} characters, where a keyword or value was expected`,
    );
    expectZError(
      () => parseLegacyVtk(enc(head + 'POINTS 1 float\n' + '1'.repeat(MAX_TOKEN_LENGTH + 5) + ' 0 0\n')),
      'PARSE_ERROR',
      `coordinate x of point 0 has more than ${MAX_TOKEN_LENGTH} characters`,
    );
  });

  it('a line over the limit is a ZSweepError', () => {
    const title = 'T'.repeat(MAX_LINE_LENGTH + 1);
    expectZError(
      () => parseLegacyVtk(enc(`# vtk DataFile Version 4.2\n${title}\nASCII\n`)),
      'PARSE_ERROR',
      /^VTK line 2: a line of more than 1048576 characters/,
    );
    // 64 MB of zero bytes (what /dev/zero gives): one line, refused after reading the limit.
    const zeros = new Uint8Array(64 << 20);
    const t = performance.now();
    expectZError(() => parseLegacyVtk(zeros), 'PARSE_ERROR', /^VTK line 1: a line of more than 1048576 characters/);
    zeros.set(enc('# vtk DataFile Version 4.2\nx\nBINARY\n'));
    expectZError(() => parseLegacyVtk(zeros), 'PARSE_ERROR', /^VTK line 4: a word of more than 65536 characters/);
    expect(performance.now() - t).toBeLessThan(500); // bounded by the limits, not by the 64 MB
  });
});

describe('structured grids larger than their file', () => {
  const sp = (rest: string) => enc(`# vtk DataFile Version 4.2\nx\nBINARY\nDATASET STRUCTURED_POINTS\n${rest}`);
  it('DIMENSIONS without data are bounded by the file size', () => {
    expectZError(
      () => parseLegacyVtk(sp('DIMENSIONS 100000 100000 100\n')),
      'PARSE_ERROR',
      /DIMENSIONS 100000 x 100000 x 100 make 1000000000000 points, more than the file's \d+ bytes hold data for/,
    );
    // 2^22 points are accepted without data (a shape with the constant scalar).
    expect(parseLegacyVtk(sp('DIMENSIONS 256 128 128\n')).points.length).toBe(3 * 256 * 128 * 128);
  });

  it('declared data counts are checked against DIMENSIONS and the bytes present before allocating', () => {
    expectZError(
      () => parseLegacyVtk(sp('DIMENSIONS 2048 2048 1024\nPOINT_DATA 4294967296\n')),
      'PARSE_ERROR',
      'the POINT_DATA count 4294967296 is larger than zsweep supports',
    );
    expectZError(
      () => parseLegacyVtk(sp('DIMENSIONS 1000 1000 1000\nPOINT_DATA 999\n')),
      'PARSE_ERROR',
      'POINT_DATA declares 999 values, but POINTS has 1000000000 points',
    );
    expectZError(
      () =>
        parseLegacyVtk(
          sp('DIMENSIONS 1000 1000 1000\nPOINT_DATA 1000000000\nSCALARS s float\nLOOKUP_TABLE default\n\x00\x00\x00\x00'),
        ),
      'PARSE_ERROR',
      "POINT_DATA SCALARS 's': 1000000000 float32 values need 4000000000 bytes, but only 4 bytes remain",
    );
    expectZError(
      () => parseLegacyVtk(sp('DIMENSIONS 11 11 11\nCELL_DATA 1001\n')),
      'PARSE_ERROR',
      'CELL_DATA declares 1001 values, but CELLS has 1000 cells',
    );
  });

  it('inconsistent structured sections are PARSE_ERRORs naming them', () => {
    const ds = (type: string, rest: string) => enc(`# vtk DataFile Version 4.2\nx\nASCII\nDATASET ${type}\n${rest}`);
    expectZError(
      () => parseLegacyVtk(ds('STRUCTURED_GRID', 'DIMENSIONS 2 2 2\nPOINTS 7 float\n')),
      'PARSE_ERROR',
      'POINTS has 7 points, but DIMENSIONS 2 x 2 x 2 make 8',
    );
    expectZError(
      () => parseLegacyVtk(ds('RECTILINEAR_GRID', 'DIMENSIONS 2 2 2\nX_COORDINATES 3 float\n0 1 2\n')),
      'PARSE_ERROR',
      'X_COORDINATES has 3 values, but DIMENSIONS has 2 in x',
    );
    expectZError(
      () => parseLegacyVtk(ds('RECTILINEAR_GRID', 'DIMENSIONS 2 2 2\nX_COORDINATES 2 float\n0 1\nY_COORDINATES 2 float\n0 1\n')),
      'PARSE_ERROR',
      'no Z_COORDINATES section',
    );
    expectZError(
      () => parseLegacyVtk(ds('STRUCTURED_POINTS', 'DIMENSIONS 0 2 2\n')),
      'PARSE_ERROR',
      'DIMENSIONS 0 2 2 must be at least 1 in every axis',
    );
    expectZError(
      () => parseLegacyVtk(ds('STRUCTURED_POINTS', 'DIMENSIONS 2 2.5 2\n')),
      'PARSE_ERROR',
      'expected the DIMENSIONS y count (a non-negative integer), found 2.5',
    );
    expectZError(
      () => parseLegacyVtk(ds('STRUCTURED_POINTS', 'DIMENSIONS 2 2 2\nCELLS 1 5\n')),
      'PARSE_ERROR',
      "unknown keyword 'CELLS'",
    );
    expectZError(
      () => parseLegacyVtk(ds('STRUCTURED_GRID', 'POINTS 8 float\n' + '0 '.repeat(24))),
      'PARSE_ERROR',
      'DATASET STRUCTURED_GRID has no DIMENSIONS',
    );
    expectZError(
      () => parseLegacyVtk(ds('POLYDATA', '')),
      'UNSUPPORTED_FORMAT',
      'DATASET POLYDATA is not supported; zsweep reads UNSTRUCTURED_GRID, STRUCTURED_POINTS, STRUCTURED_GRID, RECTILINEAR_GRID',
    );
  });
});

describe('reading is linear in the input', () => {
  /** An ASCII file with `k` one-value-per-point FIELD arrays (each with a METADATA block). */
  function manyArrays(k: number): Uint8Array {
    const parts = [
      '# vtk DataFile Version 5.1\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 4\nOFFSETS vtktypeint64\n0 4\nCONNECTIVITY vtktypeint64\n0 1 2 3\nCELL_TYPES 1\n10\nPOINT_DATA 4\n',
    ];
    parts.push(`FIELD FieldData ${k}\n`);
    for (let i = 0; i < k; i++) parts.push(`a${i} 1 4 float\n1 2 3 ${i}\nMETADATA\nINFORMATION 0\n\n`);
    return enc(parts.join(''));
  }

  it('8x the arrays take well under 64x the time (quadratic); best of alternating runs, for a loaded machine', () => {
    const small = manyArrays(2500);
    const big = manyArrays(20000);
    expect(parseLegacyVtk(big).arrays.length).toBe(20000);
    let ts = Infinity;
    let tb = Infinity;
    for (let r = 0; r < 5; r++) {
      let t = performance.now();
      parseLegacyVtk(small);
      ts = Math.min(ts, performance.now() - t);
      t = performance.now();
      parseLegacyVtk(big);
      tb = Math.min(tb, performance.now() - t);
    }
    expect(tb / ts, `${ts.toFixed(1)} ms for ${small.length} bytes, ${tb.toFixed(1)} ms for ${big.length} bytes`).toBeLessThan(
      24,
    );
  });
});
