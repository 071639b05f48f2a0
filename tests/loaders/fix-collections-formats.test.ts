/**
 * Formats users have that zsweep does not read (issue 13): refused by name with
 * UNSUPPORTED_FORMAT, by extension and by signature, instead of a TOFF or VTU parse error.
 * Real files from ../shared/data (formats/README.md gives their provenance).
 */
import { existsSync } from 'node:fs';
import { resolve } from 'node:path';
import { describe, expect, it } from 'vitest';
import { detectFormat, loadMesh, MESH_FILE_ACCEPT, openMesh } from '../../web/loaders/index';
import { enc, expectZError, readShared, SHARED_DATA } from './helpers';

const READS = `(zsweep reads: ${MESH_FILE_ACCEPT.split(',').join(' ')})`;
const shared = (rel: string) => (existsSync(resolve(SHARED_DATA, rel)) ? it : it.skip);

describe('formats not read are refused by name', () => {
  shared('formats/mug.e')('Exodus II (netCDF 3, mug.e): by extension and, renamed, by signature', () => {
    const b = readShared('formats/mug.e');
    expectZError(
      () => loadMesh(b, { fileName: 'mug.e' }),
      'UNSUPPORTED_FORMAT',
      `mug.e: Exodus II files are not read yet ${READS}`,
    );
    expectZError(() => loadMesh(b, { fileName: 'mug.bin' }), 'UNSUPPORTED_FORMAT', /^mug\.bin: Exodus II files are not read yet/);
    expectZError(() => loadMesh(b), 'UNSUPPORTED_FORMAT', /^Exodus II files are not read yet/);
  });

  shared('disk_out_ref/original/disk_out_ref.ex2')('Exodus II (disk_out_ref.ex2, CDF\\x01)', () => {
    expectZError(
      () => loadMesh(readShared('disk_out_ref/original/disk_out_ref.ex2'), { fileName: 'disk_out_ref.ex2' }),
      'UNSUPPORTED_FORMAT',
      'disk_out_ref.ex2: Exodus II files are not read yet',
    );
  });

  shared('formats/dolfinx/no_checkpoint.xdmf')(
    'XDMF (dolfinx): by extension and, renamed, by its <Xdmf> root; its HDF5 file too',
    () => {
      const x = readShared('formats/dolfinx/no_checkpoint.xdmf');
      expectZError(
        () => loadMesh(x, { fileName: 'no_checkpoint.xdmf' }),
        'UNSUPPORTED_FORMAT',
        `no_checkpoint.xdmf: XDMF files are not read yet ${READS}`,
      );
      expectZError(
        () => loadMesh(x, { fileName: 'no_checkpoint.xml' }),
        'UNSUPPORTED_FORMAT',
        'no_checkpoint.xml: XDMF files are not read yet',
      );
      const h = readShared('formats/dolfinx/no_checkpoint.h5');
      expectZError(
        () => loadMesh(h, { fileName: 'no_checkpoint.h5' }),
        'UNSUPPORTED_FORMAT',
        'no_checkpoint.h5: HDF5 files (including VTKHDF) are not read yet',
      );
      expectZError(
        () => loadMesh(h, { fileName: 'data' }),
        'UNSUPPORTED_FORMAT',
        'data: HDF5 files (including VTKHDF) are not read yet',
      );
    },
  );

  it('netCDF-4 Exodus (HDF5 inside) named .exo says Exodus; plain netCDF says netCDF', () => {
    const hdf5 = new Uint8Array([0x89, 0x48, 0x44, 0x46, 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 0]);
    expectZError(() => loadMesh(hdf5, { fileName: 'a.exo' }), 'UNSUPPORTED_FORMAT', 'a.exo: Exodus II files are not read yet');
    expectZError(() => loadMesh(hdf5, { fileName: 'a.vtkhdf' }), 'UNSUPPORTED_FORMAT', 'a.vtkhdf: HDF5 files');
    const nc = enc('CDF\x02\0\0\0\0\0\0\0\0');
    expectZError(() => loadMesh(nc, { fileName: 'a.nc' }), 'UNSUPPORTED_FORMAT', 'a.nc: netCDF files are not read yet');
    expectZError(() => loadMesh(nc, { fileName: 'a.off' }), 'UNSUPPORTED_FORMAT', 'a.off: netCDF files are not read yet');
    for (const ext of ['e', 'exo', 'ex2', 'g'])
      expect(() => detectFormat(new Uint8Array(0), `x.${ext}`)).toThrow('Exodus II files are not read yet');
    for (const ext of ['nc', 'ncdf']) expect(() => detectFormat(new Uint8Array(0), `x.${ext}`)).toThrow('netCDF files');
    for (const ext of ['h5', 'hdf5', 'vtkhdf', 'hdf'])
      expect(() => detectFormat(new Uint8Array(0), `x.${ext}`)).toThrow('HDF5 files');
    for (const ext of ['xdmf', 'xmf']) expect(() => detectFormat(new Uint8Array(0), `x.${ext}`)).toThrow('XDMF files');
  });

  it('PolyData (.vtp, or a PolyData VTKFile by content) says zsweep renders volumes', () => {
    const vtp = enc(
      '<?xml version="1.0"?><VTKFile type="PolyData"><PolyData><Piece NumberOfPoints="0" NumberOfPolys="0"/></PolyData></VTKFile>',
    );
    expectZError(
      () => loadMesh(vtp, { fileName: 's.vtp' }),
      'UNSUPPORTED_FORMAT',
      `s.vtp: PolyData (surfaces) files are not read: zsweep renders volumes ${READS}`,
    );
    expectZError(
      () => loadMesh(vtp, { fileName: 's.xml' }),
      'UNSUPPORTED_FORMAT',
      's.xml: PolyData (surfaces) files are not read: zsweep renders volumes',
    );
  });

  it('none of them is offered by the file input', () => {
    for (const ext of ['e', 'exo', 'ex2', 'g', 'nc', 'ncdf', 'h5', 'hdf5', 'vtkhdf', 'hdf', 'xdmf', 'xmf', 'vtp'])
      expect(MESH_FILE_ACCEPT.split(',')).not.toContain(`.${ext}`);
  });

  it('openMesh of a .vtm naming an Exodus block: the block is left out, the rest loads', async () => {
    const vtm = enc(
      '<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet><DataSet index="0" name="ex" file="m.e"/><DataSet index="1" name="v" file="v.vtu"/></vtkMultiBlockDataSet></VTKFile>',
    );
    const vtu = enc(`<VTKFile type="UnstructuredGrid"><UnstructuredGrid><Piece NumberOfPoints="4" NumberOfCells="1">
<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1</DataArray></Points>
<Cells><DataArray type="Int32" Name="connectivity" format="ascii">0 1 2 3</DataArray>
<DataArray type="Int32" Name="offsets" format="ascii">4</DataArray><DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>
</Piece></UnstructuredGrid></VTKFile>`);
    const files = new Map([
      ['m.e', enc('CDF\x01 num_nodes')],
      ['v.vtu', vtu],
    ]);
    const m = await openMesh(vtm, async (p) => files.get(p)!, { fileName: 'b.vtm' });
    expect(m.report.blocks).toEqual(['v']);
    expect(m.report.warnings[0]).toBe(`block 'ex' (m.e) left out: Exodus II files are not read yet ${READS}`);
  });
});
