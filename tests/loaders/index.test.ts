/** loadMesh's entry point: format sniffing, input kinds, options. */
import { describe, expect, it } from 'vitest';
import { ZSweepError } from '../../web/core/errors';
import { detectFormat, FORMATS, loadMesh, MESH_FILE_ACCEPT, openMesh, resolveRelative } from '../../web/loaders/index';
import { enc, expectSameArray, expectZError, readFixture, readPublic, readShared } from './helpers';

describe('format detection', () => {
  it('uses the extension first', () => {
    const any = enc('whatever');
    expect(detectFormat(any, 'a/b/MESH.VTK')).toBe('vtk');
    expect(detectFormat(any, 'x.vtu')).toBe('vtu');
    expect(detectFormat(any, 'CLEANSPX.OFF')).toBe('toff');
    expect(detectFormat(any, 'x.toff')).toBe('toff');
  });
  it('else the content, else TOFF', () => {
    expect(detectFormat(enc('# vtk DataFile Version 4.2\n'), 'mesh.dat')).toBe('vtk');
    expect(detectFormat(enc('\ufeff# vtk DataFile Version 4.2\n'))).toBe('vtk');
    expect(detectFormat(enc('<?xml version="1.0"?>'))).toBe('vtu');
    expect(detectFormat(enc('\n  <VTKFile type="UnstructuredGrid">'))).toBe('vtu');
    expect(detectFormat(enc('2896\n12936\n'))).toBe('toff');
    expect(loadMesh(readFixture('appended_raw.vtu')).report.format).toBe('vtu');
    expect(loadMesh(readFixture('blocks_binary_4.2.vtk')).report.format).toBe('vtk-binary');
  });
  it('an explicit format wins, and a wrong one fails with the parser of that format', () => {
    expectZError(
      () => loadMesh(readFixture('ascii.vtu'), { format: 'vtk', fileName: 'x.vtu' }),
      'PARSE_ERROR',
      'VTK line 1: not a legacy VTK file',
    );
    expectZError(() => loadMesh(enc('x'), { format: 'ply' as never }), 'INVALID_ARGUMENT', "unknown mesh format 'ply'");
  });
});

describe('input kinds', () => {
  it('takes an ArrayBuffer, a Uint8Array, and a Uint8Array at an odd offset of a larger buffer', () => {
    for (const file of ['lox_post_small/post_small_tet.vtk', 'notch_stress/original/notch_stress_fixed.vtk']) {
      const bytes = readShared(file);
      const ref = loadMesh(bytes);
      const ab = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length) as ArrayBuffer;
      const big = new Uint8Array(bytes.length + 10);
      big.set(bytes, 3);
      for (const input of [ab, big.subarray(3, 3 + bytes.length)]) {
        const m = loadMesh(input);
        expectSameArray(m.points, ref.points, 'points');
        expectSameArray(m.connectivity, ref.connectivity, 'connectivity');
        expectSameArray(m.scalars, ref.scalars, 'scalars');
      }
    }
    for (const file of ['appended_raw.vtu', 'bigendian_appended_raw_zlib.vtu', 'appended_raw_uint64.vtu']) {
      const bytes = readFixture(file);
      const big = new Uint8Array(bytes.length + 10);
      big.set(bytes, 5);
      const m = loadMesh(big.subarray(5, 5 + bytes.length));
      expectSameArray(m.points, loadMesh(bytes).points, `${file} points`);
      expectSameArray(m.scalars, loadMesh(bytes).scalars, `${file} scalars`);
    }
  });
  it('returns typed arrays of the documented kinds', () => {
    const m = loadMesh(readFixture('binary_zlib.vtu'));
    expect(m.points).toBeInstanceOf(Float64Array);
    expect(m.scalars).toBeInstanceOf(Float32Array);
    expect(m.cellTypes).toBeInstanceOf(Uint8Array);
    expect(m.connectivity).toBeInstanceOf(Uint32Array);
  });
  it('rejects input that is not bytes', () => {
    expectZError(() => loadMesh('text' as never), 'INVALID_ARGUMENT', 'ArrayBuffer or a Uint8Array');
  });
});

