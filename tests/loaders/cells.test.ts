/**
 * Cells the core does not render (web/loaders/cells.ts, docs/contract-choices.md), checked
 * against VTK: the fixtures in fixtures/cells/ are written by gen/cells_fixtures.py with VTK's
 * own cell classes (node orders, interpolation) and vtkCellTypeSource meshes.
 */
import { describe, expect, it } from 'vitest';
import { loadMesh } from '../../web/loaders/index';
import { cellVolume } from '../../web/loaders/cells';
import { finalizeMesh } from '../../web/loaders/mesh';
import { parseVtu } from '../../web/loaders/vtu';
import { HIGHER_ORDER, hexNodes, tetNodes, wedgeNodes } from '../../web/loaders/celltypes';
import type { MeshData } from '../../web/core/types';
import { expectSameArray, expectZError, readFixture, readShared } from './helpers';

const f = (x: number, y: number, z: number) => 1 + 2 * x - 3 * y + 0.5 * z;
const fixture = (name: string) => readFixture(`cells/${name}`);
const json = (name: string) => JSON.parse(new TextDecoder().decode(fixture(name)));
const NPTS: Record<number, number> = { 10: 4, 12: 8, 13: 6, 14: 5 };

/** Start of each cell's vertices. */
function starts(m: MeshData): Uint32Array {
  const s = new Uint32Array(m.cellTypes.length + 1);
  for (let c = 0; c < m.cellTypes.length; c++) s[c + 1] = s[c] + NPTS[m.cellTypes[c]];
  return s;
}

/** Each cell as its type and sorted vertex ids, sorted: the cells whatever their order and rotation. */
function cellSet(m: MeshData): string[] {
  const s = starts(m);
  return Array.from(m.cellTypes, (t, c) => `${t}:${[...m.connectivity.subarray(s[c], s[c + 1])].sort((a, b) => a - b)}`).sort();
}

function minOf(a: number[]): number {
  return a.reduce((x, y) => Math.min(x, y), Infinity);
}

function volumes(m: MeshData): number[] {
  const s = starts(m);
  return Array.from(m.cellTypes, (t, c) =>
    cellVolume(t, (i) => m.points.subarray(3 * m.connectivity[s[c] + i], 3 * m.connectivity[s[c] + i] + 3)),
  );
}

/** Faces of each linear cell, turning outward on a positive cell. */
const FACES: Record<number, number[][]> = {
  10: [
    [0, 1, 3],
    [1, 2, 3],
    [2, 0, 3],
    [0, 2, 1],
  ],
  12: [
    [0, 4, 7, 3],
    [1, 2, 6, 5],
    [0, 1, 5, 4],
    [3, 7, 6, 2],
    [0, 3, 2, 1],
    [4, 5, 6, 7],
  ],
  13: [
    [0, 2, 1],
    [3, 4, 5],
    [0, 1, 4, 3],
    [1, 2, 5, 4],
    [2, 0, 3, 5],
  ],
  14: [
    [0, 3, 2, 1],
    [0, 1, 4],
    [1, 2, 4],
    [2, 3, 4],
    [3, 0, 4],
  ],
};

function sameCycle(a: number[], b: number[]): boolean {
  const k = b.indexOf(a[0]);
  return k >= 0 && a.every((v, i) => b[(k + i) % b.length] === v);
}

/**
 * Every triangle and quad face of the cells, by vertex set: an interior face must appear
 * exactly twice with opposite orientations, and the faces seen once (the boundary) must close
 * (each of their edges used twice, once each way). Returns the boundary's area.
 */
