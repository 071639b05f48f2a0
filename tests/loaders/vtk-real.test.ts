/** Every legacy VTK file of the project's data loads with exactly the README's figures. */
import { describe, expect, it } from 'vitest';
import { loadMesh, parseLegacyVtk } from '../../web/loaders/index';
import type { MeshData } from '../../web/core/types';
import { expectReadme, expectSameArray, minMax, readPublic, readShared } from './helpers';

interface Expect {
  file: string;
  points: number;
  cells: { tetra?: number; hexahedron?: number; wedge?: number; pyramid?: number };
  /** The default (recommended) scalar first; each [name, min, max] as README prints them. */
  scalars: [string, string, string][];
  /** [xmin, xmax, ymin, ymax, zmin, zmax] as README prints them. */
  bounds?: string[];
  cellScalars?: [string, string, string][];
  /** Further one-component arrays the README names without a range. */
  otherNames?: string[];
}

const FILES: Expect[] = [
  {
    file: 'bluntfin/bluntfin_hex.vtk',
    points: 40960,
    cells: { hexahedron: 37479 },
    scalars: [
      ['Density', '0.1926', '4.9775'],
      ['StagnationEnergy', '0.76896', '25.161'],
      ['VelocityMagnitude', '0', '3.12293'],
    ],
    bounds: ['-7.8157', '14.3622', '0', '8.3276', '0', '5.7243'],
  },
  {
    file: 'bluntfin/bluntfin_tet.vtk',
    points: 40960,
    cells: { tetra: 187395 },
    scalars: [
      ['Density', '0.1926', '4.9775'],
      ['StagnationEnergy', '0.76896', '25.161'],
      ['VelocityMagnitude', '0', '3.12293'],
    ],
    bounds: ['-7.8157', '14.3622', '0', '8.3276', '0', '5.7243'],
  },
  {
    file: 'lox_post/post_hex.vtk',
    points: 109744,
    cells: { hexahedron: 102675 },
    scalars: [
      ['StagnationEnergy', '-0.54151', '4.39584'],
      ['Density', '1.0', '1.0'],
      ['VelocityMagnitude', '0', '1.39144'],
    ],
    bounds: ['-14.987', '15', '-14.997', '14.997', '0', '4.8205'],
  },
  {
    file: 'lox_post/post_tet.vtk',
    points: 109744,
    cells: { tetra: 513375 },
    scalars: [
      ['StagnationEnergy', '-0.54151', '4.39584'],
      ['Density', '1.0', '1.0'],
      ['VelocityMagnitude', '0', '1.39144'],
    ],
    bounds: ['-14.987', '15', '-14.997', '14.997', '0', '4.8205'],
  },
  {
    file: 'lox_post_small/post_small_tet.vtk',
    points: 2288,
    cells: { tetra: 8750 },
    scalars: [['Pressure', '0.355368', '1.64124']],
  },
  {
    // VTK 3.0, the scalar stored as a FIELD array, and a dataset-level FIELD before POINTS.
    file: 'lox_post_small/original/post.vtk',
    points: 2288,
    cells: { tetra: 8750 },
    scalars: [['Pressure', '0.355368', '1.64124']],
  },
  {
    file: 'slac_pillbox/slac_pillbox.vtk',
    points: 8645,
    cells: { tetra: 31135 },
    scalars: [
      ['EMagnitude', '1.5e-11', '232.82'],
      ['BMagnitude', '2.1e-20', '4.905e-7'],
      ['htmag', '0', '0.3478'],
    ],
    cellScalars: [['Material', '1', '1']],
    bounds: ['-0.0087', '0.0087', '0', '0.1', '-0.675', '0.675'],
  },
  {
    file: 'notch_stress/notch_stress.vtk',
    points: 3537,
    cells: { hexahedron: 2188, wedge: 4 },
    scalars: [
      ['StressNorm', '3206.61', '8.1098e6'],
      ['StressXX', '-145362', '8.10777e6'],
    ],
    otherNames: ['StressComp1', 'StressComp2', 'StressComp3', 'StressComp4', 'StressComp5'],
    bounds: ['0', '0.4', '0', '0.1', '0', '0.01'],
  },
  {
    // VTK 5.1: OFFSETS/CONNECTIVITY int64, double points; names %20-encoded; the first
    // point scalar is "Nodal Stress-0" (= StressXX); the 6-component FIELD array is skipped.
    file: 'notch_stress/original/notch_stress_fixed.vtk',
    points: 3537,
    cells: { hexahedron: 2188, wedge: 4 },
    scalars: [
      ['Nodal Stress-0', '-145362', '8.10777e6'],
      ['Nodal Stress-normed', '3206.61', '8.1098e6'],
    ],
    bounds: ['0', '0.4', '0', '0.1', '0', '0.01'],
  },
  {
    file: 'disk_out_ref/disk_out_ref.vtk',
    points: 8499,
    cells: { hexahedron: 7472 },
    scalars: [
      ['Temp', '293.15', '913.15'],
      ['Pres', '0.0067855', '0.028819'],
      ['AsH3', '0.080477', '0.18484'],
      ['GaMe3', '2.228e-4', '7.214e-3'],
      ['CH4', '0', '1.170e-3'],
      ['H2', '0.80761', '0.91769'],
      ['Speed', '0', '22.4188'],
    ],
    bounds: ['-5.75', '5.75', '-5.75', '5.75', '-10', '10.16'],
  },
];

