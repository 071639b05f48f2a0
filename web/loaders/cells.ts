/**
 * From the file's cells to the ones the core renders (VTK 10 tetra, 12 hexahedron, 13 wedge,
 * 14 pyramid). Every rule is in docs/contract-choices.md ("Cells the core does not render"):
 * - linear 3D cells pass through; a voxel (11) becomes a hexahedron (vertex order converted);
 * - quadratic and Lagrange cells are subdivided at their nodes (or, with 'corners', kept as
 *   their corner cell);
 * - prisms (15, 16) and polyhedra (42) are fanned to a centroid point;
 * - lower-dimensional cells are left out and counted in a warning; hidden cells likewise.
 * New points (centroids, face centres) are weighted means of file points (`derived`), so that
 * positions and point scalars are interpolated the same way, and a face two cells share gets
 * the same new point from both sides (keyed by the file ids and weights it is made of).
 */
import { ZSweepError } from '../core/errors';
import {
  cellTypeCount,
  cellTypeName,
  HIGHER_ORDER,
  hexNodes,
  lagrangeNodeCount,
  LINEAR_POINT_COUNT,
  tetNodes,
  wedgeNodes,
} from './celltypes';
import type { HigherOrderType, LatticePoint } from './celltypes';
import type { ParsedMesh } from './mesh';

/** Point nFilePoints + d is sum over k in offsets[d]..offsets[d+1] of weights[k] * point ids[k]. */
export interface DerivedPoints {
  offsets: Uint32Array;
  ids: Uint32Array;
  weights: Float64Array;
}

export interface LinearCells {
  /** 10, 12, 13 or 14 only. */
  cellTypes: Uint8Array;
  /** Concatenated vertex ids: below nFilePoints a file point, from it on a derived point. */
  connectivity: Uint32Array;
  /** The file cell each output cell came from (for cell data). */
  sourceCell: Uint32Array;
  derived: DerivedPoints;
  conversions: string[];
  warnings: string[];
}

export type HigherOrderMode = 'subdivide' | 'corners';

function invalid(msg: string): never {
  throw new ZSweepError('INVALID_MESH', msg);
}

// ---- geometry ----

type Vec = ArrayLike<number>;

function tetVolume(a: Vec, b: Vec, c: Vec, d: Vec): number {
  const ux = b[0] - a[0],
    uy = b[1] - a[1],
    uz = b[2] - a[2];
  const vx = c[0] - a[0],
    vy = c[1] - a[1],
    vz = c[2] - a[2];
  const wx = d[0] - a[0],
    wy = d[1] - a[1],
    wz = d[2] - a[2];
  return (ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx)) / 6;
}

/** Tetrahedra of each linear type, each positive on VTK's reference cell. */
const VOLUME_TETS: Readonly<Record<number, number[][]>> = {
  10: [[0, 1, 2, 3]],
  12: [
    [0, 1, 2, 6],
    [0, 2, 3, 6],
    [0, 3, 7, 6],
    [0, 7, 4, 6],
    [0, 4, 5, 6],
    [0, 5, 1, 6],
  ],
  13: [
    [0, 1, 2, 3],
    [1, 2, 3, 4],
    [2, 3, 4, 5],
  ],
  14: [
    [0, 1, 2, 4],
    [0, 2, 3, 4],
  ],
};

/** Signed volume of a linear cell (exact when its faces are planar): positive unless inverted. */
export function cellVolume(type: number, p: (vertex: number) => Vec): number {
  let v = 0;
  for (const [a, b, c, d] of VOLUME_TETS[type]) v += tetVolume(p(a), p(b), p(c), p(d));
  return v;
}

/** Reverses an inverted linear cell in place, as the core would (mesh.cpp reorderInverted). */
function turn(type: number, v: number[]): void {
  const swap = (i: number, j: number) => ([v[i], v[j]] = [v[j], v[i]]);
  if (type === 10) swap(1, 2);
  else if (type === 14) swap(1, 3);
  else for (let i = 0, h = v.length / 2; i < h; i++) swap(i, i + h);
}

// ---- subdivision of a higher-order cell, computed once per type and node count ----