function checkFaces(m: MeshData): { interior: number; boundary: number; area: number } {
  const s = starts(m);
  const byKey = new Map<string, number[][]>();
  for (let c = 0; c < m.cellTypes.length; c++) {
    for (const face of FACES[m.cellTypes[c]]) {
      const v = face.map((i) => m.connectivity[s[c] + i]);
      const key = [...v].sort((a, b) => a - b).join(',');
      const list = byKey.get(key);
      if (list) list.push(v);
      else byKey.set(key, [v]);
    }
  }
  let interior = 0;
  let area = 0;
  const edges = new Map<string, number>();
  const p = (i: number) => m.points.subarray(3 * i, 3 * i + 3);
  for (const [key, list] of byKey) {
    if (list.length > 2) throw new Error(`face ${key} is covered ${list.length} times`);
    if (list.length === 2) {
      if (!sameCycle([...list[0]].reverse(), list[1])) throw new Error(`face ${key} has the same orientation from both sides`);
      interior++;
      continue;
    }
    const v = list[0];
    for (let i = 0; i < v.length; i++) {
      const e = `${v[i]},${v[(i + 1) % v.length]}`;
      edges.set(e, (edges.get(e) ?? 0) + 1);
    }
    for (let i = 1; i + 1 < v.length; i++) {
      const [a, b, c] = [p(v[0]), p(v[i]), p(v[i + 1])];
      const u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
      const w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
      area += Math.hypot(u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]) / 2;
    }
  }
  for (const [e, n] of edges) {
    const [a, b] = e.split(',');
    if (n !== 1 || edges.get(`${b},${a}`) !== 1)
      throw new Error(`boundary edge ${e} is not closed (${n}, ${edges.get(`${b},${a}`)})`);
  }
  return { interior, boundary: byKey.size - interior, area };
}

describe("node orders of higher-order cells equal VTK's (GetParametricCoords)", () => {
  const vtk: Record<string, number[][]> = json('node_orders.json');
  const cases: [string, number[][], number[]][] = [];
  for (const t of [24, 25, 26, 29, 31, 32, 33]) {
    const h = HIGHER_ORDER[t];
    const n = h.order!;
    const lattice = h.family === 'tet' ? tetNodes(n) : h.family === 'hex' ? hexNodes(n) : wedgeNodes(n, h.orderK ?? n);
    cases.push([String(t), lattice.slice(0, h.nodes), [n, n, h.orderK ?? n]]);
  }
  for (let n = 1; n <= 6; n++) cases.push([`71_o${n}`, tetNodes(n), [n, n, n]], [`73_o${n}`, wedgeNodes(n), [n, n, n]]);
  for (let n = 1; n <= 5; n++) cases.push([`72_o${n}`, hexNodes(n), [n, n, n]]);
  it.each(cases)('%s', (key, lattice, scale) => {
    const want = vtk[key].map((p) => p.map((x, a) => Math.round(x * scale[a] * 1e6) / 1e6));
    expect(lattice).toEqual(want);
  });
});

const HO = [
  '24',
  '25',
  '26',
  '27',
  '29',
  '31',
  '32',
  '33',
  '37',
  '71_o2',
  '71_o3',
  '71_o4',
  '72_o1',
  '72_o2',
  '72_o3',
  '73_o2',
  '73_o3',
  '73_o4',
];

