/**
 * Collections on VTK-written files (tests/loaders/gen/xml_vtk.py): parallel pieces merge into
 * the whole dataset, .vtm blocks (nested) merge with their names, .pvd steps, the files each
 * names, missing files, arrays missing from some parts (issue 17 item 5), cycles.
 */
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { describe, expect, it } from 'vitest';
import type { MeshData } from '../../web/core/types';
import { loadMesh, MESH_FILE_ACCEPT, openMesh, referencedFiles } from '../../web/loaders/index';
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
    expect(referencedFiles(bytesOf('blocks.vtm'), 'blocks.vtm')).toEqual([
      'blocks/blocks_0.vti',
      'blocks/blocks_1.vts',
      'blocks/blocks_2.vtr',
    ]);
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
      expect(Array.from(got.scalars), s).toEqual(
        refs.flatMap((r) =>
          Array.from(
            loadMesh(
              bytesOf(`${r === refs[0] ? 'blocks_ref_image' : r === refs[1] ? 'blocks_ref_curved' : 'blocks_ref_rect'}.vtu`),
              { format: 'vtu', scalar: s },
            ).scalars,
          ),
        ),
      );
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
    const m1 = loadMesh(bytesOf('series.pvd'), {
      fileName: 'series.pvd',
      timeStep: 1,
      related: relatedOf('series.pvd', { timeStep: 1 }),
    });
    expectSameMesh(m1, load('series/step_1.vtu'));
    await expect(open('series.pvd', { timeStep: 3 })).rejects.toThrow(
      /time step 3 does not exist: the file has 3 \(0\.\.2, times 0 to 1\.25\)/,
    );
  });
});

describe('missing files', () => {
  it('loadMesh without the pieces: MISSING_FILE naming the first', () => {
    expectZError(
      () => load('wavelet.pvti'),
      'MISSING_FILE',
      "wavelet.pvti: 'wavelet_0.vti', named by 'wavelet.pvti', was not found",
    );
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
    expect(m.report.warnings).toEqual([
      "the point array 'T' is left out: it is missing from 2 of 3 parts ('p/b.vtu', 'p/c.vtu')",
    ]);
    expect(Array.from(m.scalars)).toEqual([5, 6, 7, 8, 1, 1, 1, 1, 2, 2, 2, 2]);
  });

  it('asked for by name: INVALID_ARGUMENT naming the parts', () => {
    expectZError(
      () => loadMesh(pvtu, { fileName: 'x.pvtu', related, scalar: 'T' }),
      'INVALID_ARGUMENT',
      "x.pvtu: scalar 'T': the point array 'T' is missing from 2 of 3 parts ('p/b.vtu', 'p/c.vtu')",
    );
  });

  it('references resolve relative to the file that names them (a .vtm in a folder naming a .pvtu)', () => {
    const vtm = enc(`<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet>
<DataSet index="0" name="all" file="../x.pvtu"/></vtkMultiBlockDataSet></VTKFile>`);
    const rel = new Map([...related, ['x.pvtu', pvtu]]);
    const main = enc(
      `<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet><DataSet index="0" name="sub" file="d/sub.vtm"/></vtkMultiBlockDataSet></VTKFile>`,
    );
    rel.set('d/sub.vtm', vtm);
    const m = loadMesh(main, { fileName: 'main.vtm', related: rel, scalar: 'U' });
    expect(m.report.cells).toBe(3);
    expect(m.report.blocks).toEqual(['sub']);
  });

  it('a file naming itself is an error, not endless recursion', () => {
    const self = enc(
      `<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet><DataSet index="0" file="loop.vtm"/></vtkMultiBlockDataSet></VTKFile>`,
    );
    expectZError(
      () => loadMesh(self, { fileName: 'loop.vtm', related: new Map([['loop.vtm', self]]) }),
      'PARSE_ERROR',
      "'loop.vtm' names itself",
    );
  });
});

describe('a .vtm block zsweep does not read', () => {
  it('a PolyData (.vtp) surface block is left out with a warning; the volume blocks load', () => {
    const vtm = enc(`<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet>
<DataSet index="0" name="surface" file="s.vtp"/><DataSet index="1" name="volume" file="v.vtu"/></vtkMultiBlockDataSet></VTKFile>`);
    const vtp = enc('<VTKFile type="PolyData"><PolyData><Piece NumberOfPoints="0" NumberOfPolys="0"/></PolyData></VTKFile>');
    const m = loadMesh(vtm, {
      fileName: 'm.vtm',
      related: new Map([
        ['s.vtp', vtp],
        ['v.vtu', tetVtu(0, { U: [1, 2, 3, 4] })],
      ]),
    });
    expect(m.report.blocks).toEqual(['volume']);
    expect(m.report.cells).toBe(1);
    expect(m.report.warnings).toEqual([
      `block 'surface' (s.vtp) left out: PolyData (surfaces) files are not read: zsweep renders volumes (zsweep reads: ${MESH_FILE_ACCEPT.split(',').join(' ')})`,
    ]);
  });
});