/**
 * A cell's linear pieces in local node numbers: below `nodes` a node of the cell, from it on
 * point `derived[i - nodes]` (a weighted mean of the cell's nodes).
 */
interface Subdivision {
  nodes: number;
  types: Uint8Array;
  /** Start of each piece in `verts`; types.length + 1 entries. */
  starts: Uint32Array;
  verts: Uint32Array;
  derived: { ids: number[]; weights: number[] }[];
  /** For the report: file nodes the pieces do not use. */
  unused: number;
}

const UPRIGHT = [
  [0, 0, 0],
  [1, 0, 0],
  [0, 1, 0],
  [0, 0, 1],
];
/** The octahedron's vertices; split along the diagonal 0-5 (a fixed choice). */
const OCTAHEDRON = [
  [1, 0, 0],
  [0, 1, 0],
  [1, 1, 0],
  [1, 0, 1],
  [0, 0, 1],
  [0, 1, 1],
];
const OCTAHEDRON_TETS = [
  [0, 5, 1, 2],
  [0, 5, 2, 3],
  [0, 5, 3, 4],
  [0, 5, 4, 1],
];
const INVERTED = [
  [1, 1, 0],
  [1, 0, 1],
  [0, 1, 1],
  [1, 1, 1],
];

function add(p: number[], q: number[]): LatticePoint {
  return [p[0] + q[0], p[1] + q[1], p[2] + q[2]];
}

/** The lattice's linear pieces, as lattice points (the tetrahedral-octahedral honeycomb for a tet). */
function latticePieces(family: 'tet' | 'hex' | 'wedge', n: number, nk: number): { type: number; at: LatticePoint[] }[] {
  const out: { type: number; at: LatticePoint[] }[] = [];
  if (family === 'hex') {
    for (let k = 0; k < n; k++)
      for (let j = 0; j < n; j++)
        for (let i = 0; i < n; i++) {
          const q = [
            [i, j, k],
            [i + 1, j, k],
            [i + 1, j + 1, k],
            [i, j + 1, k],
          ] as LatticePoint[];
          out.push({ type: 12, at: [...q, ...q.map((p) => add(p, [0, 0, 1]))] });
        }
  } else if (family === 'wedge') {
    for (let k = 0; k < nk; k++)
      for (let j = 0; j < n; j++)
        for (let i = 0; i + j < n; i++) {
          const tris = [
            [
              [i, j, k],
              [i + 1, j, k],
              [i, j + 1, k],
            ],
          ];
          if (i + j < n - 1)
            tris.push([
              [i + 1, j, k],
              [i + 1, j + 1, k],
              [i, j + 1, k],
            ]);
          for (const t of tris as LatticePoint[][]) out.push({ type: 13, at: [...t, ...t.map((p) => add(p, [0, 0, 1]))] });
        }
  } else {
    for (let k = 0; k < n; k++)
      for (let j = 0; j + k < n; j++)
        for (let i = 0; i + j + k < n; i++) {
          const o = [i, j, k];
          out.push({ type: 10, at: UPRIGHT.map((d) => add(o, d)) });
          if (i + j + k < n - 1) {
            const oct = OCTAHEDRON.map((d) => add(o, d));
            for (const t of OCTAHEDRON_TETS) out.push({ type: 10, at: t.map((x) => oct[x]) });
          }
          if (i + j + k < n - 2) out.push({ type: 10, at: INVERTED.map((d) => add(o, d)) });
        }
  }
  return out;
}

/** The 8-node serendipity value at the centre of a quad of the lattice: corners -1/4, mid-edges 1/2. */
function quadCentre(p: LatticePoint, u: number[], w: number[]): [LatticePoint, number][] {
  const out: [LatticePoint, number][] = [];
  for (const a of [-1, 0, 1])
    for (const b of [-1, 0, 1]) {
      if (a === 0 && b === 0) continue;
      out.push([[p[0] + a * u[0] + b * w[0], p[1] + a * u[1] + b * w[1], p[2] + a * u[2] + b * w[2]], a && b ? -0.25 : 0.5]);
    }
  return out;
}

const AXES = [
  [1, 0, 0],
  [0, 1, 0],
  [0, 0, 1],
];

