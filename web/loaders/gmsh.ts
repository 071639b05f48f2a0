/**
 * Gmsh .msh 2.2 and 4.1, ASCII and binary in either byte order (the MSH format of the Gmsh
 * manual; 2.0 and 2.1, which 2.2 extends, read as 2.2; other versions refused).
 * - Sections: $MeshFormat, $PhysicalNames, $Entities and $PartitionedEntities (4.1), $Nodes,
 *   $Elements, $NodeData, $ElementData, $ElementNodeData; any other section is skipped up to
 *   its $End marker. A mesh written twice (gmsh.view.write appends it) is read once.
 * - Node and element tags are arbitrary integers (sparse, any order, up to 2^53): they map to
 *   dense indices in file order (TagMap).
 * - Elements: volume elements of order 1 and 2, tetrahedra of order 3 and 4 and hexahedra of
 *   order 3 (VTK's Lagrange cells) become VTK cells in VTK's node order (GMSH_TO_VTK, checked
 *   against gmsh's and VTK's reference elements by tests/loaders/gen/gmsh_fixtures.py);
 *   points, lines, triangles and quadrangles pass as VTK types that cells.ts counts and
 *   leaves out; other element types are refused, named.
 * - Data: each view is an array with its components; views of one name at several time
 *   steps are the file's time steps (the last by default). ElementData is per element;
 *   ElementNodeData is averaged at the nodes. Physical groups and elementary entities are
 *   the cell arrays "gmsh:physical" and "gmsh:geometrical" (meshio's names); the physical
 *   names are the report's blocks.
 * Counts are checked against the bytes left before anything is allocated from them.
 */
import { ZSweepError } from '../core/errors';
import { decodeArray, DTYPE_SIZE } from './binary';
import type { NumArray, ParsedMesh, ScalarArrayInfo } from './mesh';
import { MAX_COMPONENTS } from './scalars';
import { showToken, TextScanner } from './text';

interface ElementKind {
  nodes: number;
  /** VTK type written for it. */
  vtk: number;
  /** vtk[i] = gmsh[perm[i]]; absent: the same order. */
  perm?: readonly number[];
  dim: number;
}

/**
 * Gmsh element types zsweep reads (GmshDefines.h), with the VTK cell each becomes: complete
 * third- and fourth-order cells are VTK's Lagrange cells. The 14-node pyramid has no VTK
 * cell: it is read as the 13-node one (its base centre unused).
 * Higher-order curves and faces pass as VTK's Lagrange cells, unordered: they are left out.
 */
const GMSH_TO_VTK: Readonly<Record<number, ElementKind>> = {
  15: { nodes: 1, vtk: 1, dim: 0 },
  1: { nodes: 2, vtk: 3, dim: 1 },
  8: { nodes: 3, vtk: 21, dim: 1 },
  26: { nodes: 4, vtk: 68, dim: 1 },
  27: { nodes: 5, vtk: 68, dim: 1 },
  28: { nodes: 6, vtk: 68, dim: 1 },
  2: { nodes: 3, vtk: 5, dim: 2 },
  3: { nodes: 4, vtk: 9, dim: 2 },
  9: { nodes: 6, vtk: 22, dim: 2 },
  10: { nodes: 9, vtk: 28, dim: 2 },
  16: { nodes: 8, vtk: 23, dim: 2 },
  20: { nodes: 9, vtk: 69, dim: 2 },
  21: { nodes: 10, vtk: 69, dim: 2 },
  22: { nodes: 12, vtk: 69, dim: 2 },
  23: { nodes: 15, vtk: 69, dim: 2 },
  24: { nodes: 15, vtk: 69, dim: 2 },
  25: { nodes: 21, vtk: 69, dim: 2 },
  36: { nodes: 16, vtk: 70, dim: 2 },
  37: { nodes: 25, vtk: 70, dim: 2 },
  38: { nodes: 36, vtk: 70, dim: 2 },
  39: { nodes: 12, vtk: 70, dim: 2 },
  40: { nodes: 16, vtk: 70, dim: 2 },
  41: { nodes: 20, vtk: 70, dim: 2 },
  4: { nodes: 4, vtk: 10, dim: 3 },
  5: { nodes: 8, vtk: 12, dim: 3 },
  6: { nodes: 6, vtk: 13, dim: 3 },
  7: { nodes: 5, vtk: 14, dim: 3 },
  11: { nodes: 10, vtk: 24, dim: 3, perm: [0, 1, 2, 3, 4, 5, 6, 7, 9, 8] },
  17: { nodes: 20, vtk: 25, dim: 3, perm: [0, 1, 2, 3, 4, 5, 6, 7, 8, 11, 13, 9, 16, 18, 19, 17, 10, 12, 14, 15] },
  12: {
    nodes: 27,
    vtk: 29,
    dim: 3,
    perm: [0, 1, 2, 3, 4, 5, 6, 7, 8, 11, 13, 9, 16, 18, 19, 17, 10, 12, 14, 15, 22, 23, 21, 24, 20, 25, 26],
  },
  18: { nodes: 15, vtk: 26, dim: 3, perm: [0, 1, 2, 3, 4, 5, 6, 9, 7, 12, 14, 13, 8, 10, 11] },
  13: { nodes: 18, vtk: 32, dim: 3, perm: [0, 1, 2, 3, 4, 5, 6, 9, 7, 12, 14, 13, 8, 10, 11, 15, 17, 16] },
  19: { nodes: 13, vtk: 27, dim: 3, perm: [0, 1, 2, 3, 4, 5, 8, 10, 6, 7, 9, 11, 12] },
  14: { nodes: 14, vtk: 27, dim: 3, perm: [0, 1, 2, 3, 4, 5, 8, 10, 6, 7, 9, 11, 12] },
  // 20-node tetrahedron (order 3)
  29: {
    nodes: 20,
    vtk: 71,
    dim: 3,
    perm: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 10, 15, 14, 13, 12, 17, 19, 18, 16],
  },
  // 35-node tetrahedron (order 4)
  30: {
    nodes: 35,
    vtk: 71,
    dim: 3,
    perm: [
      0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 15, 14, 13, 21, 20, 19, 18, 17, 16, 25, 26, 27, 33, 31, 32, 28, 29, 30, 22, 23,
      24, 34,
    ],
  },
  // 64-node hexahedron (order 3)
  92: {
    nodes: 64,
    vtk: 72,
    dim: 3,
    perm: [
      0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 14, 15, 19, 18, 10, 11, 24, 25, 28, 29, 31, 30, 26, 27, 12, 13, 16, 17, 20, 21, 22, 23, 40,
      43, 41, 42, 44, 45, 47, 46, 36, 37, 39, 38, 49, 48, 50, 51, 32, 35, 33, 34, 52, 53, 55, 54, 56, 57, 59, 58, 60, 61, 63, 62,
    ],
  },
};

