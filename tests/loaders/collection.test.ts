/**
 * Collections on VTK-written files (tests/loaders/gen/xml_vtk.py): parallel pieces merge into
 * the whole dataset, .vtm blocks (nested) merge with their names, .pvd steps, the files each
 * names, missing files, arrays missing from some parts (issue 17 item 5), cycles.
 */
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { describe, expect, it } from 'vitest';
import type { MeshData } from '../../web/core/types';
import { loadMesh, openMesh, referencedFiles } from '../../web/loaders/index';
import type { LoadMeshOptions } from '../../web/loaders/index';
import { enc, expectZError, FIXTURES } from './helpers';

const DIR = resolve(FIXTURES, 'xml');
const bytesOf = (rel: string) => new Uint8Array(readFileSync(resolve(DIR, rel)));
const read = async (rel: string) => bytesOf(rel);
const open = (name: string, o: LoadMeshOptions = {}) => openMesh(bytesOf(name), read, { fileName: name, ...o });
const load = (name: string, o: LoadMeshOptions = {}) => loadMesh(bytesOf(name), { fileName: name, ...o });

function expectSameMesh(a: MeshData, b: MeshData): void {
  expect(Array.from(a.points)).toEqual(Array.from(b.points));
  expect(Array.from(a.cellTypes)).toEqual(Array.from(b.cellTypes));
  expect(Array.from(a.connectivity)).toEqual(Array.from(b.connectivity));
  expect(a.report.availableScalars).toEqual(b.report.availableScalars);
  expect(Array.from(a.scalars)).toEqual(Array.from(b.scalars));
}

describe('parallel structured files merge into the whole grid', () => {
  it.each([
    ['wavelet.pvti', 'wavelet.vti', ['wavelet_0.vti', 'wavelet_1.vti', 'wavelet_2.vti']],
    ['wavelet.pvts', 'wavelet.vts', ['wavelet_0.vts', 'wavelet_1.vts', 'wavelet_2.vts']],
    ['wavelet.pvtr', 'wavelet.vtr', ['wavelet_0.vtr', 'wavelet_1.vtr']],
  ])('%s equals %s', async (par, whole, pieces) => {
    expect(referencedFiles(bytesOf(par), par)).toEqual(pieces);
    const m = await open(par);
    expect(m.report.format).toBe(par.split('.')[1]);
    expect(m.report.blocks).toEqual(pieces);
    expectSameMesh(m, load(whole));
  });
});

describe('.pvtu', () => {
  it('three tetrahedral pieces: the cells of the whole, each piece with its own points', async () => {
    const m = await open('wavelet.pvtu');
    const whole = load('wavelet_tets.vtu');
    expect(m.report.format).toBe('pvtu');
    expect(m.report.blocks).toEqual(['wavelet_0.vtu', 'wavelet_1.vtu', 'wavelet_2.vtu']);
    expect(m.report.cells).toBe(whole.report.cells);
    expect(m.report.points).toBe(90 + 75 + 100);
    expect(m.bounds).toEqual(whole.bounds);
    expect(m.scalarRange).toEqual(whole.scalarRange);
    expect(m.report.conversions).toContain('3 pieces merged into one mesh');
  });

  it('ghost cells (one ghost level, DUPLICATECELL) are left out', async () => {
    const m = await open('wavelet_ghost.pvtu');
    const whole = load('wavelet_tets.vtu');
    expect(m.report.cells).toBe(whole.report.cells);
    expect(m.report.fileCells).toBeGreaterThan(whole.report.cells);
    expect(m.report.warnings).toContain(`${m.report.fileCells! - m.report.cells} hidden or duplicate ghost cells left out`);
    expect(m.report.availableScalars).not.toContain('vtkGhostType');
  });
});