/**
 * Weights of a lattice point the file does not give, as the cell's own shape functions give
 * it (vtkQuadraticHexahedron, vtkQuadraticWedge, vtkBiQuadraticQuadraticHexahedron): a face
 * centre is its face's 8-node serendipity centre; the 20-node hexahedron's body centre is
 * -1/4 at the corners and 1/4 at the mid-edges; the 24-node one's is the serendipity centre
 * of its middle layer.
 */
function derivedWeights(type: number, p: LatticePoint, n: number): [LatticePoint, number][] {
  if (type === 26) {
    const along = p[1] === 0 ? [1, 0, 0] : p[0] === 0 ? [0, 1, 0] : [1, -1, 0];
    return quadCentre(p, along, AXES[2]);
  }
  const normal = [0, 1, 2].find((a) => p[a] === 0 || p[a] === n);
  if (normal !== undefined) return quadCentre(p, AXES[(normal + 1) % 3], AXES[(normal + 2) % 3]);
  if (type === 33) return quadCentre(p, AXES[0], AXES[1]);
  const out: [LatticePoint, number][] = [];
  for (let k = 0; k <= 2; k++)
    for (let j = 0; j <= 2; j++)
      for (let i = 0; i <= 2; i++) {
        const odd = (i & 1) + (j & 1) + (k & 1);
        if (odd < 2) out.push([[i, j, k], odd ? 0.25 : -0.25]);
      }
  return out;
}

/**
 * The quadratic pyramid (vtkQuadraticPyramid): the base split at its centre (node 13, derived
 * for 27, the 19-node pyramid's own) into 4 pyramids under the mid-edge nodes, the top pyramid,
 * the inverted one between them and 4 tetrahedra, all at the cell's nodes. Reference positions:
 * base 2 x 2, height 2; the 19-node pyramid's nodes 14-17 at the centroids of its triangle
 * faces 0-1-4, 1-2-4, 2-3-4, 3-0-4 and 18 at its centroid.
 */
const PYRAMID_REFERENCE: number[][] = [
  [0, 0, 0],
  [2, 0, 0],
  [2, 2, 0],
  [0, 2, 0],
  [1, 1, 2],
  [1, 0, 0],
  [2, 1, 0],
  [1, 2, 0],
  [0, 1, 0],
  [0.5, 0.5, 1],
  [1.5, 0.5, 1],
  [1.5, 1.5, 1],
  [0.5, 1.5, 1],
  [1, 1, 0],
  [1, 1 / 3, 2 / 3],
  [5 / 3, 1, 2 / 3],
  [1, 5 / 3, 2 / 3],
  [1 / 3, 1, 2 / 3],
  [1, 1, 0.5],
];
const PYRAMID_CORNERS_AND_TOP = [
  [0, 5, 13, 8, 9],
  [5, 1, 6, 13, 10],
  [13, 6, 2, 7, 11],
  [8, 13, 7, 3, 12],
  [9, 10, 11, 12, 4],
];
/** The tetrahedra between the corner pyramids, each on the middle triangle of a side face. */
const PYRAMID_SIDE_TETS = [
  [5, 13, 9, 10],
  [6, 13, 10, 11],
  [7, 13, 11, 12],
  [8, 13, 12, 9],
];
const PYRAMID_PIECES = [...PYRAMID_CORNERS_AND_TOP, [9, 12, 11, 10, 13], ...PYRAMID_SIDE_TETS];
/**
 * The 19-node pyramid uses its face and body nodes too: each side tetra fanned to the node of
 * its face (14-17, inside its middle triangle), and the inverted pyramid to the body node 18
 * (a pyramid over the mid-height square and 4 tetrahedra down to the base centre).
 */
const TRIQUADRATIC_PYRAMID_PIECES = [
  ...PYRAMID_CORNERS_AND_TOP,
  ...PYRAMID_SIDE_TETS.flatMap(([m, c, a, b], f) => [
    [m, b, 14 + f, c],
    [b, a, 14 + f, c],
    [a, m, 14 + f, c],
  ]),
  [9, 10, 11, 12, 18],
  [13, 9, 10, 18],
  [13, 10, 11, 18],
  [13, 11, 12, 18],
  [13, 12, 9, 18],
];
/**
 * VTK's 15-node Lagrange tetra: the 10 nodes of order 2, face nodes 10-13 (faces 0-1-2, 0-1-3,
 * 1-2-3, 0-2-3) and body node 14, at these positions. As vtkHigherOrderTetra subdivides it,
 * each face is split into 6 triangles around its face node (corner, mid-edge, face node),
 * each fanned to the body node: 24 tetras.
 */