describe('merging more kinds of parts', () => {
  it('polyhedra of two pieces keep their faces, shifted to the merged point ids', () => {
    const pvtu = enc(
      '<VTKFile type="PUnstructuredGrid"><PUnstructuredGrid><Piece Source="a.vtu"/><Piece Source="b.vtu"/></PUnstructuredGrid></VTKFile>',
    );
    const poly = bytesOf('poly_vtk94.vtu');
    const m = loadMesh(pvtu, {
      fileName: 'two.pvtu',
      related: new Map([
        ['a.vtu', poly],
        ['b.vtu', poly],
      ]),
    });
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
    const related = new Map([
      ['a.vtu', tetVtu(0, { U: [1, 2, 3, 4] })],
      ['b.vtu', tetVtu(2, { U: [5, 6, 7, 8] })],
    ]);
    expect(referencedFiles(pvd, 'x.pvd')).toEqual(['a.vtu', 'b.vtu']);
    const m = loadMesh(pvd, { fileName: 'x.pvd', related });
    expect(m.report.timeSteps).toEqual([
      { index: 0, time: 1, file: 'a.vtu' },
      { index: 1, time: 2, file: 'c.vtu' },
    ]);
    expect(m.report.blocks).toEqual(['a.vtu', 'b.vtu']);
    expect(Array.from(m.scalars)).toEqual([1, 2, 3, 4, 5, 6, 7, 8]);
    expectZError(
      () => loadMesh(pvd, { fileName: 'x.pvd', related, timeStep: 1 }),
      'MISSING_FILE',
      "'c.vtu', named by 'x.pvd', was not found",
    );
  });
});

/** A related map counting how often each file is asked for (once per parse: openNamed caches). */
class CountingMap extends Map<string, Uint8Array> {
  readonly asked = new Map<string, number>();
  override get(key: string): Uint8Array | undefined {
    this.asked.set(key, (this.asked.get(key) ?? 0) + 1);
    return super.get(key);
  }
}

const vtmOf = (files: string[]) =>
  enc(
    `<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet>${files.map((f, i) => `<DataSet index="${i}" name="b${i}" file="${f}"/>`).join('')}</vtkMultiBlockDataSet></VTKFile>`,
  );

/** root.vtm names the 8 files of level 1, each of which names all 8 of the next, down to 8 .vtu at `depth`. */
function nestedVtm(depth: number): CountingMap {
  const related = new CountingMap();
  const level = (d: number) => [0, 1, 2, 3, 4, 5, 6, 7].map((k) => (d === depth ? `l${d}_${k}.vtu` : `l${d}_${k}.vtm`));
  related.set('root.vtm', vtmOf(level(1)));
  for (let d = 1; d <= depth; d++) {
    level(d).forEach((f, k) => related.set(f, d === depth ? tetVtu(k, { U: [1, 2, 3, 4] }) : vtmOf(level(d + 1))));
  }
  return related;
}

