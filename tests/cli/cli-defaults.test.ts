// `zsweep render` with no settings (the viewer's default transfer function and camera,
// --size 512 512) and `zsweep info`, run as a user runs them (node bin/zsweep.js, after
// `bash scripts/build.sh ts`), checked against the library itself (loadMesh, frameBounds,
// defaultTransferFunction from the sources).
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterEach, beforeEach, describe, expect, test } from 'vitest';
import { frameBounds } from '../../web/core/camera';
import { defaultTransferFunction } from '../../web/core/defaults';
import type { MeshData } from '../../web/core/types';
import { loadMesh } from '../../web/loaders';
import type { LoadMeshOptions } from '../../web/loaders';
import { sharedData } from '../wasm/scenes';
import { SPX, errorLines, litPixels, readPng, run as runIn } from './cli-helpers';
import type { Run } from './cli-helpers';

let dir: string;
beforeEach(() => {
  dir = mkdtempSync(join(tmpdir(), 'zsweep-cli-defaults-'));
});
afterEach(() => rmSync(dir, { recursive: true, force: true }));
const run = (args: string[]): Run => runIn(dir, args);

/** The JSON of stderr's "default --NAME: {...}" line. */
function printedDefault(stderr: string, name: 'tf' | 'camera'): unknown {
  const lines = stderr.split('\n').filter((l) => l.startsWith(`default --${name}: `));
  expect(lines).toHaveLength(1);
  return JSON.parse(lines[0].slice(`default --${name}: `.length));
}

/** A tetrahedron with a triangle next to it (the triangle is left out with a warning). */
const MIXED_VTK = `# vtk DataFile Version 3.0
tet and triangle
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 5 float
0 0 0  1 0 0  0 1 0  0 0 1  1 1 1
CELLS 2 9
4 0 1 2 3
3 1 2 4
CELL_TYPES 2
10
5
POINT_DATA 5
SCALARS t float 1
LOOKUP_TABLE default
0 1 2 3 4
`;

/** A tetrahedron and a flat one on its base (zero volume: the core's warning). */
const FLAT_VTK = `# vtk DataFile Version 3.0
a tet and a flat tet
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 5 float
0 0 0  1 0 0  0 1 0  0 0 1  1 1 0
CELLS 2 10
4 0 1 2 3
4 0 1 2 4
CELL_TYPES 2
10
10
POINT_DATA 5
SCALARS t float 1
LOOKUP_TABLE default
0 1 2 3 4
`;

/** One quadratic tetrahedron (VTK 24) with a vector array. */
const QUADRATIC_VTK = `# vtk DataFile Version 3.0
quadratic tetra
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 10 double
0 0 0  1 0 0  0 1 0  0 0 1
0.5 0 0  0.5 0.5 0  0 0.5 0  0 0 0.5  0.5 0 0.5  0 0.5 0.5
CELLS 1 11
10 0 1 2 3 4 5 6 7 8 9
CELL_TYPES 1
24
POINT_DATA 10
VECTORS U float
0 0 0  1 0 0  0 1 0  0 0 1  1 1 0  0 1 1  1 0 1  2 0 0  0 2 0  0 0 2
`;