const TET15_REFERENCE: number[][] = [
  [0, 0, 0],
  [1, 0, 0],
  [0, 1, 0],
  [0, 0, 1],
  [0.5, 0, 0],
  [0.5, 0.5, 0],
  [0, 0.5, 0],
  [0, 0, 0.5],
  [0.5, 0, 0.5],
  [0, 0.5, 0.5],
  [1 / 3, 1 / 3, 0],
  [1 / 3, 0, 1 / 3],
  [1 / 3, 1 / 3, 1 / 3],
  [0, 1 / 3, 1 / 3],
  [0.25, 0.25, 0.25],
];
/** Each face as its ring corner, mid-edge, corner, ... and its face node. */
const TET15_FACES = [
  [[0, 4, 1, 5, 2, 6], 10],
  [[0, 4, 1, 8, 3, 7], 11],
  [[1, 5, 2, 9, 3, 8], 12],
  [[0, 6, 2, 9, 3, 7], 13],
] as const;
const TET15_PIECES = TET15_FACES.flatMap(([ring, face]) => ring.map((v, i) => [v, ring[(i + 1) % 6], face, 14]));

/** vtkQuadraticPyramid's shape functions at the base centre: corners -1/4, base mid-edges 1/2. */
const PYRAMID_BASE_CENTRE = { ids: [0, 1, 2, 3, 5, 6, 7, 8], weights: [-0.25, -0.25, -0.25, -0.25, 0.5, 0.5, 0.5, 0.5] };

/**
 * Pieces as local node lists, each turned positive on the reference positions `ref` (a positive
 * reference cell of volume `volume`), packed. Their volumes must add up to the cell's.
 */
function pack(
  nodes: number,
  pieces: { type: number; v: number[] }[],
  ref: Vec[],
  volume: number,
  derived: Subdivision['derived'],
): Subdivision {
  const types = new Uint8Array(pieces.length);
  const starts = new Uint32Array(pieces.length + 1);
  const verts: number[] = [];
  const used = new Uint8Array(nodes);
  let total = 0;
  pieces.forEach(({ type, v }, i) => {
    let vol = cellVolume(type, (x) => ref[v[x]]);
    if (vol < 0) {
      turn(type, v);
      vol = -vol;
    }
    total += vol;
    types[i] = type;
    verts.push(...v);
    starts[i + 1] = verts.length;
    for (const x of v) if (x < nodes) used[x] = 1;
  });
  if (Math.abs(total - volume) > 1e-9 * volume)
    throw new ZSweepError('INTERNAL', `subdivision of ${nodes}-node cells covers ${total} of ${volume}`);
  const unused = nodes - used.reduce((x, y) => x + y, 0);
  return { nodes, types, starts, verts: Uint32Array.from(verts), derived, unused };
}

/** VTK's 21-node wedge puts its 2 triangle-centre nodes before the quad-face nodes of order 2. */
function fileIndexOf(family: string, k: number, i: number): number {
  return family === 'wedge' && k === 21 && i >= 15 ? i + 2 : i;
}

