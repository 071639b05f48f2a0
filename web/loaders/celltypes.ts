/** VTK cell type ids, names, and what zsweep accepts. */
import { CELL_VERTEX_COUNT } from '../core/validate';
import { ZSweepError } from '../core/errors';

/** Names of VTK's cell types (vtkCellType.h), for error messages. */
const VTK_CELL_NAMES: Record<number, string> = {
  0: 'empty cell',
  1: 'vertex',
  2: 'poly vertex',
  3: 'line',
  4: 'poly line',
  5: 'triangle',
  6: 'triangle strip',
  7: 'polygon',
  8: 'pixel',
  9: 'quad',
  10: 'tetra',
  11: 'voxel',
  12: 'hexahedron',
  13: 'wedge',
  14: 'pyramid',
  15: 'pentagonal prism',
  16: 'hexagonal prism',
  21: 'quadratic edge',
  22: 'quadratic triangle',
  23: 'quadratic quad',
  24: 'quadratic tetra',
  25: 'quadratic hexahedron',
  26: 'quadratic wedge',
  27: 'quadratic pyramid',
  28: 'biquadratic quad',
  29: 'triquadratic hexahedron',
  30: 'quadratic linear quad',
  31: 'quadratic linear wedge',
  32: 'biquadratic quadratic wedge',
  33: 'biquadratic quadratic hexahedron',
  34: 'biquadratic triangle',
  35: 'cubic line',
  36: 'quadratic polygon',
  37: 'triquadratic pyramid',
  41: 'convex point set',
  42: 'polyhedron',
  51: 'parametric curve',
  52: 'parametric surface',
  53: 'parametric tri surface',
  54: 'parametric quad surface',
  55: 'parametric tetra region',
  56: 'parametric hex region',
  60: 'higher order edge',
  61: 'higher order triangle',
  62: 'higher order quad',
  63: 'higher order polygon',
  64: 'higher order tetrahedron',
  65: 'higher order wedge',
  66: 'higher order pyramid',
  67: 'higher order hexahedron',
  68: 'Lagrange curve',
  69: 'Lagrange triangle',
  70: 'Lagrange quadrilateral',
  71: 'Lagrange tetrahedron',
  72: 'Lagrange hexahedron',
  73: 'Lagrange wedge',
  74: 'Lagrange pyramid',
  75: 'Bezier curve',
  76: 'Bezier triangle',
  77: 'Bezier quadrilateral',
  78: 'Bezier tetrahedron',
  79: 'Bezier hexahedron',
  80: 'Bezier wedge',
  81: 'Bezier pyramid',
};

export function cellTypeName(t: number): string {
  return VTK_CELL_NAMES[t] ?? 'not a VTK cell type';
}

/** Plurals of the names' last words that do not take an s. */
const IRREGULAR_PLURALS: Record<string, string> = {
  hexahedron: 'hexahedra',
  polyhedron: 'polyhedra',
  tetrahedron: 'tetrahedra',
  vertex: 'vertices',
};

/** "1 tetra", "127 lines", "2 hexahedra": a count of cells of one type, for messages. */
export function cellTypeCount(n: number, t: number): string {
  if (VTK_CELL_NAMES[t] === undefined) return `${n} of type ${t} (not a VTK cell type)`;
  const name = VTK_CELL_NAMES[t];
  if (n === 1) return `1 ${name}`;
  const last = name.slice(name.lastIndexOf(' ') + 1);
  return `${n} ${name.slice(0, name.length - last.length)}${IRREGULAR_PLURALS[last] ?? last + 's'}`;
}

/** Point count of each cell type zsweep renders: the core's table, under the loaders' name. */
export { CELL_VERTEX_COUNT as LINEAR_POINT_COUNT } from '../core/validate';

/** A point of a cell's node lattice: integer coordinates, 0..order on each axis. */
export type LatticePoint = [number, number, number];

/**
 * The higher-order cells zsweep subdivides: the linear cell of their corners (their first
 * nodes), the lattice their nodes sit on (hex: i, j, k in 0..order; wedge: i + j <= order,
 * k in 0..orderK; tet: i + j + k <= order) and how many of its points the file gives (the
 * rest, face and body centres, are derived: see cells.ts). `order` absent: from the count.
 */