describe('amplification', () => {
  it('a .pvtu naming one file 20,000 times is refused, the file parsed once', () => {
    const pvtu = enc(
      `<VTKFile type="PUnstructuredGrid"><PUnstructuredGrid>${'<Piece Source="a.vtu"/>'.repeat(20000)}</PUnstructuredGrid></VTKFile>`,
    );
    const related = new CountingMap([['a.vtu', bytesOf('wavelet_tets.vtu')]]);
    const t0 = performance.now();
    expectZError(
      () => loadMesh(pvtu, { fileName: 'amp.pvtu', related }),
      'INVALID_MESH',
      'amp.pvtu: the file names 20000 pieces, more than zsweep merges (10000)',
    );
    console.log(`[bench] 20,000 references to one file refused in ${(performance.now() - t0).toFixed(0)} ms`);
    expect(related.asked.get('a.vtu')).toBe(1);
  });

  it('a file named by several blocks is parsed once and merged as often', () => {
    const related = new CountingMap([['a.vtu', tetVtu(0, { U: [1, 2, 3, 4] })]]);
    const m = loadMesh(vtmOf(['a.vtu', 'a.vtu', 'a.vtu']), { fileName: 'same.vtm', related });
    expect(m.report.blocks).toEqual(['b0', 'b1', 'b2']);
    expect(Array.from(m.scalars)).toEqual([1, 2, 3, 4, 1, 2, 3, 4, 1, 2, 3, 4]);
    expect(related.asked.get('a.vtu')).toBe(1);
  });

  it('nested collections naming the same files parse each file once in the whole load (was 8^(depth-1) times)', () => {
    const related = nestedVtm(4); // 8^4 = 4096 tetras, 33 files
    const m = loadMesh(related.get('root.vtm')!, { fileName: 'root.vtm', related });
    expect(m.report.cells).toBe(4096);
    expect(related.asked.size).toBe(33);
    for (const [f, n] of related.asked) expect(n, f).toBe(1);
  });

  it('nested collections expanding past 10,000 parts are refused before merging (8^7: was 21 s, 870 MB)', () => {
    const related = nestedVtm(7);
    const t0 = performance.now();
    expectZError(
      () => loadMesh(related.get('root.vtm')!, { fileName: 'root.vtm', related }),
      'INVALID_MESH',
      /expands to 32768 parts \(its 8 blocks through the files they name, a file named several times counting each time\), more than zsweep merges \(10000\)$/,
    );
    console.log(`[bench] 8^7 nested blocks refused in ${(performance.now() - t0).toFixed(0)} ms`);
    for (const [f, n] of related.asked) expect(n, f).toBe(1);
  });

  it('a file whose parts are collections counts their parts: 2 pieces of 6,000 each are refused', () => {
    const inner = enc(
      `<VTKFile type="PUnstructuredGrid"><PUnstructuredGrid>${'<Piece Source="a.vtu"/>'.repeat(6000)}</PUnstructuredGrid></VTKFile>`,
    );
    const related = new Map([
      ['in.pvtu', inner],
      ['a.vtu', tetVtu(0, {})],
    ]);
    expectZError(
      () => loadMesh(vtmOf(['in.pvtu', 'in.pvtu']), { fileName: 'two.vtm', related }),
      'INVALID_MESH',
      'two.vtm: the file expands to 12000 parts (its 2 blocks',
    );
  });
});

describe('deep and wide collections (fix round)', () => {
  it('6,000 nested <Block>s are a PARSE_ERROR naming the depth limit, not a stack overflow', () => {
    const vtm = enc(
      `<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet>${'<Block>'.repeat(6000)}<DataSet index="0" file="a.vtu"/>${'</Block>'.repeat(6000)}</vtkMultiBlockDataSet></VTKFile>`,
    );
    expectZError(
      () => loadMesh(vtm, { fileName: 'deep.vtm', related: new Map([['a.vtu', tetVtu(0, {})]]) }),
      'PARSE_ERROR',
      /^deep\.vtm: VTM line 1: elements nest more than 256 deep \(<Block>\)$/,
    );
  });

  it('blocks nested 250 deep still load, with their path', () => {
    const vtm = enc(
      `<VTKFile type="vtkMultiBlockDataSet"><vtkMultiBlockDataSet>${'<Block name="n">'.repeat(250)}<DataSet index="0" name="d" file="a.vtu"/>${'</Block>'.repeat(250)}</vtkMultiBlockDataSet></VTKFile>`,
    );
    const m = loadMesh(vtm, { fileName: 'deep.vtm', related: new Map([['a.vtu', tetVtu(0, {})]]) });
    expect(m.report.blocks).toEqual([`${'n/'.repeat(250)}d`]);
  });

  it('8,000 pieces each with its own array: 12 warnings, linear (was 4.0 s, 371 MB, 8,001 warnings)', () => {
    const n = 8000;
    const related = new Map<string, Uint8Array>();
    for (let i = 0; i < n; i++) related.set(`p${i}.vtu`, tetVtu(i, { [`A${i}`]: [1, 2, 3, 4] }));
    const pvtu = enc(
      `<VTKFile type="PUnstructuredGrid"><PUnstructuredGrid>${[...related.keys()].map((f) => `<Piece Source="${f}"/>`).join('')}</PUnstructuredGrid></VTKFile>`,
    );
    const t0 = performance.now();
    const m = loadMesh(pvtu, { fileName: 'wide.pvtu', related });
    console.log(`[bench] 8,000 pieces with 8,000 array names merged in ${(performance.now() - t0).toFixed(0)} ms`);
    expect(m.report.cells).toBe(n);
    const w = m.report.warnings;
    expect(w).toHaveLength(12);
    expect(w[0]).toBe(
      "the point array 'A0' is left out: it is missing from 7999 of 8000 parts ('p1.vtu', 'p2.vtu', 'p3.vtu', 'p4.vtu', 'p5.vtu', 'p6.vtu', 'p7.vtu', 'p8.vtu', 'p9.vtu', 'p10.vtu' and 7989 more)",
    );
    expect(w[9]).toMatch(
      /^the point array 'A9' is left out: it is missing from 7999 of 8000 parts \('p0\.vtu', 'p1\.vtu', .*'p8\.vtu', 'p10\.vtu' and 7989 more\)$/,
    );
    expect(w[10]).toBe(
      '7990 more arrays are left out: each is missing from some of the 8000 parts or has different component counts',
    );
    expect(w[11]).toBe(
      'no array is present in every piece (8000 pieces): the mesh renders with the constant scalar 0, so the transfer function shows its shape',
    );
  });

  it('an array asked for is named in the error even past the first 10 left out', () => {
    const related = new Map<string, Uint8Array>();
    for (let i = 0; i < 20; i++) related.set(`p${i}.vtu`, tetVtu(i, { [`A${i}`]: [1, 2, 3, 4] }));
    const pvtu = enc(
      `<VTKFile type="PUnstructuredGrid"><PUnstructuredGrid>${[...related.keys()].map((f) => `<Piece Source="${f}"/>`).join('')}</PUnstructuredGrid></VTKFile>`,
    );
    expectZError(
      () => loadMesh(pvtu, { fileName: 'w.pvtu', related, scalar: 'A15' }),
      'INVALID_ARGUMENT',
      "scalar 'A15': the point array 'A15' is missing from 19 of 20 parts",
    );
  });

  it('blocks with different arrays end with a warning that none is in every block, not "the file has no data array"', () => {
    const related = new Map([
      ['a.vtu', tetVtu(0, { A: [1, 2, 3, 4] })],
      ['b.vtu', tetVtu(2, { B: [1, 2, 3, 4] })],
    ]);
    const m = loadMesh(vtmOf(['a.vtu', 'b.vtu']), { fileName: 'ab.vtm', related });
    expect(m.report.warnings).toEqual([
      "the point array 'A' is left out: it is missing from 1 of 2 parts ('b1')",
      "the point array 'B' is left out: it is missing from 1 of 2 parts ('b0')",
      'no array is present in every block (2 blocks): the mesh renders with the constant scalar 0, so the transfer function shows its shape',
    ]);
    expect(Array.from(m.scalars)).toEqual(new Array(8).fill(0));
  });

  it('blocks without any array keep the generic warning (and the same block twice is a mesh that cancels)', () => {
    const m = loadMesh(vtmOf(['a.vtu', 'a.vtu']), { fileName: 'none.vtm', related: new Map([['a.vtu', tetVtu(0, {})]]) });
    expect(m.report.warnings).toEqual([
      expect.stringMatching(/^1 of 2 cells coincide with another cell through points of their own/),
      'the file has no data array: the mesh renders with the constant scalar 0, so the transfer function shows its shape',
    ]);
  });
});