describe('.vtm', () => {
  it('nested blocks merge in order, named by their path', async () => {
    expect(referencedFiles(bytesOf('blocks.vtm'), 'blocks.vtm')).toEqual(['blocks/blocks_0.vti', 'blocks/blocks_1.vts', 'blocks/blocks_2.vtr']);
    const m = await open('blocks.vtm');
    expect(m.report.format).toBe('vtm');
    expect(m.report.blocks).toEqual(['image', 'inner/curved', 'inner/rect']);
    // Each block is its VTK conversion, appended: points concatenated, ids shifted.
    const refs = ['blocks_ref_image.vtu', 'blocks_ref_curved.vtu', 'blocks_ref_rect.vtu'].map((f) => load(f));
    expect(Array.from(m.points)).toEqual(refs.flatMap((r) => Array.from(r.points)));
    let shift = 0;
    const conn: number[] = [];
    for (const r of refs) {
      conn.push(...Array.from(r.connectivity, (v) => v + shift));
      shift += r.report.points;
    }
    expect(Array.from(m.connectivity)).toEqual(conn);
    for (const s of ['temp', 'vel (Y)', 'mat']) {
      const got = loadMesh(bytesOf('blocks.vtm'), { fileName: 'blocks.vtm', scalar: s, related: relatedOf('blocks.vtm') });
      expect(Array.from(got.scalars), s).toEqual(refs.flatMap((r) => Array.from(loadMesh(bytesOf(`${r === refs[0] ? 'blocks_ref_image' : r === refs[1] ? 'blocks_ref_curved' : 'blocks_ref_rect'}.vtu`), { format: 'vtu', scalar: s }).scalars)));
    }
  });
});

/** The files a collection names (one level), read from the fixture folder. */
function relatedOf(name: string, o: LoadMeshOptions = {}): Map<string, Uint8Array> {
  return new Map(referencedFiles(bytesOf(name), name, o).map((r) => [r, bytesOf(r)]));
}

describe('.pvd', () => {
  it('lists the steps by time; the first is read by default, another on request; only its file is named', async () => {
    expect(referencedFiles(bytesOf('series.pvd'), 'series.pvd')).toEqual(['series/step_0.vtu']);
    expect(referencedFiles(bytesOf('series.pvd'), 'series.pvd', { timeStep: 2 })).toEqual(['series/step_2.vtu']);
    const m = await open('series.pvd');
    expect(m.report.format).toBe('pvd');
    expect(m.report.timeSteps).toEqual([
      { index: 0, time: 0, file: 'series/step_0.vtu' },
      { index: 1, time: 0.5, file: 'series/step_1.vtu' },
      { index: 2, time: 1.25, file: 'series/step_2.vtu' },
    ]);
    expect(m.report.timeStep).toBe(0);
    expectSameMesh(m, load('series/step_0.vtu'));
    const m2 = await open('series.pvd', { timeStep: 2 });
    expect(m2.report.timeStep).toBe(2);
    expectSameMesh(m2, load('series/step_2.vtu'));
    // loadMesh with only that step's file given.
    const m1 = loadMesh(bytesOf('series.pvd'), { fileName: 'series.pvd', timeStep: 1, related: relatedOf('series.pvd', { timeStep: 1 }) });
    expectSameMesh(m1, load('series/step_1.vtu'));
    await expect(open('series.pvd', { timeStep: 3 })).rejects.toThrow(/time step 3 does not exist: the file has 3 \(0\.\.2, times 0 to 1\.25\)/);
  });
});

describe('missing files', () => {
  it('loadMesh without the pieces: MISSING_FILE naming the first', () => {
    expectZError(() => load('wavelet.pvti'), 'MISSING_FILE', "wavelet.pvti: 'wavelet_0.vti', named by 'wavelet.pvti', was not found");
  });

  it('openMesh whose reader fails: MISSING_FILE naming the file and the one naming it', async () => {
    const failing = async (rel: string) => {
      if (rel === 'blocks/blocks_1.vts') throw new Error('ENOENT: no such file');
      return bytesOf(rel);
    };
    await expect(openMesh(bytesOf('blocks.vtm'), failing, { fileName: 'blocks.vtm' })).rejects.toThrow(
      "blocks.vtm: 'blocks/blocks_1.vts', named by 'blocks.vtm', cannot be read: ENOENT: no such file",
    );
  });
});