export interface HigherOrderType {
  linear: 10 | 12 | 13 | 14;
  family: 'tet' | 'hex' | 'wedge' | 'pyramid';
  order?: number;
  orderK?: number;
  nodes?: number;
}

export const HIGHER_ORDER: Readonly<Record<number, HigherOrderType>> = {
  24: { linear: 10, family: 'tet', order: 2, nodes: 10 },
  25: { linear: 12, family: 'hex', order: 2, nodes: 20 },
  26: { linear: 13, family: 'wedge', order: 2, nodes: 15 },
  27: { linear: 14, family: 'pyramid', order: 2, nodes: 13 },
  29: { linear: 12, family: 'hex', order: 2, nodes: 27 },
  31: { linear: 13, family: 'wedge', order: 2, orderK: 1, nodes: 12 },
  32: { linear: 13, family: 'wedge', order: 2, nodes: 18 },
  33: { linear: 12, family: 'hex', order: 2, nodes: 24 },
  37: { linear: 14, family: 'pyramid', order: 2, nodes: 19 },
  71: { linear: 10, family: 'tet' },
  72: { linear: 12, family: 'hex' },
  73: { linear: 13, family: 'wedge' },
};

/** Node count of a Lagrange cell of order n (VTK 71, 72, 73). */
export function lagrangeNodeCount(family: 'tet' | 'hex' | 'wedge', n: number): number {
  if (family === 'tet') return ((n + 1) * (n + 2) * (n + 3)) / 6;
  if (family === 'hex') return (n + 1) ** 3;
  return ((n + 1) * (n + 1) * (n + 2)) / 2;
}

/** p + (q - p) * s / n: the s-th of n steps from p to q (lattice points, so exact). */
function step(p: LatticePoint, q: LatticePoint, s: number, n: number): LatticePoint {
  return [p[0] + ((q[0] - p[0]) * s) / n, p[1] + ((q[1] - p[1]) * s) / n, p[2] + ((q[2] - p[2]) * s) / n];
}

/** Each corner moved one step towards each other corner: the corners of the inner simplex. */
function inner(v: LatticePoint[], n: number): LatticePoint[] {
  return v.map((p, a) => {
    const q: LatticePoint = [...p];
    v.forEach((r, b) => {
      if (b !== a) for (let x = 0; x < 3; x++) q[x] += (r[x] - p[x]) / n;
    });
    return q;
  });
}

/**
 * VTK's order of a triangle's nodes (vtkHigherOrderTriangle): corners, edges 0-1, 1-2, 2-0
 * (each from its first corner), then the inner triangle of order n - 3 in the same order.
 */
function triangleNodes(v: LatticePoint[], n: number, out: LatticePoint[], interiorOnly = false): void {
  if (n === 0) {
    out.push(v[0]);
    return;
  }
  if (!interiorOnly) {
    out.push(...v);
    for (const [a, b] of [
      [0, 1],
      [1, 2],
      [2, 0],
    ])
      for (let s = 1; s < n; s++) out.push(step(v[a], v[b], s, n));
  }
  if (n >= 3) triangleNodes(inner(v, n), n - 3, out);
}

const TET_EDGES = [
  [0, 1],
  [1, 2],
  [2, 0],
  [0, 3],
  [1, 3],
  [2, 3],
];
/** The corners of each face as VTK orders the face's own nodes (vtkHigherOrderTetra). */
const TET_FACES = [
  [0, 1, 3],
  [2, 3, 1],
  [0, 3, 2],
  [0, 2, 1],
];

function tetNodesOf(v: LatticePoint[], n: number, out: LatticePoint[]): void {
  if (n === 0) {
    out.push(v[0]);
    return;
  }
  out.push(...v);
  for (const [a, b] of TET_EDGES) for (let s = 1; s < n; s++) out.push(step(v[a], v[b], s, n));
  for (const f of TET_FACES)
    triangleNodes(
      f.map((i) => v[i]),
      n,
      out,
      true,
    );
  if (n >= 4) tetNodesOf(inner(v, n), n - 4, out);
}

/** VTK's node order of a Lagrange tetrahedron of order n (corners, edges, faces, interior). */
export function tetNodes(n: number): LatticePoint[] {
  const out: LatticePoint[] = [];
  tetNodesOf(
    [
      [0, 0, 0],
      [n, 0, 0],
      [0, n, 0],
      [0, 0, n],
    ],
    n,
    out,
  );
  return out;
}