describe('higher-order cells subdivide at their nodes (vtkCellTypeSource blocks, affine, f linear)', () => {
  it.each(HO)(
    'ho_%s: every point carries f at its position, pieces positive, tiling the cells without gap or overlap',
    (name) => {
      const bytes = fixture(`ho_${name}.vtu`);
      const m = loadMesh(bytes, { scalar: 'f' });
      const corners = loadMesh(bytes, { scalar: 'f', higherOrder: 'corners' });
      const t = Number(name.slice(0, 2));
      const file = parseVtu(bytes);
      const order = name.includes('_o') ? Number(name.split('_o')[1]) : 2;
      // Pieces per cell: order^3 (the quadratic pyramid: 6 pyramids and 4 tetras, the 19-node one
      // 6 pyramids and 16 tetras; the quadratic-linear wedge 4).
      const per = t === 27 ? 10 : t === 37 ? 22 : t === 31 ? 4 : order ** 3;
      expect(m.report.cells).toBe(file.cellTypes.length * per);
      expect(m.report.conversions[0]).toMatch(
        new RegExp(`^${file.cellTypes.length} .* cells \\(VTK ${t}\\) subdivided at their nodes into `),
      );
      for (let i = 0; i < m.report.points; i++) {
        const [x, y, z] = m.points.subarray(3 * i, 3 * i + 3);
        expect(Math.abs(m.scalars[i] - f(x, y, z))).toBeLessThan(1e-6 * (1 + Math.abs(f(x, y, z))));
      }
      const v = volumes(m);
      expect(minOf(v)).toBeGreaterThan(0);
      const total = v.reduce((a, b) => a + b, 0);
      const want = volumes(corners).reduce((a, b) => a + b, 0);
      expect(Math.abs(total - want)).toBeLessThan(1e-12 * want);
      const faces = checkFaces(m);
      expect(Math.abs(faces.area - checkFaces(corners).area)).toBeLessThan(1e-9 * faces.area);
      expect(faces.interior).toBeGreaterThan(0);
    },
  );

  it.each(['25', '26', '27', '33'])("ho_%s: derived face and body centres are VTK's interpolation of the cell", (name) => {
    const bytes = fixture(`ho_${name}.vtu`);
    const m = loadMesh(bytes, { scalar: 'q' });
    const nFile = parseVtu(bytes).points.length / 3;
    const want = new Map<string, { x: number[]; q: number }>();
    for (const cell of json(`ho_${name}.expect.json`))
      for (const d of cell) want.set(d.x.map((x: number) => x.toFixed(9)).join(' '), d);
    // Every derived point once (a face two cells share gives one point), each where VTK puts it.
    expect(m.report.points - nFile).toBe(want.size);
    for (let i = nFile; i < m.report.points; i++) {
      const p = Array.from(m.points.subarray(3 * i, 3 * i + 3));
      const d = want.get(p.map((x) => x.toFixed(9)).join(' '));
      expect(d, `derived point ${i} at ${p}`).toBeDefined();
      p.forEach((x, a) => expect(Math.abs(x - d!.x[a])).toBeLessThan(1e-12));
      expect(Math.abs(m.scalars[i] - d!.q)).toBeLessThan(1e-6);
    }
  });

  it('corners mode keeps the corner cell of each type', () => {
    for (const name of HO) {
      const bytes = fixture(`ho_${name}.vtu`);
      const file = parseVtu(bytes);
      const m = loadMesh(bytes, { higherOrder: 'corners' });
      const lin = HIGHER_ORDER[file.cellTypes[0]].linear;
      expect(Array.from(new Set(m.cellTypes))).toEqual([lin]);
      expect(m.report.cells).toBe(file.cellTypes.length);
      expect(m.report.conversions[0]).toMatch(/reduced to their corner nodes: \d+ /);
    }
  });
});