describe('errors inside a named file name it and the file naming it (fix round)', () => {
  const pieces = ['wavelet_0.vtu', 'wavelet_1.vtu', 'wavelet_2.vtu'];
  const truncated = () => {
    const related = new Map(pieces.map((f) => [f, bytesOf(f)]));
    const b = related.get('wavelet_1.vtu')!;
    related.set('wavelet_1.vtu', b.subarray(0, Math.floor(b.length / 2)));
    return related;
  };

  it('a truncated piece', () => {
    const e = expectZError(
      () => loadMesh(bytesOf('wavelet.pvtu'), { fileName: 'wavelet.pvtu', related: truncated() }),
      'PARSE_ERROR',
      /^wavelet\.pvtu: 'wavelet_1\.vtu' \(named by 'wavelet\.pvtu'\): VTU line \d+: /,
    );
    expect(e.message.match(/named by/g)).toHaveLength(1);
  });

  it('once, through nested collections, by the innermost file', () => {
    const related = truncated();
    related.set('sub/w.pvtu', bytesOf('wavelet.pvtu'));
    for (const f of pieces) related.set(`sub/${f}`, related.get(f)!);
    const e = expectZError(
      () => loadMesh(vtmOf(['sub/w.pvtu']), { fileName: 'top.vtm', related }),
      'PARSE_ERROR',
      /^top\.vtm: 'sub\/wavelet_1\.vtu' \(named by 'sub\/w\.pvtu'\): VTU line \d+: /,
    );
    expect(e.message.match(/named by/g)).toHaveLength(1);
  });

  it('keeps the code: a piece of a kind not read is UNSUPPORTED_FORMAT', () => {
    const pvtu = enc(
      '<VTKFile type="PUnstructuredGrid"><PUnstructuredGrid><Piece Source="s.vtu"/></PUnstructuredGrid></VTKFile>',
    );
    const surface = enc('<VTKFile type="PolyData"><PolyData><Piece NumberOfPoints="0" NumberOfPolys="0"/></PolyData></VTKFile>');
    expectZError(
      () => loadMesh(pvtu, { fileName: 'p.pvtu', related: new Map([['s.vtu', surface]]) }),
      'UNSUPPORTED_FORMAT',
      /^p\.pvtu: 's\.vtu' \(named by 'p\.pvtu'\): VTU: VTKFile type "PolyData"/,
    );
  });
});