function buildSubdivision(type: number, h: HigherOrderType, k: number): Subdivision {
  if (h.family === 'pyramid') {
    const derived = type === 27 ? [PYRAMID_BASE_CENTRE] : [];
    const pieces = (type === 27 ? PYRAMID_PIECES : TRIQUADRATIC_PYRAMID_PIECES).map((v) => ({
      type: v.length === 5 ? 14 : 10,
      v: [...v],
    }));
    return pack(k, pieces, PYRAMID_REFERENCE, 8 / 3, derived);
  }
  if (h.family === 'tet' && k === 15)
    return pack(
      k,
      TET15_PIECES.map((v) => ({ type: 10, v: [...v] })),
      TET15_REFERENCE,
      1 / 6,
      [],
    );
  const n = h.order ?? orderOf(h.family, k);
  const nk = h.orderK ?? n;
  const lattice = h.family === 'tet' ? tetNodes(n) : h.family === 'hex' ? hexNodes(n) : wedgeNodes(n, nk);
  const key = (p: number[]) => (p[2] * (n + 1) + p[1]) * (n + 1) + p[0];
  // Local id of each lattice point: the file's node, or a derived point past the file's nodes
  // for the lattice points the file does not give (face and body centres of 25, 26, 33).
  // The 21-node wedge's extra face and body nodes lie off the lattice and are left unused.
  const given = Math.min(k, lattice.length);
  const local = new Map<number, number>();
  const ref: Vec[] = [];
  lattice.forEach((p, i) => {
    const id = i < given ? fileIndexOf(h.family, k, i) : k + i - given;
    local.set(key(p), id);
    ref[id] = p;
  });
  const derived = lattice.slice(given).map((p) => {
    const w = derivedWeights(type, p, n);
    return { ids: w.map(([q]) => local.get(key(q))!), weights: w.map(([, x]) => x) };
  });
  const pieces = latticePieces(h.family, n, nk).map(({ type: t, at }) => ({ type: t, v: at.map((p) => local.get(key(p))!) }));
  const volume = h.family === 'hex' ? n ** 3 : h.family === 'wedge' ? (n * n * nk) / 2 : n ** 3 / 6;
  return pack(k, pieces, ref, volume, derived);
}

/** Order of a Lagrange cell from its node count (the 15-node tetra and 21-node wedge: 2). */
function orderOf(family: 'tet' | 'hex' | 'wedge', k: number): number {
  if ((family === 'tet' && k === 15) || (family === 'wedge' && k === 21)) return 2;
  for (let n = 1; lagrangeNodeCount(family, n) <= k; n++) if (lagrangeNodeCount(family, n) === k) return n;
  return 0;
}

const subdivisions = new Map<number, Subdivision>();

function subdivision(type: number, h: HigherOrderType, k: number): Subdivision {
  const id = type * 65536 + k;
  let s = subdivisions.get(id);
  if (!s) {
    s = buildSubdivision(type, h, k);
    subdivisions.set(id, s);
  }
  return s;
}

/** Point-count check of a higher-order cell: a fixed count, or one of a Lagrange order. */
function checkNodes(c: number, t: number, h: HigherOrderType, k: number): void {
  if (h.nodes !== undefined) {
    if (k !== h.nodes)
      invalid(`cell ${c} has VTK type ${t} (${cellTypeName(t)}) with ${k} point ids; a ${cellTypeName(t)} has ${h.nodes}`);
    return;
  }
  const f = h.family as 'tet' | 'hex' | 'wedge';
  if (orderOf(f, k) === 0) {
    const counts = [1, 2, 3, 4].map((n) => lagrangeNodeCount(f, n)).join(', ');
    invalid(
      `cell ${c} has VTK type ${t} (${cellTypeName(t)}) with ${k} point ids, which fits no order (orders 1, 2, 3, 4, ... have ${counts}, ...)`,
    );
  }
  if (k > 65535)
    invalid(
      `cell ${c} has VTK type ${t} (${cellTypeName(t)}) with ${k} point ids; zsweep subdivides cells of at most 65535 nodes`,
    );
}

// ---- the output ----

/** Growable typed arrays for the output, so the pass-through of linear cells allocates nothing per cell. */
class Out {
  types: Uint8Array;
  source: Uint32Array;
  conn: Uint32Array;
  ncells = 0;
  nconn = 0;
  dOffsets: number[] = [0];
  dIds: number[] = [];
  dWeights: number[] = [];
  /** Derived points by hash, chained through sameHash (the previous one of that hash, or -1). */
  private byHash = new Map<number, number>();
  private sameHash: number[] = [];
  private scratchIds = new Float64Array(16);
  private scratchWeights = new Float64Array(16);

  constructor(
    cells: number,
    conn: number,
    readonly nFilePoints: number,
  ) {
    this.types = new Uint8Array(Math.max(cells, 16));
    this.source = new Uint32Array(this.types.length);
    this.conn = new Uint32Array(Math.max(conn, 64));
  }