const MAX_NODES = Math.max(...Object.values(GMSH_TO_VTK).map((k) => k.nodes));

/** Other volume elements gmsh writes often, named in the refusal (names as gmsh gives them). */
const NOT_READ: Readonly<Record<number, string>> = {
  31: 'Tetrahedron 56, order 5',
  32: 'Tetrahedron 22, order 4 incomplete',
  35: 'Polyhedron',
  90: 'Prism 40, order 3',
  91: 'Prism 75, order 4',
  93: 'Hexahedron 125, order 4',
  99: 'Hexahedron 32, order 3 incomplete',
  118: 'Pyramid 30, order 3',
  119: 'Pyramid 55, order 4',
};

const READ = 'zsweep reads volume elements of order 1 and 2, tetrahedra of order 3 and 4, hexahedra of order 3';

export function gmshElementKind(type: number): ElementKind {
  const k = GMSH_TO_VTK[type];
  if (k) return k;
  const name = NOT_READ[type];
  throw new ZSweepError('UNSUPPORTED_FORMAT', `Gmsh element type ${type}${name ? ` (${name})` : ''} is not read: ${READ}`);
}

function invalid(msg: string): never {
  throw new ZSweepError('INVALID_MESH', `Gmsh: ${msg}`);
}

/** Tags (integers, any order) to dense indices: a table when they are dense enough, else a Map. */
class TagMap {
  private table?: Int32Array;
  private base = 0;
  private map?: Map<number, number>;

  constructor(tags: Float64Array, n: number, what: string) {
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = 0; i < n; i++) {
      if (tags[i] < lo) lo = tags[i];
      if (tags[i] > hi) hi = tags[i];
    }
    if (n > 0 && hi - lo < 4 * n + 1024) {
      const t = (this.table = new Int32Array(hi - lo + 1).fill(-1));
      this.base = lo;
      for (let i = 0; i < n; i++) {
        const j = tags[i] - lo;
        if (t[j] >= 0) invalid(`${what} tag ${tags[i]} appears twice`);
        t[j] = i;
      }
    } else {
      const m = (this.map = new Map());
      for (let i = 0; i < n; i++) {
        if (m.has(tags[i])) invalid(`${what} tag ${tags[i]} appears twice`);
        m.set(tags[i], i);
      }
    }
  }

  /** The index of a tag, -1 if absent. */
  get(tag: number): number {
    if (this.table) {
      const j = tag - this.base;
      return j >= 0 && j < this.table.length ? this.table[j] : -1;
    }
    return this.map!.get(tag) ?? -1;
  }
}

/** A Uint32Array that grows by doubling (connectivity of unknown total length). */
class GrowU32 {
  a = new Uint32Array(1024);
  n = 0;
  push(v: number): void {
    if (this.n === this.a.length) {
      const b = new Uint32Array(this.a.length * 2);
      b.set(this.a);
      this.a = b;
    }
    this.a[this.n++] = v;
  }
}

/**
 * Reads one section's text and binary parts: the scanner's label names the section, so a
 * truncated or malformed file says where it stopped.
 */
class Reader {
  s: TextScanner;
  binary = false;
  little = true;
  /** Bytes of a size_t in 4.1 binary files (the header's data-size). */
  sizeT = 8;
  dv: DataView;

  constructor(readonly bytes: Uint8Array) {
    this.s = new TextScanner(bytes, 'Gmsh');
    this.dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  }

  section(name: string): void {
    const s = this.s;
    this.s = new TextScanner(this.bytes, `Gmsh ${name}`, s.pos, s.line);
    this.s.byOffset = s.byOffset;
    // Binary data starts on the line after the header.
    if (this.binary) this.s.restOfLine();
  }

  /** A whole number written in text. */
  int(what: string): number {
    const v = this.s.number(what);
    if (!Number.isSafeInteger(v)) this.s.fail(`expected ${what} (an integer), found ${v}`);
    return v;
  }

  /** A count written in text, at most `max` (what the bytes left can hold, or a sane limit). */
  count(what: string, max: number): number {
    const v = this.s.count(what);
    if (v > max) this.s.fail(`${what} ${v} is too large: at most ${Math.floor(max)} fit here; the file is truncated or corrupt`);
    return v;
  }