describe('render with no --tf, --camera or --size', () => {
  test('uses the viewer defaults, prints each as one JSON line, and equals the render given them explicitly', () => {
    const res = run(['render', SPX, '--out', 'auto.png', '--size', '64', '48']);
    expect(errorLines(res.stderr).filter((l) => !l.startsWith('default --'))).toEqual([]);
    expect(res.status).toBe(0);
    const tf = printedDefault(res.stderr, 'tf');
    const camera = printedDefault(res.stderr, 'camera');
    // The very functions the viewer uses, on the mesh as loadMesh reads it.
    const mesh = loadMesh(readFileSync(SPX), { fileName: SPX });
    expect(tf).toEqual(defaultTransferFunction(mesh.scalarRange, mesh.bounds));
    expect(camera).toEqual(frameBounds(mesh.bounds, { aspect: 64 / 48 }));
    const auto = readPng(join(dir, 'auto.png'));
    expect(litPixels(auto)).toBeGreaterThan(200);

    writeFileSync(join(dir, 'tf.json'), JSON.stringify(tf));
    writeFileSync(join(dir, 'cam.json'), JSON.stringify(camera));
    const explicit = run([
      'render',
      SPX,
      '--out',
      'explicit.png',
      '--size',
      '64',
      '48',
      '--tf',
      'tf.json',
      '--camera',
      'cam.json',
    ]);
    expect(explicit.status).toBe(0);
    expect(explicit.stderr).not.toMatch(/^default --/m);
    expect(readPng(join(dir, 'explicit.png')).data).toEqual(auto.data);
  });

  test('a file without data arrays (constant 0) shows its shape', () => {
    const res = run(['render', sharedData('formats/Cells__Hexahedron.vtu'), '--out', 'h.png', '--size', '32', '32']);
    expect(res.status).toBe(0);
    expect(res.stderr).toMatch(/^warning: the file has no data array/m);
    expect(litPixels(readPng(join(dir, 'h.png')))).toBeGreaterThan(100);
  });

  test('--size defaults to 512 512; the default camera frames the image aspect', () => {
    const res = run(['render', SPX, '--out', 'big.png', '--stats', 'stats.json']);
    expect(res.status).toBe(0);
    const png = readPng(join(dir, 'big.png'));
    expect([png.width, png.height]).toEqual([512, 512]);
    const stats = JSON.parse(readFileSync(join(dir, 'stats.json'), 'utf8'));
    expect(stats.camera).toEqual(printedDefault(res.stderr, 'camera'));
    expect(stats.transferFunction).toEqual(printedDefault(res.stderr, 'tf'));
    const mesh = loadMesh(readFileSync(SPX), { fileName: SPX });
    expect(stats.camera).toEqual(frameBounds(mesh.bounds, { aspect: 1 }));
  });

  test("a mesh with coordinates near the core's limit (5e99): the default camera is one the core takes", () => {
    // Two tetrahedra sharing a face, spanning 0..5e99 (the core accepts up to +-1e100).
    const s = 5e99;
    writeFileSync(
      join(dir, 'huge.off'),
      `5\n2\n0 0 0 0\n${s} 0 0 0.5\n0 ${s} 0 1\n0 0 ${s} 0.5\n${s} ${s} ${s} 1\n0 1 2 3\n1 2 3 4\n`,
    );
    const res = run(['render', 'huge.off', '--out', 'huge.png', '--size', '48', '48']);
    expect(errorLines(res.stderr).filter((l) => !l.startsWith('default --'))).toEqual([]);
    expect(res.status).toBe(0);
    const camera = printedDefault(res.stderr, 'camera') as { eye: number[]; projection: string };
    for (const x of camera.eye) expect(Math.abs(x)).toBeLessThanOrEqual(1e100);
    expect(litPixels(readPng(join(dir, 'huge.png')))).toBeGreaterThan(100);
  });
});

/** What `info` must report for a file: loadMesh's report, or loadMesh's error with exit 2. */
function expectInfoMatchesLoadMesh(file: string, extra: string[] = [], opts: LoadMeshOptions = {}): MeshData | undefined {
  const res = run(['info', file, '--json', ...extra]);
  let mesh: MeshData | undefined;
  let error: Error | undefined;
  try {
    mesh = loadMesh(readFileSync(file), { fileName: file, arrayRanges: true, ...opts });
  } catch (e) {
    error = e as Error;
  }
  if (error) {
    expect(res.status).toBe(2);
    expect(res.stderr.trim()).toBe(`zsweep: ${error.message}`);
    expect(res.stdout).toBe('');
    return undefined;
  }
  expect(res.status).toBe(0);
  const json = JSON.parse(res.stdout);
  // JSON's view of the report (a range of an empty array is ±Infinity, null in JSON).
  expect(json).toEqual(
    JSON.parse(JSON.stringify({ file, report: mesh!.report, bounds: mesh!.bounds, scalarRange: mesh!.scalarRange })),
  );
  expect(errorLines(res.stderr)).toEqual([]);
  expect(res.stderr.split('\n').filter((l) => l.startsWith('warning: '))).toEqual(
    mesh!.report.warnings.map((w) => `warning: ${w}`),
  );
  return mesh;
}