describe('prisms and polyhedra fan to a centroid point', () => {
  it.each([15, 16])('prisms_%i equals the same mesh decomposed by hand, identical MeshData', (t) => {
    const m = loadMesh(fixture(`prisms_${t}.vtu`));
    const hand = loadMesh(fixture(`prisms_${t}_hand.vtu`));
    expectSameArray(m.points, hand.points, 'points');
    expectSameArray(m.connectivity, hand.connectivity, 'connectivity');
    expectSameArray(m.cellTypes, hand.cellTypes, 'cellTypes');
    expectSameArray(m.scalars, hand.scalars, 'scalars');
    const n = parseVtu(fixture(`prisms_${t}.vtu`)).cellTypes.length;
    const k = t === 15 ? 5 : 6;
    // Each prism: k quads as pyramids, its two k-gons as k - 2 triangles each.
    expect(m.report.cellCounts).toEqual({ tetra: n * 2 * (k - 2), pyramid: n * k, wedge: 0, hexahedron: 0 });
    expect(m.report.conversions[0]).toBe(
      `${n} ${t === 15 ? 'pentagonal' : 'hexagonal'} prism cells (VTK ${t}) fanned to a centroid point into ${n * 2 * (k - 2)} tetra + ${n * k} pyramid`,
    );
    expect(minOf(volumes(m))).toBeGreaterThan(0);
    const faces = checkFaces(m);
    expect(faces.interior).toBeGreaterThan(n * k);
  });

  it('polyhedra (42, faces in either orientation) give the same cells as the prisms they are', () => {
    const prisms = loadMesh(fixture('prisms_16.vtu'));
    const poly = loadMesh(fixture('polyhedra_42.vtu'));
    expectSameArray(poly.points, prisms.points, 'points');
    expectSameArray(poly.scalars, prisms.scalars, 'scalars');
    // A face listed the other way round gives the same pieces, in another order or rotation.
    expect(cellSet(poly)).toEqual(cellSet(prisms));
    expect(minOf(volumes(poly))).toBeGreaterThan(0);
    checkFaces(poly);
    expect(poly.report.conversions[0]).toMatch(
      /^27 polyhedron cells \(VTK 42\) fanned to a centroid point into 216 tetra \+ 162 pyramid$/,
    );
  });

  it('a polyhedron with pentagon and triangle faces, through ParsedMesh', () => {
    // A house: a cube with a roof ridge; two pentagon gables, two roof quads, 3 quads, no triangle;
    // and a tetra-capped variant with triangle faces.
    const p = parseVtu(fixture('prisms_15.vtu'));
    const faces = new Map<number, number[][]>();
    const pentagonal = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9].map((i) => p.connectivity[i]);
    const ring = (o: number) => pentagonal.slice(o, o + 5);
    faces.set(0, [
      ring(0),
      [...ring(5)].reverse(),
      ...[0, 1, 2, 3, 4].map((i) => [ring(0)[i], ring(0)[(i + 1) % 5], ring(5)[(i + 1) % 5], ring(5)[i]].reverse()),
    ]);
    const one = {
      ...p,
      cellTypes: Uint8Array.of(42),
      offsets: Uint32Array.of(0, 10),
      connectivity: Uint32Array.from(pentagonal),
      polyhedra: faces,
    };
    const m = finalizeMesh(one, {});
    const ref = finalizeMesh({ ...one, cellTypes: Uint8Array.of(15), polyhedra: undefined }, {});
    // The same cells (the faces listed in another order give the same pieces in another order).
    expect(cellSet(m)).toEqual(cellSet(ref));
    expect(minOf(volumes(m))).toBeGreaterThan(0);
    const vol = volumes(m).reduce((a, b) => a + b, 0);
    expect(Math.abs(vol - volumes(ref).reduce((a, b) => a + b, 0))).toBeLessThan(1e-12);
  });
});

describe('real files', () => {
  it('the FEA bracket: 56786 quadratic tetras subdivide into 8 tetras each, conforming', () => {
    const m = loadMesh(readShared('fea_bracket/original/dataset.vtu'));
    expect(m.report.cellCounts).toEqual({ tetra: 8 * 56786, pyramid: 0, wedge: 0, hexahedron: 0 });
    expect(m.report.points).toBe(102578);
    expect(m.report.conversions[0]).toBe('56786 quadratic tetra cells (VTK 24) subdivided at their nodes into 454288 tetra');
    const v = volumes(m);
    expect(minOf(v)).toBeGreaterThan(0);
    const corners = loadMesh(readShared('fea_bracket/fea_bracket_tet.vtk'));
    const sum = (a: number[]) => a.reduce((x, y) => x + y, 0);
    // Curved (quadratic) edges: the subdivided volume is close to, not equal to, the corners'.
    expect(Math.abs(sum(v) / sum(volumes(corners)) - 1)).toBeLessThan(0.01);
    const faces = checkFaces(m);
    expect(faces.interior + faces.boundary).toBeGreaterThan(8 * 56786 * 2);
  }, 120_000);

  it.each([
    ['Cells__HexagonalPrism.vtk', 16, 6],
    ['Cells__PentagonalPrism.vtu', 15, 5],
  ])('%s: one prism, fanned, with the volume its faces enclose', (name, t, k) => {
    const bytes = readShared(`formats/${name}`);
    const m = loadMesh(bytes, { fileName: name });
    expect(m.report.cellCounts).toEqual({ tetra: 2 * (k - 2), pyramid: k, wedge: 0, hexahedron: 0 });
    expect(m.report.fileCellCounts).toEqual({ [t === 15 ? 'pentagonal prism' : 'hexagonal prism']: 1 });
    expect(minOf(volumes(m))).toBeGreaterThan(0);
    const faces = checkFaces(m);
    expect(faces.boundary).toBe(k + 2 * (k - 2));
    // The prism's own volume by the divergence theorem over its faces, fanned from their first point.
    const pts = m.points;
    const n = k;
    const at = (i: number) => pts.subarray(3 * i, 3 * i + 3);
    const ring = (o: number) => Array.from({ length: n }, (_, i) => o + i);
    const polys = [[...ring(0)].reverse(), ring(n), ...ring(0).map((i) => [i, (i + 1) % n, n + ((i + 1) % n), n + i])];
    let vol = 0;
    for (const f of polys)
      for (let i = 1; i + 1 < f.length; i++) vol += cellVolume(10, (x) => [[0, 0, 0], at(f[0]), at(f[i]), at(f[i + 1])][x]);
    const got = volumes(m).reduce((a, b) => a + b, 0);
    expect(Math.abs(got - Math.abs(vol))).toBeLessThan(1e-9 * Math.abs(vol));
  });
});