  /** Checks that n bytes are there for a binary read. */
  need(n: number, what: string): void {
    this.s.byOffset = true;
    if (n > this.s.remaining) this.s.fail(`truncated: ${what} needs ${n} bytes, ${this.s.remaining} are left`);
  }

  i32(): number {
    const v = this.dv.getInt32(this.s.pos, this.little);
    this.s.pos += 4;
    return v;
  }

  f64(): number {
    const v = this.dv.getFloat64(this.s.pos, this.little);
    this.s.pos += 8;
    return v;
  }

  /** The DType of a size_t. */
  sizeType(): 'uint32' | 'uint64' {
    return this.sizeT === 4 ? 'uint32' : 'uint64';
  }

  /** `count` binary values of `type`, decoded at once (64-bit integers exact below 2^53). */
  block(count: number, type: 'int32' | 'uint32' | 'uint64' | 'float64', what: string): NumArray {
    const size = DTYPE_SIZE[type];
    this.need(count * size, what);
    const a = decodeArray(this.bytes, this.s.pos, count, type, this.little);
    this.s.pos += count * size;
    return a;
  }

  /** An unsigned size_t of sizeT bytes (exact below 2^53). */
  size(): number {
    const p = this.s.pos;
    this.s.pos += this.sizeT;
    if (this.sizeT === 4) return this.dv.getUint32(p, this.little);
    const lo = this.dv.getUint32(this.little ? p : p + 4, this.little);
    const hi = this.dv.getUint32(this.little ? p + 4 : p, this.little);
    return hi * 4294967296 + lo;
  }

  /** A binary size_t that must be a count the bytes left can hold, each item `bytes` long. */
  sizeCount(what: string, bytesEach: number): number {
    const v = this.size();
    if (v * bytesEach > this.s.remaining)
      this.s.fail(`truncated: ${v} ${what} need ${v * bytesEach} bytes, ${this.s.remaining} are left`);
    return v;
  }

  /** The section's end marker, after optional whitespace. */
  end(name: string): void {
    const t = this.s.token();
    if (t !== `$End${name}`) {
      if (t === '') this.s.fail(`truncated: the file ends before $End${name}`);
      this.s.fail(`expected $End${name}, found ${showToken(t)}`);
    }
  }

  /** Skips an unknown section up to its end marker at the start of a line. */
  skip(name: string): void {
    const marker = `\n$End${name}`;
    const b = this.bytes;
    const first = marker.charCodeAt(1);
    for (let p = this.s.pos - 1; p + marker.length <= b.length; p++) {
      if (b[p] !== 10 || b[p + 1] !== first) continue;
      let k = 2;
      while (k < marker.length && b[p + k] === marker.charCodeAt(k)) k++;
      if (k === marker.length) {
        this.s.pos = p + marker.length;
        this.s.byOffset = true;
        return;
      }
    }
    this.s.fail(`truncated: the file ends before $End${name}`);
  }
}

interface Nodes {
  points: Float64Array;
  tags: Float64Array;
  map: TagMap;
}

interface Elements {
  n: number;
  tags: Float64Array;
  gmshTypes: Uint16Array;
  physical: Int32Array;
  entity: Int32Array;
  offsets: Uint32Array;
  connectivity: Uint32Array;
}

/** One $NodeData / $ElementData / $ElementNodeData section. */
interface View {
  kind: 'NodeData' | 'ElementData' | 'ElementNodeData';
  name: string;
  time: number;
  step: number;
  ncomp: number;
  n: number;
  tags: Float64Array;
  /** ElementNodeData: values per entry start at valueStart[i] (nodes * ncomp values). */
  valueStart?: Uint32Array;
  values: Float64Array;
}

interface FileState {
  version: 2 | 4;
  nodes?: Nodes;
  elements?: Elements;
  /** dim * 2^32 + entity tag -> its first physical tag (4.1 $Entities). */
  entityPhysical: Map<number, number>;
  /** Partitioned entity -> the model entity it is part of ($PartitionedEntities). */
  entityParent: Map<number, number>;
  physicalNames: string[];
  views: View[];
  warnings: string[];
}

function sameArrays(a: ArrayLike<number>[], b: ArrayLike<number>[]): boolean {
  for (let k = 0; k < a.length; k++) {
    if (a[k].length !== b[k].length) return false;
    for (let i = 0; i < a[k].length; i++) if (!Object.is(a[k][i], b[k][i])) return false;
  }
  return true;
}

const entityKey = (dim: number, tag: number): number => dim * 4294967296 + (tag >>> 0);

function readMeshFormat(r: Reader): 2 | 4 {
  const s = r.s;
  const version = s.token();
  const fileType = r.int('the file type (0 ASCII, 1 binary)');
  const dataSize = r.int('the data size');
  let major: 2 | 4;
  if (/^2\.[012]$/.test(version)) major = 2;
  else if (version === '4.1') major = 4;
  else {
    throw new ZSweepError(
      'UNSUPPORTED_FORMAT',
      `Gmsh: MSH version ${showToken(version)} is not read; zsweep reads MSH 2.2 and 4.1 (gmsh -save -format msh22 or msh41 converts)`,
    );
  }
  if (fileType !== 0 && fileType !== 1) s.fail(`the file type is ${fileType}; expected 0 (ASCII) or 1 (binary)`);
  if (major === 2 ? dataSize !== 8 : dataSize !== 8 && dataSize !== 4) {
    s.fail(`the data size is ${dataSize}; expected 8${major === 4 ? ' or 4' : ''}`);
  }
  r.binary = fileType === 1;
  r.sizeT = major === 4 ? dataSize : 8;
  if (r.binary) {
    // One int 1 in the writer's byte order, after the header line.
    s.restOfLine();
    r.need(4, 'the byte-order mark');
    const le = r.dv.getInt32(s.pos, true);
    const be = r.dv.getInt32(s.pos, false);
    if (le !== 1 && be !== 1) s.fail(`the byte-order mark reads ${le}; expected the integer 1`);
    r.little = le === 1;
    s.pos += 4;
  }
  return major;
}

