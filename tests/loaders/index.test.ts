/** loadMesh's entry point: format sniffing, input kinds, options. */
import { describe, expect, it } from 'vitest';
import { detectFormat, loadMesh } from '../../web/loaders/index';
import { enc, expectSameArray, expectZError, readFixture, readShared } from './helpers';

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
    expectZError(() => loadMesh(readFixture('ascii.vtu'), { format: 'vtk', fileName: 'x.vtu' }), 'PARSE_ERROR', 'VTK line 1: not a legacy VTK file');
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