function checkCounts(m: MeshData, e: Expect): void {
  expect(m.report.points).toBe(e.points);
  expect(m.points.length).toBe(3 * e.points);
  expect(m.scalars.length).toBe(e.points);
  const want = { tetra: 0, pyramid: 0, wedge: 0, hexahedron: 0, ...e.cells };
  expect(m.report.cellCounts).toEqual(want);
  const ncells = want.tetra + want.pyramid + want.wedge + want.hexahedron;
  expect(m.report.cells).toBe(ncells);
  expect(m.cellTypes.length).toBe(ncells);
  expect(m.connectivity.length).toBe(4 * want.tetra + 5 * want.pyramid + 6 * want.wedge + 8 * want.hexahedron);
  const [lo, hi] = minMax(m.connectivity);
  expect(lo).toBeGreaterThanOrEqual(0);
  expect(hi).toBeLessThan(e.points);
}

describe.each(FILES)('legacy VTK $file', (e) => {
  const bytes = readShared(e.file);
  const m = loadMesh(bytes, { fileName: e.file });

  it('has the README counts', () => {
    expect(m.report.format).toBe('vtk-binary');
    checkCounts(m, e);
  });

  it('defaults to the recommended scalar, with the README range', () => {
    const [name, lo, hi] = e.scalars[0];
    expect(m.report.scalarName).toBe(name);
    expectReadme(m.scalarRange[0], lo);
    expectReadme(m.scalarRange[1], hi);
    expect(minMax(m.scalars)).toEqual(m.scalarRange);
    expect(m.report.conversions).toEqual([]);
    expect(m.report.warnings).toEqual([]);
  });

  it('lists every one-component array and loads each with its README range', () => {
    const names = [...e.scalars.map((s) => s[0]), ...(e.otherNames ?? []), ...(e.cellScalars ?? []).map((s) => s[0])];
    // One-component arrays only; vectors and tensors are offered too (tests/loaders/vtk-structured.test.ts).
    expect(m.report.arrays!.filter((a) => a.components === 1).map((a) => a.name)).toEqual(names);
    for (const [name, lo, hi] of e.scalars.slice(1)) {
      const other = loadMesh(bytes, { format: 'vtk', scalar: name });
      expect(other.report.scalarName).toBe(name);
      expectReadme(other.scalarRange[0], lo);
      expectReadme(other.scalarRange[1], hi);
      expect(Array.from(other.connectivity.subarray(0, 64))).toEqual(Array.from(m.connectivity.subarray(0, 64)));
    }
    for (const [name, lo, hi] of e.cellScalars ?? []) {
      const other = loadMesh(bytes, { format: 'vtk', scalar: name });
      expect(other.report.conversions.join()).toContain(`cell scalar '${name}' averaged to points`);
      expectReadme(other.scalarRange[0], lo);
      expectReadme(other.scalarRange[1], hi);
    }
  });

  if (e.bounds) {
    it('has the README bounds', () => {
      e.bounds!.forEach((b, i) => expectReadme(m.bounds[i], b));
    });
  }
});