describe('bad higher-order cells', () => {
  const tets = parseVtu(fixture('ho_71_o3.vtu'));
  const one = (type: number, k: number) => ({
    ...tets,
    cellTypes: Uint8Array.of(type),
    offsets: Uint32Array.of(0, k),
    connectivity: Uint32Array.from({ length: k }, (_, i) => i),
    arrays: [],
  });
  it('a Lagrange cell whose node count fits no order is named', () => {
    expectZError(
      () => finalizeMesh(one(71, 11), {}),
      'INVALID_MESH',
      'cell 0 has VTK type 71 (Lagrange tetrahedron) with 11 point ids, which fits no order (orders 1, 2, 3, 4, ... have 4, 10, 20, 35, ...)',
    );
    expectZError(
      () => finalizeMesh(one(72, 26), {}),
      'INVALID_MESH',
      'VTK type 72 (Lagrange hexahedron) with 26 point ids, which fits no order (orders 1, 2, 3, 4, ... have 8, 27, 64, 125, ...)',
    );
    expectZError(
      () => finalizeMesh(one(73, 19), { higherOrder: 'corners' }),
      'INVALID_MESH',
      'VTK type 73 (Lagrange wedge) with 19 point ids, which fits no order',
    );
  });
  it('a quadratic cell with the wrong count', () => {
    expectZError(
      () => finalizeMesh(one(25, 19), {}),
      'INVALID_MESH',
      'cell 0 has VTK type 25 (quadratic hexahedron) with 19 point ids; a quadratic hexahedron has 20',
    );
    expectZError(
      () => finalizeMesh(one(16, 10), {}),
      'INVALID_MESH',
      'cell 0 has VTK type 16 (hexagonal prism) with 10 point ids; a hexagonal prism has 12',
    );
  });
  it('a polyhedron without faces, a Bezier cell', () => {
    expectZError(
      () => finalizeMesh(one(42, 4), {}),
      'INVALID_MESH',
      'polyhedron cell 0 has 0 faces; a polyhedron has at least 4',
    );
    expectZError(
      () => finalizeMesh(one(79, 8), {}),
      'UNSUPPORTED_FORMAT',
      'cell 0 has VTK type 79 (Bezier hexahedron), which zsweep does not render',
    );
    expectZError(
      () => finalizeMesh(one(74, 14), {}),
      'UNSUPPORTED_FORMAT',
      'cell 0 has VTK type 74 (Lagrange pyramid), which zsweep does not render',
    );
    const poly = {
      ...one(42, 4),
      polyhedra: new Map([
        [
          0,
          [
            [0, 1, 2],
            [0, 1, 3],
            [1, 2, 3],
            [0, 2],
          ],
        ],
      ]),
    };
    expectZError(() => finalizeMesh(poly, {}), 'INVALID_MESH', 'cell 0 (polyhedron) has a face with 2 points');
  });
  it('a hidden higher-order cell is left out before its node count is checked', () => {
    const m = finalizeMesh(
      {
        ...one(71, 11),
        cellTypes: Uint8Array.of(71, 10),
        offsets: Uint32Array.of(0, 11, 15),
        connectivity: Uint32Array.from([...Array(11).keys(), 0, 1, 2, 3]),
        hiddenCells: Uint8Array.of(1, 0),
      },
      {},
    );
    expect(m.report.cells).toBe(1);
    expect(m.report.warnings).toContain('1 hidden or duplicate ghost cells left out');
  });
});