function readQuoted(r: Reader, what: string): string {
  r.s.skipWs();
  const line = r.s.restOfLine().trim();
  const m = /^"(.*)"/.exec(line);
  if (!m) r.s.fail(`expected ${what} in double quotes, found ${showToken(line)}`);
  return m[1];
}

function readPhysicalNames(r: Reader, st: FileState): void {
  const n = r.count('the number of physical names', r.s.remaining / 6);
  st.physicalNames = [];
  for (let i = 0; i < n; i++) {
    const dim = r.int('the dimension of a physical name');
    const tag = r.int('the tag of a physical name');
    st.physicalNames.push(`physical ${tag} (${dim}D) "${readQuoted(r, 'a physical name')}"`);
  }
}

/** An int (int32 in binary). */
function entityInt(r: Reader, what: string): number {
  if (!r.binary) return r.int(what);
  r.need(4, what);
  return r.i32();
}

/** A size_t count (text or binary) followed by that many ints; returns the first, or 0. */
function intList(r: Reader, what: string): { n: number; first: number } {
  let n: number;
  if (r.binary) {
    r.need(r.sizeT, `the number of ${what}`);
    n = r.sizeCount(what, 4);
  } else n = r.count(`the number of ${what}`, r.s.remaining / 2);
  let first = 0;
  for (let k = 0; k < n; k++) {
    const v = r.binary ? r.i32() : r.int(`one of the ${what}`);
    if (k === 0) first = v;
  }
  return { n, first };
}

/** A size_t count in text or binary, bounded by the bytes left. */
function sizeCount(r: Reader, what: string): number {
  if (!r.binary) return r.count(`the number of ${what}`, r.s.remaining / 2);
  r.need(r.sizeT, `the number of ${what}`);
  return r.sizeCount(what, 4);
}

/**
 * $Entities, or with `partitioned` $PartitionedEntities (whose entities name their parent
 * and partitions first): each entity's first physical tag, for its elements' "gmsh:physical",
 * and a partitioned entity's parent, their "gmsh:geometrical".
 */
function readEntities(r: Reader, st: FileState, partitioned: boolean): void {
  if (partitioned) {
    sizeCount(r, 'partitions');
    const ghosts = sizeCount(r, 'ghost entities');
    for (let k = 0; k < 2 * ghosts; k++) entityInt(r, 'a ghost entity');
  }
  const counts: number[] = [];
  for (let d = 0; d < 4; d++) counts.push(sizeCount(r, 'entities'));
  for (let dim = 0; dim < 4; dim++) {
    for (let e = 0; e < counts[dim]; e++) {
      const tag = entityInt(r, 'an entity tag');
      if (partitioned) {
        const parentDim = entityInt(r, 'the parent dimension');
        const parent = entityInt(r, 'the parent tag');
        if (parentDim === dim) st.entityParent.set(entityKey(dim, tag), parent);
        intList(r, 'partition tags');
      }
      const coords = dim === 0 ? 3 : 6;
      if (r.binary) {
        r.need(8 * coords, 'an entity');
        r.s.pos += 8 * coords;
      } else for (let k = 0; k < coords; k++) r.s.number('an entity coordinate');
      const phys = intList(r, 'physical tags');
      if (dim > 0) intList(r, 'bounding entities');
      if (phys.n > 0) st.entityPhysical.set(entityKey(dim, tag), phys.first);
    }
  }
}

function readNodes2(r: Reader): Nodes {
  const n = r.count('the number of nodes', r.s.remaining / (r.binary ? 28 : 8));
  if (r.binary) r.s.restOfLine();
  const tags = new Float64Array(n);
  const points = new Float64Array(3 * n);
  if (r.binary) r.need(28 * n, `${n} nodes`);
  for (let i = 0; i < n; i++) {
    tags[i] = r.binary ? r.i32() : r.int('a node tag');
    readXyz(r, points, 3 * i);
  }
  return { points, tags, map: new TagMap(tags, n, 'node') };
}

/** A 4.1 $Nodes or $Elements header: block count, item count, smallest and largest tag. */
function sectionHeader4(r: Reader, item: 'node' | 'element'): { blocks: number; n: number } {
  const b = r.binary;
  if (b) r.need(4 * r.sizeT, 'the section header');
  const count = (what: string): number => (b ? r.size() : r.count(what, r.s.remaining / 2));
  const blocks = count(`the number of ${item} blocks`);
  const n = count(`the number of ${item}s`);
  // The smallest and largest tags: the TagMap finds them itself.
  if (b) r.s.pos += 2 * r.sizeT;
  else for (let i = 0; i < 2; i++) r.int(`the smallest and largest ${item} tags`);
  return { blocks, n };
}