  begin(type: number, source: number, nverts: number): void {
    if (this.ncells === this.types.length) {
      this.types = grow(this.types, this.ncells * 2);
      this.source = grow(this.source, this.ncells * 2);
    }
    if (this.nconn + nverts > this.conn.length) this.conn = grow(this.conn, (this.nconn + nverts) * 2);
    this.types[this.ncells] = type;
    this.source[this.ncells++] = source;
  }

  cell(type: number, ids: ArrayLike<number>, source: number): void {
    this.begin(type, source, ids.length);
    for (let i = 0; i < ids.length; i++) this.conn[this.nconn++] = ids[i];
  }

  /** A cell whose vertices are ids[start .. start + n), without a view per cell. */
  cellAt(type: number, ids: Uint32Array, start: number, n: number, source: number): void {
    this.begin(type, source, n);
    for (let i = start; i < start + n; i++) this.conn[this.nconn++] = ids[i];
  }

  /**
   * The id of the point sum of weights[i] * ids[i] (n terms), made once for the same ids and
   * weights in any order: the terms are sorted by id, hashed, and compared with the derived
   * points of the same hash (no string keys: a mesh of quadratic hexahedra makes millions).
   */
  derivedPoint(ids: ArrayLike<number>, weights: ArrayLike<number>, n: number): number {
    const si = this.scratchIds.length >= n ? this.scratchIds : (this.scratchIds = new Float64Array(2 * n));
    const sw = this.scratchWeights.length >= n ? this.scratchWeights : (this.scratchWeights = new Float64Array(2 * n));
    for (let i = 0; i < n; i++) {
      // Insertion sort: a few terms (8 for a face centre).
      let j = i;
      for (; j > 0 && si[j - 1] > ids[i]; j--) {
        si[j] = si[j - 1];
        sw[j] = sw[j - 1];
      }
      si[j] = ids[i];
      sw[j] = weights[i];
    }
    let h = n;
    for (let i = 0; i < n; i++) h = Math.imul(h ^ si[i], 0x01000193) ^ Math.imul(Math.round(sw[i] * 65536), 0x9e3779b1);
    h &= 0x3fffffff; // a small integer key: a Map hashes those fastest
    const first = this.byHash.get(h);
    for (let d = first ?? -1; d >= 0; d = this.sameHash[d]) if (this.equals(d, si, sw, n)) return this.nFilePoints + d;
    const d = this.dOffsets.length - 1;
    for (let i = 0; i < n; i++) {
      this.dIds.push(si[i]);
      this.dWeights.push(sw[i]);
    }
    this.dOffsets.push(this.dIds.length);
    this.sameHash.push(first ?? -1);
    this.byHash.set(h, d);
    return this.nFilePoints + d;
  }

  private equals(d: number, ids: Float64Array, weights: Float64Array, n: number): boolean {
    const o = this.dOffsets[d];
    if (this.dOffsets[d + 1] - o !== n) return false;
    for (let i = 0; i < n; i++) if (this.dIds[o + i] !== ids[i] || this.dWeights[o + i] !== weights[i]) return false;
    return true;
  }

  result(conversions: string[], warnings: string[]): LinearCells {
    return {
      cellTypes: this.types.slice(0, this.ncells),
      connectivity: this.conn.slice(0, this.nconn),
      sourceCell: this.source.slice(0, this.ncells),
      derived: {
        offsets: Uint32Array.from(this.dOffsets),
        ids: Uint32Array.from(this.dIds),
        weights: Float64Array.from(this.dWeights),
      },
      conversions,
      warnings,
    };
  }
}

function grow<T extends Uint8Array | Uint32Array>(a: T, n: number): T {
  const b = new (a.constructor as new (n: number) => T)(n);
  b.set(a);
  return b;
}

/** Cells of one file type that became other cells, for the report. */
class Tally {
  private byType = new Map<number, { cells: number; made: Map<number, number>; unused: number }>();

  add(t: number, out: Out, before: number, unused = 0): void {
    let e = this.byType.get(t);
    if (!e) this.byType.set(t, (e = { cells: 0, made: new Map(), unused }));
    e.cells++;
    for (let i = before; i < out.ncells; i++) e.made.set(out.types[i], (e.made.get(out.types[i]) ?? 0) + 1);
  }