describe('cells with nodes off the lattice, and high orders', () => {
  const vtk: Record<string, number[][]> = json('node_orders.json');
  /** One cell of `type` whose points are VTK's parametric coordinates of its nodes, f linear. */
  const oneCell = (type: number, pcoords: number[][]) => {
    const points = Float64Array.from(pcoords.flat());
    const k = pcoords.length;
    const fv = Float64Array.from(pcoords, ([x, y, z]) => f(x, y, z));
    return {
      format: 'vtu' as const,
      points,
      cellTypes: Uint8Array.of(type),
      offsets: Uint32Array.of(0, k),
      connectivity: Uint32Array.from({ length: k }, (_, i) => i),
      arrays: [{ name: 'f', association: 'point' as const, read: () => fv }],
      warnings: [],
      conversions: [],
    };
  };
  const check = (m: MeshData, volume: number) => {
    const v = volumes(m);
    expect(minOf(v)).toBeGreaterThan(0);
    expect(Math.abs(v.reduce((a, b) => a + b, 0) - volume)).toBeLessThan(1e-12);
    for (let i = 0; i < m.report.points; i++) {
      const [x, y, z] = m.points.subarray(3 * i, 3 * i + 3);
      expect(Math.abs(m.scalars[i] - f(x, y, z))).toBeLessThan(1e-6);
    }
    checkFaces(m);
  };

  it('the 15-node Lagrange tetra: 24 tetras (each face in 6 around its node, fanned to the body node)', () => {
    const m = finalizeMesh(oneCell(71, vtk['71_n15']), {});
    expect(m.report.cellCounts.tetra).toBe(24);
    check(m, 1 / 6);
    expect(m.report.conversions[0]).toBe('1 Lagrange tetrahedron cells (VTK 71) subdivided at their nodes into 24 tetra');
    // Every node is a vertex of some piece.
    expect(new Set(m.connectivity).size).toBe(15);
  });

  it('the 21-node Lagrange wedge: 8 wedges at its order-2 nodes (its quad-face nodes are 17-19)', () => {
    const m = finalizeMesh(oneCell(73, vtk['73_n21']), {});
    expect(m.report.cellCounts.wedge).toBe(8);
    check(m, 1 / 2);
    expect(m.report.conversions[0]).toMatch(/into 8 wedge \(3 face and body nodes of each left unused\)$/);
  });

  it('a Lagrange tetra of order 64 (47905 nodes) gives its 64^3 tetras', () => {
    const n = 64;
    const m = finalizeMesh(
      oneCell(
        71,
        tetNodes(n).map((p) => p.map((x) => x / n)),
      ),
      {},
    );
    expect(m.report.cellCounts.tetra).toBe(n ** 3);
    const v = volumes(m);
    expect(minOf(v)).toBeGreaterThan(0);
    expect(Math.abs(v.reduce((a, b) => a + b, 0) - 1 / 6)).toBeLessThan(1e-12);
  }, 60_000);

  it('a polygon face of 100000 points fans without recursion limits', () => {
    const k = 100000;
    const ring = (z: number) =>
      Array.from({ length: k }, (_, i) => [Math.cos((2 * Math.PI * i) / k), Math.sin((2 * Math.PI * i) / k), z]);
    const cell = oneCell(42, [...ring(0), ...ring(1)]);
    const ids = Array.from({ length: k }, (_, i) => i);
    const faces = [[...ids].reverse(), ids.map((i) => i + k), ...ids.map((i) => [i, (i + 1) % k, k + ((i + 1) % k), k + i])];
    const m = finalizeMesh({ ...cell, polyhedra: new Map([[0, faces]]) }, {});
    expect(m.report.cellCounts).toEqual({ tetra: 2 * (k - 2), pyramid: k, wedge: 0, hexahedron: 0 });
    expect(minOf(volumes(m))).toBeGreaterThan(0);
  }, 60_000);
});