/** A one-tetrahedron ascii .vtu, its points shifted by `x`, with the point arrays given. */
function tetVtu(x: number, arrays: Record<string, number[]>): Uint8Array {
  const da = Object.entries(arrays)
    .map(([n, v]) => `<DataArray type="Float32" Name="${n}" format="ascii">${v.join(' ')}</DataArray>`)
    .join('');
  return enc(`<VTKFile type="UnstructuredGrid"><UnstructuredGrid><Piece NumberOfPoints="4" NumberOfCells="1">
<PointData>${da}</PointData>
<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">${x} 0 0 ${x + 1} 0 0 ${x} 1 0 ${x} 0 1</DataArray></Points>
<Cells><DataArray type="Int32" Name="connectivity" format="ascii">0 1 2 3</DataArray>
<DataArray type="Int32" Name="offsets" format="ascii">4</DataArray><DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>
</Piece></UnstructuredGrid></VTKFile>`);
}

describe('an array in only some parts (issue 17 item 5)', () => {
  const pvtu = enc(`<VTKFile type="PUnstructuredGrid"><PUnstructuredGrid GhostLevel="0">
<Piece Source="p/a.vtu"/><Piece Source="p/b.vtu"/><Piece Source="p/c.vtu"/></PUnstructuredGrid></VTKFile>`);
  const related = new Map([
    ['p/a.vtu', tetVtu(0, { T: [1, 2, 3, 4], U: [5, 6, 7, 8] })],
    ['p/b.vtu', tetVtu(2, { U: [1, 1, 1, 1] })],
    ['p/c.vtu', tetVtu(4, { U: [2, 2, 2, 2] })],
  ]);

  it('is not offered, and a warning names the parts that lack it', () => {
    const m = loadMesh(pvtu, { fileName: 'x.pvtu', related });
    expect(m.report.availableScalars).toEqual(['U']);
    expect(m.report.warnings).toEqual(["the point array 'T' is left out: it is missing from 2 of 3 parts ('p/b.vtu', 'p/c.vtu')"]);
    expect(Array.from(m.scalars)).toEqual([5, 6, 7, 8, 1, 1, 1, 1, 2, 2, 2, 2]);
  });

  it('asked for by name: INVALID_ARGUMENT naming the parts', () => {
    expectZError(() => loadMesh(pvtu, { fileName: 'x.pvtu', related, scalar: 'T' }), 'INVALID_ARGUMENT', "x.pvtu: scalar 'T': the point array 'T' is missing from 2 of 3 parts ('p/b.vtu', 'p/c.vtu')");
  });

  it('references resolve relative to the file that names them (a .vtm in a folder naming a .pvtu)', () => {
    const vtm = enc(`<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet>
<DataSet index="0" name="all" file="../x.pvtu"/></vtkMultiBlockDataSet></VTKFile>`);
    const rel = new Map([...related, ['x.pvtu', pvtu]]);
    const main = enc(`<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet><DataSet index="0" name="sub" file="d/sub.vtm"/></vtkMultiBlockDataSet></VTKFile>`);
    rel.set('d/sub.vtm', vtm);
    const m = loadMesh(main, { fileName: 'main.vtm', related: rel, scalar: 'U' });
    expect(m.report.cells).toBe(3);
    expect(m.report.blocks).toEqual(['sub']);
  });

  it('a file naming itself is an error, not endless recursion', () => {
    const self = enc(`<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet><DataSet index="0" file="loop.vtm"/></vtkMultiBlockDataSet></VTKFile>`);
    expectZError(() => loadMesh(self, { fileName: 'loop.vtm', related: new Map([['loop.vtm', self]]) }), 'PARSE_ERROR', "'loop.vtm' names itself");
  });
});

describe('a .vtm block zsweep does not read', () => {
  it('a PolyData (.vtp) surface block is left out with a warning; the volume blocks load', () => {
    const vtm = enc(`<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet>
<DataSet index="0" name="surface" file="s.vtp"/><DataSet index="1" name="volume" file="v.vtu"/></vtkMultiBlockDataSet></VTKFile>`);
    const vtp = enc('<VTKFile type="PolyData"><PolyData><Piece NumberOfPoints="0" NumberOfPolys="0"/></PolyData></VTKFile>');
    const m = loadMesh(vtm, { fileName: 'm.vtm', related: new Map([['s.vtp', vtp], ['v.vtu', tetVtu(0, { U: [1, 2, 3, 4] })]]) });
    expect(m.report.blocks).toEqual(['volume']);
    expect(m.report.cells).toBe(1);
    expect(m.report.warnings).toEqual([`block 'surface' (s.vtp) left out: VTU: VTKFile type "PolyData" is not supported; expected UnstructuredGrid`]);
  });
});