const HEX_CORNERS: LatticePoint[] = [
  [0, 0, 0],
  [1, 0, 0],
  [1, 1, 0],
  [0, 1, 0],
  [0, 0, 1],
  [1, 0, 1],
  [1, 1, 1],
  [0, 1, 1],
];
/** Edges run along the axes (vtkHigherOrderHexahedron), not around the faces. */
const HEX_EDGES = [
  [0, 1],
  [1, 2],
  [3, 2],
  [0, 3],
  [4, 5],
  [5, 6],
  [7, 6],
  [4, 7],
  [0, 4],
  [1, 5],
  [2, 6],
  [3, 7],
];

/**
 * VTK's node order of a Lagrange hexahedron of order n (also the triquadratic hexahedron's,
 * n = 2): corners, edges, faces -x, +x, -y, +y, -z, +z (each in its lower axis first), interior.
 */
export function hexNodes(n: number): LatticePoint[] {
  const c = HEX_CORNERS.map((p) => p.map((x) => x * n) as LatticePoint);
  const out: LatticePoint[] = [...c];
  for (const [a, b] of HEX_EDGES) for (let s = 1; s < n; s++) out.push(step(c[a], c[b], s, n));
  for (const [axis, u, w] of [
    [0, 1, 2],
    [1, 0, 2],
    [2, 0, 1],
  ]) {
    for (const side of [0, n]) {
      for (let b = 1; b < n; b++) {
        for (let a = 1; a < n; a++) {
          const p: LatticePoint = [0, 0, 0];
          p[axis] = side;
          p[u] = a;
          p[w] = b;
          out.push(p);
        }
      }
    }
  }
  for (let k = 1; k < n; k++) for (let j = 1; j < n; j++) for (let i = 1; i < n; i++) out.push([i, j, k]);
  return out;
}

/**
 * VTK's node order of a wedge of order n in its triangles and nk along its axis
 * (vtkHigherOrderWedge; nk = 1: the quadratic-linear wedge): corners, triangle edges of the
 * bottom then the top, axial edges, the triangles' interiors, the quad faces (edge 0-1, 1-2,
 * 2-0; along the edge first), interior. Unlike the tetra's faces, the wedge's triangle
 * interiors run in rows (i first, then j), not as nested triangles.
 */
export function wedgeNodes(n: number, nk = n): LatticePoint[] {
  const tri = (k: number): LatticePoint[] => [
    [0, 0, k],
    [n, 0, k],
    [0, n, k],
  ];
  const [bottom, top] = [tri(0), tri(nk)];
  const out: LatticePoint[] = [...bottom, ...top];
  const edges = [
    [0, 1],
    [1, 2],
    [2, 0],
  ];
  for (const t of [bottom, top]) for (const [a, b] of edges) for (let s = 1; s < n; s++) out.push(step(t[a], t[b], s, n));
  for (let a = 0; a < 3; a++) for (let k = 1; k < nk; k++) out.push([bottom[a][0], bottom[a][1], k]);
  const rows = (k: number) => {
    for (let j = 1; j < n - 1; j++) for (let i = 1; i + j < n; i++) out.push([i, j, k]);
  };
  rows(0);
  rows(nk);
  for (const [a, b] of edges) {
    for (let k = 1; k < nk; k++) for (let s = 1; s < n; s++) out.push(step(tri(k)[a], tri(k)[b], s, n));
  }
  for (let k = 1; k < nk; k++) rows(k);
  return out;
}

/** Checks that a cell type read as an integer fits the Uint8 cellTypes array. */
export function checkCellTypeValue(cell: number, t: number): void {
  if (!Number.isInteger(t) || t < 0 || t > 255) {
    throw new ZSweepError('UNSUPPORTED_FORMAT', `cell ${cell} has VTK type ${t}, which is not a VTK cell type`);
  }
}

/** Start of each output cell's vertices in the connectivity (linear cells only). */
export function vertexStarts(types: Uint8Array): Uint32Array {
  const starts = new Uint32Array(types.length + 1);
  for (let c = 0; c < types.length; c++) starts[c + 1] = starts[c] + CELL_VERTEX_COUNT[types[c]];
  return starts;
}