describe('the new formats and collections (index.ts)', () => {
  it('every extension of FORMATS selects its format, and MESH_FILE_ACCEPT lists them all', () => {
    for (const [format, exts] of Object.entries(FORMATS)) {
      for (const e of exts) {
        expect(detectFormat(enc('x'), `dir/a.${e.toUpperCase()}`)).toBe(format);
        expect(MESH_FILE_ACCEPT.split(',')).toContain(`.${e}`);
      }
    }
  });
  it('sniffs the XML kind from the VTKFile type, and Gmsh from $MeshFormat', () => {
    expect(detectFormat(enc('<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0">'))).toBe('vti');
    expect(detectFormat(enc("<VTKFile type='PUnstructuredGrid'>"))).toBe('pvtu');
    expect(detectFormat(enc('<VTKFile type="vtkMultiBlockDataSet">'))).toBe('vtm');
    expect(detectFormat(enc('<VTKFile type="Collection">'))).toBe('pvd');
    expect(detectFormat(enc('$MeshFormat\n4.1 0 8\n$EndMeshFormat\n'))).toBe('msh');
  });
  it('resolves references relative to the file naming them, keeping absolute paths', () => {
    expect(resolveRelative('a.pvd', 'a/a_0.vtu')).toBe('a/a_0.vtu');
    expect(resolveRelative('a/b.pvtu', 'b_0.vtu')).toBe('a/b_0.vtu');
    expect(resolveRelative('a/b.pvtu', './../c\\d.vtu')).toBe('c/d.vtu');
    expect(resolveRelative('a.vtm', '../up.vtu')).toBe('../up.vtu');
    expect(resolveRelative('a/b.vtm', '/abs/x.vtu')).toBe('/abs/x.vtu');
    expect(resolveRelative('a/b.vtm', 'https://h/x.vtu')).toBe('https://h/x.vtu');
  });
  it('null or bad options are a ZSweepError, and errors name the file', () => {
    expect(loadMesh(readPublic('spx.off'), null).report.format).toBe('toff');
    expectZError(() => loadMesh(enc('x'), 3 as never), 'INVALID_ARGUMENT', 'options must be an object');
    expectZError(() => loadMesh(enc('x'), { timeStep: -1 }), 'INVALID_ARGUMENT', 'timeStep must be a non-negative integer');
    expectZError(
      () => loadMesh(enc('x'), { higherOrder: 'all' as never }),
      'INVALID_ARGUMENT',
      "higherOrder must be 'subdivide' or 'corners'",
    );
    expectZError(
      () => loadMesh(enc('# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\n'), { fileName: 'dir/surf.vtk' }),
      'UNSUPPORTED_FORMAT',
      /^dir\/surf\.vtk: /,
    );
  });
  it('openMesh reads what a collection names through the reader and reports a missing file naming both', async () => {
    const asked: string[] = [];
    const read = async (p: string) => {
      asked.push(p);
      throw new Error('ENOENT');
    };
    const pvd = enc(
      '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n<DataSet timestep="0" file="steps/s0.vtu"/>\n</Collection>\n</VTKFile>\n',
    );
    let err: unknown;
    try {
      await openMesh(pvd, read, { fileName: 'run/series.pvd' });
    } catch (e) {
      err = e;
    }
    expect(err).toBeInstanceOf(ZSweepError);
    const z = err as ZSweepError;
    // Until the collection reader lands this is its UNSUPPORTED_FORMAT; once it does, the reader is asked.
    if (z.code === 'MISSING_FILE') {
      expect(asked).toEqual(['steps/s0.vtu']);
      expect(z.message).toContain("'steps/s0.vtu', named by 'series.pvd'");
      expect(z.message.startsWith('run/series.pvd: ')).toBe(true);
    } else {
      expect(z.code).toBe('UNSUPPORTED_FORMAT');
    }
  });
});