  lines(how: (t: number) => string): string[] {
    return [...this.byType].map(([t, e]) => {
      const made = [...e.made]
        .sort(([a], [b]) => a - b)
        .map(([lt, n]) => `${n} ${cellTypeName(lt)}`)
        .join(' + ');
      const note = e.unused ? ` (${e.unused} face and body nodes of each left unused)` : '';
      return `${e.cells} ${cellTypeName(t)} cells (VTK ${t}) ${how(t)} ${made}${note}`;
    });
  }
}

// ---- prisms and polyhedra ----

/** Faces of a prism whose first n points are the bottom polygon and the next n the top. */
function prismFaces(ids: ArrayLike<number>): number[][] {
  const n = ids.length / 2;
  const bottom = Array.from({ length: n }, (_, i) => ids[n - 1 - i]);
  const top = Array.from({ length: n }, (_, i) => ids[n + i]);
  const faces = [bottom, top];
  for (let i = 0; i < n; i++) {
    const j = (i + 1) % n;
    faces.push([ids[i], ids[j], ids[n + j], ids[n + i]]);
  }
  return faces;
}

/**
 * A cell given by its faces, fanned to its centroid (the mean of its distinct points): a
 * triangle becomes a tetra, a quad a pyramid (the core splits it by the smallest-index rule,
 * as the neighbour's), a larger polygon triangles fanned from its smallest id, then tetras;
 * each turned so that its volume is positive.
 */
function fanToCentroid(faces: number[][], c: number, t: number, pts: Float64Array, out: Out): void {
  const ids = [...new Set(faces.flat())].sort((a, b) => a - b);
  const w = 1 / ids.length;
  const centre = out.derivedPoint(
    ids,
    ids.map(() => w),
    ids.length,
  );
  const cp = [0, 0, 0];
  for (const i of ids) for (let a = 0; a < 3; a++) cp[a] += w * pts[3 * i + a];
  const at = (i: number): Vec => (i === centre ? cp : pts.subarray(3 * i, 3 * i + 3));
  const emit = (type: number, v: number[]) => {
    if (cellVolume(type, (x) => at(v[x])) < 0) turn(type, v);
    out.cell(type, v, c);
  };
  for (const f of faces) {
    if (f.length < 3) invalid(`cell ${c} (${cellTypeName(t)}) has a face with ${f.length} points`);
    if (f.length === 4) {
      emit(14, [...f, centre]);
      continue;
    }
    let s = 0;
    for (let i = 1; i < f.length; i++) if (f[i] < f[s]) s = i;
    const r = [...f.slice(s), ...f.slice(0, s)];
    for (let m = 1; m + 1 < r.length; m++) emit(10, [r[0], r[m], r[m + 1], centre]);
  }
}

// ---- the pass over the cells ----

const VOXEL_TO_HEX = [0, 1, 3, 2, 4, 5, 7, 6];
const PRISM_POINTS: Readonly<Record<number, number>> = { 15: 10, 16: 12 };