describe('the Cells__ files of pyvista/vtk-data, one cell of each type', () => {
  it.each([
    ['Cells__Tetra.vtu', { tetra: 1, pyramid: 0, wedge: 0, hexahedron: 0 }],
    ['Cells__Hexahedron.vtu', { tetra: 0, pyramid: 0, wedge: 0, hexahedron: 1 }],
    ['Cells__Pyramid.vtk', { tetra: 0, pyramid: 1, wedge: 0, hexahedron: 0 }],
    ['Cells__Wedge.vtk', { tetra: 0, pyramid: 0, wedge: 1, hexahedron: 0 }],
  ])('%s renders as its own cell, not inverted', (name, counts) => {
    const m = loadMesh(readShared(`formats/${name}`), { fileName: name });
    expect(m.report.cellCounts).toEqual(counts);
    expect(m.report.conversions.filter((c) => /VTK \d+/.test(c))).toEqual([]);
    expect(minOf(volumes(m))).toBeGreaterThan(0);
    checkFaces(m);
  });

  it.each([
    ['Cells__Line.vtk', 'line'],
    ['Cells__Polygon.vtu', 'polygon'],
    ['Cells__TriangleStrip.vtk', 'triangle strip'],
  ])('%s has no 3D cell and is refused naming what it has', (name, what) => {
    expectZError(
      () => loadMesh(readShared(`formats/${name}`), { fileName: name }),
      'UNSUPPORTED_FORMAT',
      `${name}: the file has no 3D cells (1 ${what})`,
    );
  });
});

describe('cells left out', () => {
  const legacy = (types: number[], cells: string) =>
    new TextEncoder().encode(
      `# vtk DataFile Version 4.2\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 float\n0 0 0 1 0 0 0 1 0 0 0 1 1 1 1\n` +
        `CELLS ${types.length} ${cells.trim().split(/\s+/).length}\n${cells}\nCELL_TYPES ${types.length}\n${types.join('\n')}\n`,
    );
  it('an empty cell (VTK 0, as VTK writes blanked cells) next to a tetra is left out with a count', () => {
    const m = loadMesh(legacy([0, 10, 5], '0\n4 0 1 2 3\n3 1 2 4'));
    expect(Array.from(m.cellTypes)).toEqual([10]);
    expect(m.report.warnings.join('\n')).toContain('2 lower-dimensional cells left out (1 empty cell, 1 triangle)');
  });
  it('a file of empty cells and triangles only is refused, naming what it has', () => {
    expectZError(
      () => loadMesh(legacy([0, 5], '0\n3 1 2 4'), { fileName: 'flat.vtk' }),
      'UNSUPPORTED_FORMAT',
      /^flat\.vtk: the file has no 3D cells \(1 empty cell, 1 triangle\)/,
    );
  });
});

describe('vertex counts stated once', () => {
  it("the loaders' LINEAR_POINT_COUNT is the core's CELL_VERTEX_COUNT", async () => {
    const { LINEAR_POINT_COUNT } = await import('../../web/loaders/celltypes');
    const { CELL_VERTEX_COUNT } = await import('../../web/core/validate');
    expect(LINEAR_POINT_COUNT).toBe(CELL_VERTEX_COUNT);
  });
});