/** Node coordinates x y z into points[q..q+2]. */
function readXyz(r: Reader, points: Float64Array, q: number): void {
  for (let a = 0; a < 3; a++) points[q + a] = r.binary ? r.f64() : r.s.number(`a node ${'xyz'[a]}`);
}

/** A 4.1 block header: three ints (entity dimension and tag, then parametric or element type) and a count. */
function blockHeader4(r: Reader, what: string, max: number): [number, number, number, number] {
  if (r.binary) {
    r.need(12 + r.sizeT, `a ${what} block header`);
    return [r.i32(), r.i32(), r.i32(), r.size()];
  }
  return [
    r.int(`the dimension of a ${what} block`),
    r.int(`the entity tag of a ${what} block`),
    r.int(`the third number of a ${what} block`),
    r.count(`the number of ${what}s in a block`, max),
  ];
}

function readNodes4(r: Reader): Nodes {
  const b = r.binary;
  const { blocks, n } = sectionHeader4(r, 'node');
  // A node takes at least a tag and 3 coordinates: 4 * 2 bytes of text, sizeT + 24 binary.
  if (n * (b ? r.sizeT + 24 : 8) > r.s.remaining) r.s.fail(`truncated: ${n} nodes cannot fit in the ${r.s.remaining} bytes left`);
  const tags = new Float64Array(n);
  const points = new Float64Array(3 * n);
  let at = 0;
  for (let k = 0; k < blocks; k++) {
    const [dim, , parametric, m] = blockHeader4(r, 'node', n);
    if (m > n - at) r.s.fail(`node block ${k + 1} has ${m} nodes, more than the ${n} the header announces`);
    const per = 3 + (parametric ? Math.max(0, Math.min(3, dim)) : 0);
    if (b) {
      r.need(m * (r.sizeT + 8 * per), `node block ${k + 1}`);
      tags.set(r.block(m, r.sizeType(), 'node tags'), at);
      const xyz = r.block(m * per, 'float64', 'node coordinates');
      if (per === 3) points.set(xyz, 3 * at);
      else for (let i = 0; i < m; i++) points.set(xyz.subarray(i * per, i * per + 3), 3 * (at + i));
    } else {
      for (let i = 0; i < m; i++) tags[at + i] = r.int('a node tag');
      for (let i = 0; i < m; i++) {
        readXyz(r, points, 3 * (at + i));
        for (let j = 3; j < per; j++) r.s.number('a parametric coordinate');
      }
    }
    at += m;
  }
  if (at !== n) r.s.fail(`the node blocks hold ${at} nodes; the header announces ${n}`);
  return { points, tags, map: new TagMap(tags, n, 'node') };
}

/** Builds the element arrays one element at a time, node tags mapped and reordered to VTK. */
class ElementBuilder {
  readonly e: Elements;
  private conn = new GrowU32();
  private k = 0;
  private readonly raw = new Float64Array(MAX_NODES);

  constructor(
    n: number,
    private readonly nodes: Nodes,
  ) {
    this.e = {
      n,
      tags: new Float64Array(n),
      gmshTypes: new Uint16Array(n),
      physical: new Int32Array(n),
      entity: new Int32Array(n),
      offsets: new Uint32Array(n + 1),
      connectivity: new Uint32Array(0),
    };
  }

  get count(): number {
    return this.k;
  }

  /** Node tags read from text, for add(). */
  readText(r: Reader, kind: ElementKind): Float64Array {
    for (let j = 0; j < kind.nodes; j++) this.raw[j] = r.int('a node tag');
    return this.raw;
  }

  /** Node tags read as binary int32 (MSH 2.2), for add(). */
  readBinary(r: Reader, kind: ElementKind): Float64Array {
    for (let j = 0; j < kind.nodes; j++) this.raw[j] = r.i32();
    return this.raw;
  }

  /** Adds an element whose node tags, in Gmsh's order, are src[at .. at + kind.nodes). */
  add(tag: number, type: number, kind: ElementKind, physical: number, entity: number, src: ArrayLike<number>, at: number): void {
    const e = this.e;
    const i = this.k++;
    if (i >= e.n) invalid(`there are more elements than the ${e.n} the $Elements header announces`);
    e.tags[i] = tag;
    e.gmshTypes[i] = type;
    e.physical[i] = physical;
    e.entity[i] = entity;
    const perm = kind.perm;
    const m = perm ? perm.length : kind.nodes;
    for (let j = 0; j < m; j++) {
      const t = src[at + (perm ? perm[j] : j)];
      const idx = this.nodes.map.get(t);
      if (idx < 0) invalid(`element ${tag} refers to node ${t}, which the $Nodes section does not have`);
      this.conn.push(idx);
    }
    e.offsets[i + 1] = this.conn.n;
  }

  finish(what: string): Elements {
    if (this.k !== this.e.n) invalid(`${what} holds ${this.k} elements; its header announces ${this.e.n}`);
    this.e.connectivity = this.conn.a.slice(0, this.conn.n);
    return this.e;
  }
}

/** The physical group and elementary entity: the first two of an MSH 2.2 element's tags (0 if absent). */
function physicalAndEntity(ntags: number, next: () => number): [number, number] {
  let physical = 0;
  let entity = 0;
  for (let k = 0; k < ntags; k++) {
    const v = next();
    if (k === 0) physical = v;
    else if (k === 1) entity = v;
  }
  return [physical, entity];
}