describe('info', () => {
  const real: [string, string][] = [
    ['TOFF', SPX],
    ['legacy VTK, binary, several arrays', sharedData('notch_stress/notch_stress.vtk')],
    ['legacy VTK, a mesh ParaView calls quadratic', sharedData('formats/Quadratic__CylinderLinear.vtk')],
    ['VTU without data arrays', sharedData('formats/Cells__Hexahedron.vtu')],
    ['VTS', sharedData('formats/multicomb_0.vts')],
    ['VTU pentagonal prism', sharedData('formats/Cells__PentagonalPrism.vtu')],
    ['lines only (refused)', sharedData('formats/Cells__Line.vtk')],
  ];
  test.each(real)("%s: --json is loadMesh's report", (_name, file) => {
    expectInfoMatchesLoadMesh(file);
  });

  test('text: format, cell counts of the file and rendered, arrays with ranges, bounds', () => {
    const notch = sharedData('notch_stress/notch_stress.vtk');
    const res = run(['info', notch]);
    expect(res.status).toBe(0);
    const mesh = loadMesh(readFileSync(notch), { fileName: notch, arrayRanges: true });
    const r = mesh.report;
    const lines = res.stdout.split('\n');
    expect(lines).toContain(`format: ${r.format}`);
    expect(lines).toContain(`cells in the file: ${r.fileCells} (hexahedron 2188, wedge 4)`);
    expect(lines).toContain(`cells rendered: ${r.cells} (wedge 4, hexahedron 2188)`);
    const b = mesh.bounds;
    expect(lines).toContain(`bounds: x ${b[0]} .. ${b[1]}, y ${b[2]} .. ${b[3]}, z ${b[4]} .. ${b[5]}`);
    expect(r.arrays!.length).toBeGreaterThan(1);
    for (const a of r.arrays!) {
      expect(res.stdout).toContain(`  ${a.association} ${a.name}: `);
      expect(res.stdout).toContain(`range ${a.range![0]} .. ${a.range![1]}`);
    }
  });

  test('--corners-only and --scalar reach the loader; the default subdivides', () => {
    writeFileSync(join(dir, 'quad.vtk'), QUADRATIC_VTK);
    const file = join(dir, 'quad.vtk');
    const corners = expectInfoMatchesLoadMesh(file, ['--corners-only', '--scalar', 'U (X)'], {
      higherOrder: 'corners',
      scalar: 'U (X)',
    });
    expect(corners!.report.cells).toBe(1);
    expect(corners!.report.cellCounts.tetra).toBe(1);
    expect(corners!.report.scalarName).toBe('U (X)');
    expect(corners!.scalarRange).toEqual([0, 1]);
    const sub = expectInfoMatchesLoadMesh(file, [], { higherOrder: 'subdivide' });
    if (sub) expect(sub.report.cells).toBe(8); // the quadratic tetra's 8 tetrahedra
  });

  test("--time-step on a file without time steps is the loader's answer", () => {
    expectInfoMatchesLoadMesh(SPX, ['--time-step', '3'], { timeStep: 3 });
  });
});

describe('warnings on stderr', () => {
  test('a triangle next to a tetrahedron: render and info say so in one "warning:" line', () => {
    writeFileSync(join(dir, 'mixed.vtk'), MIXED_VTK);
    const mesh = loadMesh(readFileSync(join(dir, 'mixed.vtk')), { fileName: 'mixed.vtk' });
    expect(mesh.report.warnings.length).toBeGreaterThan(0);
    const expected = mesh.report.warnings.map((w) => `warning: ${w}`);
    expect(expected.join('\n')).toMatch(/1 .*triangle/);

    const render = run(['render', 'mixed.vtk', '--out', 'm.png', '--size', '16', '16']);
    expect(render.status).toBe(0);
    expect(render.stderr.split('\n').filter((l) => l.startsWith('warning: '))).toEqual(expected);
    const info = run(['info', 'mixed.vtk']);
    expect(info.status).toBe(0);
    expect(info.stderr.split('\n').filter((l) => l.startsWith('warning: '))).toEqual(expected);
    for (const w of mesh.report.warnings) expect(info.stdout).toContain(`  ${w}`);
  });

  test('the core\'s report: a zero-volume cell is a "warning:" line of render', () => {
    writeFileSync(join(dir, 'flat.vtk'), FLAT_VTK);
    const res = run(['render', 'flat.vtk', '--out', 'f.png', '--size', '16', '16', '--stats', 'stats.json']);
    expect(res.status).toBe(0);
    const stats = JSON.parse(readFileSync(join(dir, 'stats.json'), 'utf8'));
    expect(stats.coreLoadReport.zeroVolumeCells).toBe(1);
    expect(res.stderr).toMatch(/^warning: 1 of 2 cells have zero volume and add nothing to the image$/m);
    expect(errorLines(res.stderr).filter((l) => !l.startsWith('default --'))).toEqual([]);
  });
});