describe('legacy VTK: files that state things the table cannot', () => {
  it('lox_post_small: the FIELD original and the SCALARS re-encoding hold identical arrays', () => {
    const a = loadMesh(readShared('lox_post_small/original/post.vtk'));
    const b = loadMesh(readShared('lox_post_small/post_small_tet.vtk'));
    expectSameArray(a.points, b.points, 'points');
    expectSameArray(a.connectivity, b.connectivity, 'connectivity');
    expectSameArray(a.cellTypes, b.cellTypes, 'cellTypes');
    expectSameArray(a.scalars, b.scalars, 'scalars');
    // README: |x|, |y| <= 2.86 and z 0 .. 1.126 (printed to 3 and 4 digits).
    expectReadme(Math.max(-a.bounds[0], a.bounds[1], -a.bounds[2], a.bounds[3]), '2.86');
    expect(a.bounds[4]).toBe(0);
    expectReadme(a.bounds[5], '1.126');
  });

  it('notch_stress: the 5.1 original (double) and the 4.2 re-encoding (float) agree', () => {
    const a = loadMesh(readShared('notch_stress/original/notch_stress_fixed.vtk'), { scalar: 'Nodal Stress-normed' });
    const b = loadMesh(readShared('notch_stress/notch_stress.vtk'));
    expectSameArray(Array.from(a.points, Math.fround), b.points, 'points as float32');
    expectSameArray(a.connectivity, b.connectivity, 'connectivity');
    expectSameArray(a.cellTypes, b.cellTypes, 'cellTypes');
    expectSameArray(a.scalars, b.scalars, 'scalars');
  });

  it('fea_bracket_tet: only a cell scalar, averaged to points and reported', () => {
    const bytes = readShared('fea_bracket/fea_bracket_tet.vtk');
    const m = loadMesh(bytes);
    checkCounts(m, { file: '', points: 16468, cells: { tetra: 56786 }, scalars: [] });
    expect(m.report.scalarName).toBe('VonMisesStress_psi');
    expect(m.report.availableScalars).toEqual(['VonMisesStress_psi']);
    expect(m.report.conversions).toEqual([
      "cell scalar 'VonMisesStress_psi' averaged to points (mean of the cells around each point, as ParaView's Cell Data to Point Data)",
    ]);
    ['-2', '2', '-2', '2', '0', '3.25'].forEach((b, i) => expectReadme(m.bounds[i], b));
    // The cell values have the README range; the averages lie inside it.
    const cellValues = parseLegacyVtk(bytes).arrays[0].read();
    const [clo, chi] = minMax(cellValues);
    expectReadme(clo, '0.014035');
    expectReadme(chi, '23.269');
    expect(m.scalarRange[0]).toBeGreaterThanOrEqual(clo);
    expect(m.scalarRange[1]).toBeLessThanOrEqual(chi);
    // Check the average independently at a few points.
    const cellsOf = new Map<number, number[]>();
    for (let c = 0; c < 56786; c++) {
      for (let j = 0; j < 4; j++) {
        const p = m.connectivity[4 * c + j];
        if (p % 997 === 0) cellsOf.set(p, [...(cellsOf.get(p) ?? []), c]);
      }
    }
    expect(cellsOf.size).toBeGreaterThan(10);
    for (const [p, cs] of cellsOf) {
      const mean = cs.reduce((s, c) => s + cellValues[c], 0) / cs.length;
      expect(m.scalars[p]).toBe(Math.fround(mean));
    }
  });

  it('public/data holds byte-identical copies of the small meshes', () => {
    for (const [pub, shared] of [
      ['post_small_tet.vtk', 'lox_post_small/post_small_tet.vtk'],
      ['notch_stress.vtk', 'notch_stress/notch_stress.vtk'],
      ['disk_out_ref.vtk', 'disk_out_ref/disk_out_ref.vtk'],
      ['slac_pillbox.vtk', 'slac_pillbox/slac_pillbox.vtk'],
      ['SPX.TF', 'spx/SPX.TF'],
      ['cleanSPX.tf', 'spx/cleanSPX.tf'],
    ]) {
      expect(Buffer.from(readPublic(pub)).equals(Buffer.from(readShared(shared))), pub).toBe(true);
    }
  });
});