function readElements2(r: Reader, nodes: Nodes): Elements {
  const b = r.binary;
  const n = r.count('the number of elements', r.s.remaining / (b ? 12 : 8));
  if (b) r.s.restOfLine();
  const out = new ElementBuilder(n, nodes);
  if (!b) {
    for (let i = 0; i < n; i++) {
      const tag = r.int('an element tag');
      const type = r.int('an element type');
      const kind = gmshElementKind(type);
      const ntags = r.count('the number of element tags', 64);
      const [physical, entity] = physicalAndEntity(ntags, () => r.int('an element tag'));
      out.add(tag, type, kind, physical, entity, out.readText(r, kind), 0);
    }
    return out.finish('$Elements');
  }
  while (out.count < n) {
    r.need(12, 'an element block header');
    const type = r.i32();
    const kind = gmshElementKind(type);
    const m = r.i32();
    const ntags = r.i32();
    if (m <= 0 || m > n - out.count) r.s.fail(`an element block of ${m} elements; ${n - out.count} are left to read`);
    if (ntags < 0 || ntags > 64) r.s.fail(`an element block with ${ntags} tags per element`);
    // gmsh writes one block per element: read in place, no per-block array
    r.need(m * 4 * (1 + ntags + kind.nodes), `a block of ${m} elements of type ${type}`);
    for (let i = 0; i < m; i++) {
      const tag = r.i32();
      const [physical, entity] = physicalAndEntity(ntags, () => r.i32());
      out.add(tag, type, kind, physical, entity, out.readBinary(r, kind), 0);
    }
  }
  return out.finish('$Elements');
}

function readElements4(r: Reader, nodes: Nodes, st: FileState): Elements {
  const b = r.binary;
  const { blocks, n } = sectionHeader4(r, 'element');
  if (n * (b ? 2 * r.sizeT : 4) > r.s.remaining)
    r.s.fail(`truncated: ${n} elements cannot fit in the ${r.s.remaining} bytes left`);
  const out = new ElementBuilder(n, nodes);
  for (let k = 0; k < blocks; k++) {
    const [dim, entityTag, type, m] = blockHeader4(r, 'element', n);
    const kind = gmshElementKind(type);
    if (m > n - out.count)
      r.s.fail(`element block ${k + 1} has ${m} elements; ${n - out.count} are left of the ${n} the header announces`);
    const key = entityKey(dim, entityTag);
    const physical = st.entityPhysical.get(key) ?? 0;
    const entity = st.entityParent.get(key) ?? entityTag;
    if (b) {
      const block = r.block(m * (1 + kind.nodes), r.sizeType(), `element block ${k + 1}`);
      for (let i = 0; i < m; i++)
        out.add(block[i * (1 + kind.nodes)], type, kind, physical, entity, block, i * (1 + kind.nodes) + 1);
    } else {
      for (let i = 0; i < m; i++) {
        const tag = r.int('an element tag');
        out.add(tag, type, kind, physical, entity, out.readText(r, kind), 0);
      }
    }
  }
  return out.finish('$Elements');
}

function readView(r: Reader, kind: View['kind']): View {
  const s = r.s;
  const nstr = r.count('the number of string tags', 64);
  let name = '';
  for (let i = 0; i < nstr; i++) {
    const v = readQuoted(r, 'a string tag');
    if (i === 0) name = v;
  }
  const nreal = r.count('the number of real tags', 64);
  let time = 0;
  for (let i = 0; i < nreal; i++) {
    const v = s.number('a real tag');
    if (i === 0) time = v;
  }
  const nint = r.count('the number of integer tags', 64);
  const ints: number[] = [];
  for (let i = 0; i < nint; i++) ints.push(r.int('an integer tag'));
  if (ints.length < 3) s.fail(`${kind} needs 3 integer tags (time step, components, count); it has ${ints.length}`);
  const [step, ncomp, n] = ints;
  if (ncomp < 1 || ncomp > MAX_COMPONENTS) s.fail(`${kind} '${name}' has ${ncomp} components`);
  const b = r.binary;
  const minEntry = b ? (kind === 'ElementNodeData' ? 8 : 4 + 8 * ncomp) : 2 * (1 + ncomp);
  if (n < 0 || n * minEntry > s.remaining)
    s.fail(`truncated: ${n} values of '${name}' cannot fit in the ${s.remaining} bytes left`);
  if (b) s.restOfLine();
  const tags = new Float64Array(n);
  if (kind !== 'ElementNodeData') {
    const values = new Float64Array(n * ncomp);
    if (b) r.need(n * (4 + 8 * ncomp), `the values of '${name}'`);
    for (let i = 0; i < n; i++) {
      tags[i] = b ? r.i32() : r.int('a tag');
      for (let c = 0; c < ncomp; c++) values[i * ncomp + c] = b ? r.f64() : s.number(`a value of '${name}'`);
    }
    return { kind, name, time, step, ncomp, n, tags, values };
  }
  const valueStart = new Uint32Array(n + 1);
  const grow: number[] = [];
  for (let i = 0; i < n; i++) {
    if (b) r.need(8, `the values of '${name}'`);
    tags[i] = b ? r.i32() : r.int('an element tag');
    const m = b ? r.i32() : r.int('a node count');
    if (m < 0 || m * ncomp * (b ? 8 : 2) > s.remaining)
      s.fail(`truncated: element ${tags[i]} of '${name}' has ${m} nodes of values`);
    for (let j = 0; j < m * ncomp; j++) grow.push(b ? r.f64() : s.number(`a value of '${name}'`));
    valueStart[i + 1] = grow.length;
  }
  return { kind, name, time, step, ncomp, n, tags, valueStart, values: Float64Array.from(grow) };
}