describe('merging more kinds of parts', () => {
  it('polyhedra of two pieces keep their faces, shifted to the merged point ids', () => {
    const pvtu = enc('<VTKFile type="PUnstructuredGrid"><PUnstructuredGrid><Piece Source="a.vtu"/><Piece Source="b.vtu"/></PUnstructuredGrid></VTKFile>');
    const poly = bytesOf('poly_vtk94.vtu');
    const m = loadMesh(pvtu, { fileName: 'two.pvtu', related: new Map([['a.vtu', poly], ['b.vtu', poly]]) });
    const one = load('poly_vtk94.vtu');
    expect(m.report.fileCellCounts).toEqual({ polyhedron: 4, tetra: 2 });
    expect(m.report.cells).toBe(2 * one.report.cells);
    expect(m.report.cellCounts).toEqual(Object.fromEntries(Object.entries(one.report.cellCounts).map(([k, v]) => [k, 2 * v])));
    expect(m.scalarRange).toEqual(one.scalarRange);
  });

  it('a .pvd step of several parts merges them', () => {
    const pvd = enc(`<VTKFile type="Collection"><Collection>
<DataSet timestep="1" part="0" file="a.vtu"/><DataSet timestep="1" part="1" file="b.vtu"/><DataSet timestep="2" part="0" file="c.vtu"/>
</Collection></VTKFile>`);
    const related = new Map([['a.vtu', tetVtu(0, { U: [1, 2, 3, 4] })], ['b.vtu', tetVtu(2, { U: [5, 6, 7, 8] })]]);
    expect(referencedFiles(pvd, 'x.pvd')).toEqual(['a.vtu', 'b.vtu']);
    const m = loadMesh(pvd, { fileName: 'x.pvd', related });
    expect(m.report.timeSteps).toEqual([{ index: 0, time: 1, file: 'a.vtu' }, { index: 1, time: 2, file: 'c.vtu' }]);
    expect(m.report.blocks).toEqual(['a.vtu', 'b.vtu']);
    expect(Array.from(m.scalars)).toEqual([1, 2, 3, 4, 5, 6, 7, 8]);
    expectZError(() => loadMesh(pvd, { fileName: 'x.pvd', related, timeStep: 1 }), 'MISSING_FILE', "'c.vtu', named by 'x.pvd', was not found");
  });
});

describe('amplification', () => {
  it('a .pvtu naming one file 20,000 times is refused, not parsed 20,000 times', () => {
    const pvtu = enc(`<VTKFile type="PUnstructuredGrid"><PUnstructuredGrid>${'<Piece Source="a.vtu"/>'.repeat(20000)}</PUnstructuredGrid></VTKFile>`);
    const t0 = performance.now();
    expectZError(() => loadMesh(pvtu, { fileName: 'amp.pvtu', related: new Map([['a.vtu', bytesOf('wavelet_tets.vtu')]]) }), 'INVALID_MESH', 'amp.pvtu: the file names 20000 pieces, more than zsweep merges (10000)');
    console.log(`[bench] 20,000 references to one file refused in ${(performance.now() - t0).toFixed(0)} ms`);
  });

  it('a file named by several blocks is parsed once and merged as often', () => {
    const vtm = enc(`<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet>${[0, 1, 2].map((i) => `<DataSet index="${i}" name="b${i}" file="a.vtu"/>`).join('')}</vtkMultiBlockDataSet></VTKFile>`);
    const m = loadMesh(vtm, { fileName: 'same.vtm', related: new Map([['a.vtu', tetVtu(0, { U: [1, 2, 3, 4] })]]) });
    expect(m.report.blocks).toEqual(['b0', 'b1', 'b2']);
    expect(Array.from(m.scalars)).toEqual([1, 2, 3, 4, 1, 2, 3, 4, 1, 2, 3, 4]);
  });
});