export function toLinearCells(p: ParsedMesh, nFilePoints: number, mode: HigherOrderMode): LinearCells {
  const { cellTypes, offsets, connectivity } = p;
  const ncells = cellTypes.length;
  const out = new Out(ncells, connectivity.length, nFilePoints);
  const warnings: string[] = [];
  const skipped = new Map<number, number>();
  const converted = new Tally();
  const subdivided = new Tally();
  const cornered = new Tally();
  let hidden = 0;
  for (let c = 0; c < ncells; c++) {
    const t = cellTypes[c];
    const s = offsets[c];
    const k = offsets[c + 1] - s;
    if (p.hiddenCells && p.hiddenCells[c]) {
      hidden++;
      continue;
    }
    const linear = LINEAR_POINT_COUNT[t];
    if (linear !== undefined) {
      if (k !== linear)
        invalid(`cell ${c} has VTK type ${t} (${cellTypeName(t)}) with ${k} point ids; a ${cellTypeName(t)} has ${linear}`);
      out.cellAt(t, connectivity, s, k, c);
      continue;
    }
    const before = out.ncells;
    const h = HIGHER_ORDER[t];
    if (h) {
      checkNodes(c, t, h, k);
      if (mode === 'corners') {
        out.cellAt(h.linear, connectivity, s, LINEAR_POINT_COUNT[h.linear], c);
        cornered.add(t, out, before);
      } else {
        const sub = subdivision(t, h, k);
        subdivide(sub, connectivity, s, c, out);
        subdivided.add(t, out, before, sub.unused);
      }
    } else if (t === 11) {
      if (k !== 8) invalid(`cell ${c} has VTK type 11 (voxel) with ${k} point ids; a voxel has 8`);
      out.begin(12, c, 8);
      for (const j of VOXEL_TO_HEX) out.conn[out.nconn++] = connectivity[s + j];
      converted.add(t, out, before);
    } else if (PRISM_POINTS[t]) {
      if (k !== PRISM_POINTS[t])
        invalid(
          `cell ${c} has VTK type ${t} (${cellTypeName(t)}) with ${k} point ids; a ${cellTypeName(t)} has ${PRISM_POINTS[t]}`,
        );
      fanToCentroid(prismFaces(connectivity.subarray(s, s + k)), c, t, p.points, out);
      converted.add(t, out, before);
    } else if (t === 42) {
      const faces = p.polyhedra?.get(c);
      if (!faces || faces.length < 4)
        invalid(`polyhedron cell ${c} has ${faces?.length ?? 0} faces; a polyhedron has at least 4`);
      fanToCentroid(faces, c, t, p.points, out);
      converted.add(t, out, before);
    } else if (LOWER_DIMENSIONAL.has(t)) {
      skipped.set(t, (skipped.get(t) ?? 0) + 1);
    } else {
      throw new ZSweepError(
        'UNSUPPORTED_FORMAT',
        `cell ${c} has VTK type ${t} (${cellTypeName(t)}), which zsweep does not render (it renders linear, quadratic and Lagrange 3D cells, prisms and polyhedra)`,
      );
    }
  }
  const conversions = [
    ...converted.lines((t) => (t === 11 ? 'converted to' : 'fanned to a centroid point into')),
    ...subdivided.lines(() => 'subdivided at their nodes into'),
    ...cornered.lines(() => 'reduced to their corner nodes:'),
  ];
  if (skipped.size > 0) {
    const list = [...skipped].map(([t, n]) => cellTypeCount(n, t)).join(', ');
    const total = [...skipped.values()].reduce((a, b) => a + b, 0);
    warnings.push(`${total} lower-dimensional cells left out (${list}): zsweep renders volumes`);
  }
  if (hidden > 0) warnings.push(`${hidden} hidden or duplicate ghost cells left out`);
  return out.result(conversions, warnings);
}

const TERM_IDS = new Float64Array(20);
const DERIVED_IDS = new Uint32Array(7);

/** One higher-order cell as its subdivision's pieces, its derived points shared with its neighbours'. */
function subdivide(sub: Subdivision, conn: Uint32Array, s: number, c: number, out: Out): void {
  // At most 7 derived points of at most 20 terms (the 20-node hexahedron's).
  for (let k = 0; k < sub.derived.length; k++) {
    const d = sub.derived[k];
    for (let i = 0; i < d.ids.length; i++) TERM_IDS[i] = conn[s + d.ids[i]];
    DERIVED_IDS[k] = out.derivedPoint(TERM_IDS, d.weights, d.ids.length);
  }
  const { types, starts, verts, nodes } = sub;
  for (let i = 0; i < types.length; i++) {
    out.begin(types[i], c, starts[i + 1] - starts[i]);
    for (let j = starts[i]; j < starts[i + 1]; j++) {
      const v = verts[j];
      out.conn[out.nconn++] = v < nodes ? conn[s + v] : DERIVED_IDS[v - nodes];
    }
  }
}

/**
 * Vertex, lines, surfaces and their quadratic and higher-order forms: left out next to 3D
 * cells. So is the empty cell (0), which VTK writes for the blanked cells of a structured grid
 * it converts to an unstructured one.
 */
export const LOWER_DIMENSIONAL: ReadonlySet<number> = new Set([
  0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 21, 22, 23, 28, 30, 34, 35, 36, 51, 52, 53, 54, 60, 61, 62, 63, 68, 69, 70, 75, 76, 77,
]);