/** Parses the sections of a .msh file. */
function readSections(bytes: Uint8Array): FileState {
  const r = new Reader(bytes);
  if (bytes[0] === 0xef && bytes[1] === 0xbb && bytes[2] === 0xbf) r.s.pos = 3; // a UTF-8 byte order mark
  const first = r.s.token();
  if (first !== '$MeshFormat') {
    const hint = first === '$NOD' ? ' (MSH 1.0 starts with $NOD: zsweep reads MSH 2.2 and 4.1)' : '';
    throw new ZSweepError('PARSE_ERROR', `Gmsh: the file starts with ${showToken(first)}, not $MeshFormat${hint}`);
  }
  r.section('$MeshFormat');
  const st: FileState = {
    version: readMeshFormat(r),
    entityPhysical: new Map(),
    entityParent: new Map(),
    physicalNames: [],
    views: [],
    warnings: [],
  };
  r.end('MeshFormat');
  for (;;) {
    r.s.skipWs();
    if (r.s.atEnd()) break;
    const head = r.s.token();
    if (!head.startsWith('$')) r.s.fail(`expected a section such as $Nodes, found ${showToken(head)}`);
    const name = head.slice(1);
    r.section(head);
    const { nodes } = st;
    switch (name) {
      case 'PhysicalNames':
        readPhysicalNames(r, st);
        break;
      case 'Entities':
      case 'PartitionedEntities':
        if (st.version === 4) readEntities(r, st, name === 'PartitionedEntities');
        else r.skip(name);
        break;
      case 'Nodes': {
        // gmsh.view.write appends the mesh again to a file that has it: the same mesh is read once
        const next = st.version === 2 ? readNodes2(r) : readNodes4(r);
        if (nodes && sameArrays([nodes.tags, nodes.points], [next.tags, next.points])) break;
        if (nodes) st.warnings.push('the file holds more than one mesh ($Nodes sections); the last one is read');
        st.nodes = next;
        st.elements = undefined;
        break;
      }
      case 'Elements': {
        if (!nodes) throw new ZSweepError('PARSE_ERROR', `Gmsh ${r.s.where()}: $Elements comes before $Nodes`);
        const next = st.version === 2 ? readElements2(r, nodes) : readElements4(r, nodes, st);
        const old = st.elements;
        if (old && sameArrays([old.tags, old.gmshTypes, old.connectivity], [next.tags, next.gmshTypes, next.connectivity])) break;
        if (old) st.warnings.push('the file holds more than one set of elements ($Elements sections); the last one is read');
        st.elements = next;
        break;
      }
      case 'NodeData':
      case 'ElementData':
      case 'ElementNodeData':
        st.views.push(readView(r, name));
        break;
      default:
        r.skip(name);
        continue;
    }
    r.end(name);
  }
  return st;
}

/** The distinct step numbers of the views, ascending, with the time of each. */
function stepsOf(views: View[]): { step: number; time: number }[] {
  const byStep = new Map<number, number>();
  for (const v of views) if (!byStep.has(v.step)) byStep.set(v.step, v.time);
  return [...byStep].sort((a, b) => a[0] - b[0]).map(([step, time]) => ({ step, time }));
}

/** The views of one kind and name at one step: at `step`, else the latest before it, else the first. */
function partsAt(group: View[], step: number | undefined): View[] {
  const steps = [...new Set(group.map((v) => v.step))].sort((a, b) => a - b);
  let at = steps[0];
  if (step !== undefined) for (const s of steps) if (s <= step) at = s;
  return group.filter((v) => v.step === at);
}

/**
 * Calls visit(tuple, src) for every value tuple of the views: for NodeData and ElementData the
 * node or element of each entry, for ElementNodeData each node of each element (in VTK order;
 * a node VTK's cell leaves out is skipped). src: where its components start in the view's
 * values. Returns how many entries name a tag the mesh does not have.
 */
function eachValue(
  parts: View[],
  map: TagMap,
  elements: Elements | null,
  visit: (tuple: number, view: View, src: number) => void,
): number {
  let unknown = 0;
  for (const v of parts) {
    const { ncomp, valueStart } = v;
    for (let i = 0; i < v.n; i++) {
      const j = map.get(v.tags[i]);
      if (j < 0) {
        unknown++;
        continue;
      }
      if (!elements || !valueStart) {
        visit(j, v, i * ncomp);
        continue;
      }
      const kind = GMSH_TO_VTK[elements.gmshTypes[j]];
      const m = (valueStart[i + 1] - valueStart[i]) / ncomp;
      if (m !== kind.nodes)
        invalid(`ElementNodeData '${v.name}' has ${m} node values for element ${v.tags[i]}, which has ${kind.nodes} nodes`);
      const first = elements.offsets[j];
      for (let k = 0; k < elements.offsets[j + 1] - first; k++) {
        visit(elements.connectivity[first + k], v, valueStart[i] + (kind.perm ? kind.perm[k] : k) * ncomp);
      }
    }
  }
  return unknown;
}

/** The views' values per tuple; a tuple given several times (partitions, elements around a node) gets their mean. */
function fillValues(parts: View[], map: TagMap, elements: Elements | null, tuples: number): Float64Array {
  const ncomp = parts[0].ncomp;
  const values = new Float64Array(tuples * ncomp);
  const hits = new Uint32Array(tuples);
  eachValue(parts, map, elements, (j, v, src) => {
    for (let q = 0; q < ncomp; q++) values[j * ncomp + q] += v.values[src + q];
    hits[j]++;
  });
  for (let j = 0; j < tuples; j++) if (hits[j] > 1) for (let q = 0; q < ncomp; q++) values[j * ncomp + q] /= hits[j];
  return values;
}

/**
 * One array per view kind and name, at step number `step` (see partsAt). Only the coverage
 * is counted here (linear in the views' size, for the warnings); values are filled when read.
 */
function viewArrays(
  st: FileState,
  nodes: Nodes,
  elements: Elements,
  step: number | undefined,
  out: Pick<ParsedMesh, 'warnings' | 'conversions'>,
): ScalarArrayInfo[] {
  const groups = new Map<string, View[]>();
  for (const v of st.views) {
    const key = `${v.kind}\u0000${v.name}`;
    const g = groups.get(key);
    if (g) g.push(v);
    else groups.set(key, [v]);
  }
  let elementMap: TagMap | undefined;
  const elementsByTag = (): TagMap => (elementMap ??= new TagMap(elements.tags, elements.n, 'element'));
  const isVolume = (c: number): boolean => GMSH_TO_VTK[elements.gmshTypes[c]].dim === 3;
  let volumes = 0;
  for (let c = 0; c < elements.n; c++) if (isVolume(c)) volumes++;
  // Which group last covered each node / element: no per-group clearing.
  const marks = { node: new Int32Array(nodes.tags.length).fill(-1), element: new Int32Array(elements.n).fill(-1) };
  const arrays: ScalarArrayInfo[] = [];
  let id = 0;
  for (const group of groups.values()) {
    const parts = partsAt(group, step);
    const { kind, name, ncomp } = parts[0];
    if (parts.some((p) => p.ncomp !== ncomp)) invalid(`the parts of ${kind} '${name}' have different component counts`);
    const onNodes = kind !== 'ElementData';
    const map = kind === 'NodeData' ? nodes.map : elementsByTag();
    const perElement = kind === 'ElementNodeData' ? elements : null;
    const mark = onNodes ? marks.node : marks.element;
    const g = id++;
    let covered = 0;
    const unknown = eachValue(parts, map, perElement, (j) => {
      if (mark[j] === g) return;
      mark[j] = g;
      if (onNodes || isVolume(j)) covered++;
    });
    const what = onNodes ? 'node' : 'element';
    if (unknown > 0) out.warnings.push(`${kind} '${name}': ${unknown} values for ${what}s the file does not have were ignored`);
    const missing = (onNodes ? nodes.tags.length : volumes) - covered;
    if (missing > 0)
      out.warnings.push(`${kind} '${name}' has no value for ${missing} ${onNodes ? 'nodes' : 'volume elements'}: they get 0`);
    if (perElement) out.conversions.push(`ElementNodeData '${name}' averaged at each node over the elements around it`);
    let values: Float64Array | undefined;
    const tuples = onNodes ? nodes.tags.length : elements.n;
    arrays.push({
      name,
      association: onNodes ? 'point' : 'cell',
      components: ncomp,
      read: () => (values ??= fillValues(parts, map, perElement, tuples)),
    });
  }
  return arrays;
}

export function parseGmsh(bytes: Uint8Array, opts: { timeStep?: number }): ParsedMesh {
  const st = readSections(bytes);
  if (!st.nodes) throw new ZSweepError('PARSE_ERROR', 'Gmsh: the file has no $Nodes section');
  if (!st.elements) throw new ZSweepError('PARSE_ERROR', 'Gmsh: the file has no $Elements section');
  const e = st.elements;
  const out = { warnings: st.warnings, conversions: [] as string[] };
  const steps = stepsOf(st.views);
  let timeStep: number | undefined;
  if (steps.length > 1) {
    timeStep = opts.timeStep ?? steps.length - 1;
    if (!(Number.isInteger(timeStep) && timeStep >= 0 && timeStep < steps.length)) {
      throw new ZSweepError('INVALID_ARGUMENT', `time step ${timeStep}: the file has ${steps.length} (0..${steps.length - 1})`);
    }
  } else if (opts.timeStep !== undefined && opts.timeStep !== 0) {
    throw new ZSweepError('INVALID_ARGUMENT', `time step ${opts.timeStep}: the file has one (0)`);
  }
  const cellTypes = new Uint8Array(e.n);
  for (let c = 0; c < e.n; c++) cellTypes[c] = GMSH_TO_VTK[e.gmshTypes[c]].vtk;
  const arrays = viewArrays(st, st.nodes, e, timeStep === undefined ? undefined : steps[timeStep].step, out);
  arrays.push(
    { name: 'gmsh:physical', association: 'cell', read: () => e.physical },
    { name: 'gmsh:geometrical', association: 'cell', read: () => e.entity },
  );
  const pyr14 = e.gmshTypes.reduce((k, t) => (t === 14 ? k + 1 : k), 0);
  if (pyr14 > 0)
    out.conversions.push(
      `${pyr14} 14-node pyramids read as 13-node ones (VTK has no 14-node pyramid; the base-centre node is unused)`,
    );
  return {
    format: 'msh',
    points: st.nodes.points,
    cellTypes,
    offsets: e.offsets,
    connectivity: e.connectivity,
    arrays,
    ...(st.physicalNames.length ? { blocks: st.physicalNames } : {}),
    ...(timeStep !== undefined ? { timeSteps: steps.map((x, index) => ({ index, time: x.time })), timeStep } : {}),
    ...out,
  };
}
