/**
 * Legacy VTK, ASCII or BINARY (big-endian), file versions 2.0 to 5.1 (older headers too), read
 * the way vtkDataSetReader reads it:
 * - DATASET UNSTRUCTURED_GRID: POINTS of any numeric type; CELLS with inline counts (up to
 *   4.2) or as 5.1's OFFSETS and CONNECTIVITY arrays of int32 or int64; CELL_TYPES. Polyhedra
 *   (42) hold their face stream in either form (splitPolyhedra).
 * - STRUCTURED_POINTS (DIMENSIONS, ORIGIN, SPACING or ASPECT_RATIO), STRUCTURED_GRID
 *   (DIMENSIONS, POINTS), RECTILINEAR_GRID (DIMENSIONS, X_/Y_/Z_COORDINATES): cells by
 *   grid.ts, voxels where axis-aligned, hexahedra for STRUCTURED_GRID, as vtkAppendFilter
 *   converts them.
 * - POINT_DATA / CELL_DATA: every numeric attribute is a candidate scalar with its component
 *   count (see attribute()); vtkGhostType arrays hide cells instead (hiddenGridCells).
 *   LOOKUP_TABLE, TEXTURE_COORDINATES, ids and non-numeric arrays are skipped by their exact
 *   binary size.
 * - METADATA blocks after arrays (5.1) are skipped. Names are %XX-decoded as VTK does. Files
 *   with CR-only line ends (old Mac) are read as such.
 * Binary blocks are decoded only for the arrays used; counts are checked against the bytes
 * present before anything is allocated, and a block cut short says it is truncated.
 */
import { ZSweepError } from '../core/errors';
import { decodeArray, decodeFloat64, decodeIds, DTYPE_SIZE } from './binary';
import type { BadId, DType } from './binary';
import { checkCellTypeValue } from './celltypes';
import { checkGridSize, gridCells, hiddenGridCells, imagePoints, rectilinearPoints } from './grid';
import type { NumArray, ParsedMesh, ScalarArrayInfo } from './mesh';
import { showToken, TextScanner } from './text';

type VtkType = DType | 'bit' | 'string' | 'variant';

const TYPES: Record<string, VtkType> = {
  bit: 'bit',
  unsigned_char: 'uint8',
  char: 'int8',
  signed_char: 'int8',
  unsigned_short: 'uint16',
  short: 'int16',
  unsigned_int: 'uint32',
  int: 'int32',
  // VTK reads "long" with the platform's sizeof(long): 8 on the LP64 systems that write it.
  unsigned_long: 'uint64',
  long: 'int64',
  float: 'float32',
  double: 'float64',
  // The legacy writer stores vtkIdType as 32-bit int.
  vtkidtype: 'int32',
  vtktypeint8: 'int8',
  vtktypeuint8: 'uint8',
  vtktypeint16: 'int16',
  vtktypeuint16: 'uint16',
  vtktypeint32: 'int32',
  vtktypeuint32: 'uint32',
  vtktypeint64: 'int64',
  vtktypeuint64: 'uint64',
  vtktypefloat32: 'float32',
  vtktypefloat64: 'float64',
  string: 'string',
  utf8_string: 'string',
  variant: 'variant',
};

/** VTK's DecodeString: %XX escapes (names with spaces are written as %20). */
function decodeName(s: string): string {
  return s.replace(/%([0-9A-Fa-f]{2})/g, (_, h: string) => String.fromCharCode(parseInt(h, 16)));
}

/** Fails on a token that is not the one expected: `phrase` says what was ("expected DATASET"). */
function unexpected(s: TextScanner, token: string, phrase: string): never {
  if (token === '') s.fail(`unexpected end of file, ${phrase}`);
  s.fail(`${phrase}, found ${showToken(token)}`);
}

/** Fails on a keyword the section does not have (`where`: " in POINT_DATA" or ""). */
function unknownKeyword(s: TextScanner, key: string, where: string): never {
  s.fail(`unknown keyword ${showToken(key)}${where}`);
}

/**
 * A reading error at the very end of the file (a keyword, count or type cut short) says that
 * the file is truncated, which is what it nearly always is.
 */
function truncation(e: unknown, s: TextScanner): unknown {
  if (!(e instanceof ZSweepError) || e.code !== 'PARSE_ERROR' || !s.atLastWord() || /truncated|end of file/.test(e.message))
    return e;
  const at = e.message.indexOf(': ') + 2;
  return new ZSweepError(e.code, `${e.message.slice(0, at)}the file is truncated: ${e.message.slice(at)}`);
}

class LegacyReader {
  readonly s: TextScanner;
  readonly binary: boolean;

  constructor(s: TextScanner, binary: boolean) {
    this.s = s;
    this.binary = binary;
  }

  unexpected(token: string, phrase: string): never {
    return unexpected(this.s, token, phrase);
  }

  type(token: string, what: string): VtkType {
    const t = TYPES[token.toLowerCase()];
    if (t === undefined) {
      if (token === '') this.s.fail(`unexpected end of file, expected the data type of ${what}`);
      this.s.fail(`unknown data type '${token}' for ${what}`);
    }
    return t;
  }

  /**
   * Positions the scanner at the first value of a block of `count` values and checks that
   * the file can hold them. Binary data starts after the newline ending the header line.
   */
  private begin(type: VtkType, count: number, what: string): void {
    const s: TextScanner = this.s;
    if (this.binary) {
      s.restOfLine();
      s.byOffset = true;
      if (type === 'string' || type === 'variant') return;
      const size = type === 'bit' ? Math.ceil(count / 8) : count * DTYPE_SIZE[type];
      if (size > s.remaining) {
        s.fail(
          `${what}: ${count} ${type} values need ${size} bytes, but only ${s.remaining} bytes remain (truncated file or wrong count?)`,
        );
      }
    } else {
      if (type === 'string') s.restOfLine();
      if (count > 0 && count * 2 - 1 > s.remaining) {
        s.fail(
          `${what}: ${count} values need at least ${count * 2 - 1} bytes of text, but only ${s.remaining} bytes remain (truncated file or wrong count?)`,
        );
      }
    }
  }

  /** Skips a block of values (checking ASCII ones are numbers). */
  skip(type: VtkType, count: number, what: string): void {
    const s: TextScanner = this.s;
    this.begin(type, count, what);
    if (this.binary) {
      if (type === 'string') {
        for (let i = 0; i < count; i++) {
          if (s.remaining < 1) s.fail(`${what}: the file ends inside string ${i} of ${count}`);
          const first = s.b[s.pos];
          const head = first >> 6;
          let len: number;
          let hb: number;
          const dv = new DataView(s.b.buffer, s.b.byteOffset + s.pos, Math.min(8, s.remaining));
          if (head === 3) [len, hb] = [first & 0x3f, 1];
          else if (head === 2 && s.remaining >= 2) [len, hb] = [dv.getUint16(0) & 0x3fff, 2];
          else if (head === 1 && s.remaining >= 4) [len, hb] = [dv.getUint32(0) & 0x3fffffff, 4];
          else if (head === 0 && s.remaining >= 8) [len, hb] = [dv.getUint32(0) * 4294967296 + dv.getUint32(4), 8];
          else s.fail(`${what}: the file ends inside string ${i} of ${count}`);
          if (hb + len > s.remaining) s.fail(`${what}: string ${i} of ${count} runs past the end of the file`);
          s.pos += hb + len;
        }
        return;
      }
      if (type === 'variant') {
        for (let i = 0; i < 2 * count; i++)
          if (s.token() === '') s.fail(`${what}: the file ends after ${i >> 1} of ${count} values`);
        return;
      }
      s.pos += type === 'bit' ? Math.ceil(count / 8) : count * DTYPE_SIZE[type];
      return;
    }
    if (type === 'string') {
      for (let i = 0; i < count; i++) {
        if (s.atEnd()) s.fail(`${what}: the file ends after ${i} of ${count} strings`);
        s.restOfLine();
      }
      return;
    }
    const per = type === 'variant' ? 2 : 1;
    for (let i = 0; i < count; i++) {
      if (per === 2) s.token();
      s.number(`value ${i} of ${count} of ${what}`);
    }
  }

  /** Reads a numeric block; binary blocks are decoded lazily, when read() is called. */
  values(type: VtkType, count: number, what: string): () => NumArray {
    const s: TextScanner = this.s;
    if (type === 'bit' || type === 'string' || type === 'variant') {
      this.skip(type, count, what);
      return () => {
        throw new ZSweepError('UNSUPPORTED_FORMAT', `${what} is of type ${type}, which cannot be used as a scalar`);
      };
    }
    this.begin(type, count, what);
    if (this.binary) {
      const at = s.pos;
      const b = s.b;
      s.pos += count * DTYPE_SIZE[type];
      return () => decodeArray(b, at, count, type, false);
    }
    const out = new Float64Array(count);
    for (let i = 0; i < count; i++) out[i] = s.number(`value ${i} of ${count} of ${what}`);
    return () => out;
  }

  /** Coordinates (POINTS, or a RECTILINEAR_GRID axis) as doubles. */
  points(type: VtkType, count: number, what: string): Float64Array {
    const s: TextScanner = this.s;
    if (type === 'bit' || type === 'string' || type === 'variant') s.fail(`${what} of type ${type} are not supported`);
    this.begin(type, count, what);
    if (this.binary) {
      const out = decodeFloat64(s.b, s.pos, count, type, false);
      s.pos += count * DTYPE_SIZE[type];
      return out;
    }
    const out = new Float64Array(count);
    const name =
      what === 'POINTS'
        ? (i: number) => `coordinate ${'xyz'[i % 3]} of point ${Math.floor(i / 3)}`
        : (i: number) => `value ${i} of ${count} of ${what}`;
    for (let i = 0; i < count; i++) out[i] = s.number(name(i));
    return out;
  }

  /** Integer ids (5.1 OFFSETS/CONNECTIVITY). */
  ids(type: VtkType, count: number, what: string): { ids: Uint32Array; bad?: BadId } {
    const s: TextScanner = this.s;
    if (type === 'bit' || type === 'string' || type === 'variant' || type === 'float32' || type === 'float64') {
      s.fail(`${what} must be of an integer type, found ${type}`);
    }
    this.begin(type, count, what);
    if (this.binary) {
      const r = decodeIds(s.b, s.pos, count, type, false);
      s.pos += count * DTYPE_SIZE[type];
      return r;
    }
    const ids = new Uint32Array(count);
    let bad: BadId | undefined;
    for (let i = 0; i < count; i++) {
      const v = s.number(`value ${i} of ${count} of ${what}`);
      if (!Number.isInteger(v)) s.fail(`${what}: value ${i} is ${v}, not an integer`);
      if (v >= 0 && v <= 0xfffffffe) ids[i] = v;
      else {
        ids[i] = 0xffffffff;
        bad ??= { position: i, value: v };
      }
    }
    return { ids, bad };
  }

  /** Up to 4.2: CELLS n size, then per cell its point count and ids, as int32. */
  inlineCells(n: number, size: number): { offsets: Uint32Array; connectivity: Uint32Array; bad?: BadId } {
    const s: TextScanner = this.s;
    if (size < n) s.fail(`CELLS declares ${n} cells in ${size} values; each cell needs at least its count`);
    this.begin('int32', size, 'CELLS');
    const offsets = new Uint32Array(n + 1);
    const connectivity = new Uint32Array(size - n);
    let bad: BadId | undefined;
    let r = 0;
    let w = 0;
    const dv = this.binary ? new DataView(s.b.buffer, s.b.byteOffset + s.pos, size * 4) : undefined;
    const next = dv ? () => dv.getInt32(4 * r++, false) : () => (r++, s.number(`value ${r - 1} of the CELLS list`));
    for (let c = 0; c < n; c++) {
      if (r >= size) s.fail(`CELLS: the declared size ${size} is used up after ${c} of ${n} cells`);
      const k = next();
      if (!Number.isInteger(k) || k < 0 || r + k > size) {
        s.fail(`CELLS: cell ${c} declares ${k} point ids, but only ${size - r} values of the declared size ${size} remain`);
      }
      for (let j = 0; j < k; j++) {
        const v = next();
        if (!dv && !Number.isInteger(v)) s.fail(`CELLS: point id ${v} of cell ${c} is not an integer`);
        if (v >= 0 && v <= 0xfffffffe) connectivity[w] = v;
        else {
          connectivity[w] = 0xffffffff;
          bad ??= { position: w, value: v };
        }
        w++;
      }
      offsets[c + 1] = w;
    }
    if (r !== size) s.fail(`CELLS declares size ${size}, but its ${n} cells use ${r} values`);
    if (dv) s.pos += size * 4;
    return { offsets, connectivity, bad };
  }

  /** After an array: VTK allows a METADATA block, ended by an empty line. */
  metadata(): void {
    const s: TextScanner = this.s;
    if (s.peekToken().toLowerCase() !== 'metadata') return;
    s.token();
    s.restOfLine();
    for (;;) {
      if (s.atEnd()) return;
      if (s.restOfLine().trim() === '') return;
    }
  }
}

type Assoc = 'point' | 'cell';

const DATASETS = ['UNSTRUCTURED_GRID', 'STRUCTURED_POINTS', 'STRUCTURED_GRID', 'RECTILINEAR_GRID'] as const;
type Dataset = (typeof DATASETS)[number];

/** The name VTK gives the ghost (blanking) arrays; they hide cells and are not scalars. */
const GHOST_ARRAY = 'vtkGhostType';

/** What the dataset section (before POINT_DATA / CELL_DATA) declares. */
interface Geometry {
  points?: Float64Array;
  offsets?: Uint32Array;
  connectivity?: Uint32Array;
  badId?: BadId;
  cellTypes?: Uint8Array;
  dims?: [number, number, number];
  origin: number[];
  spacing: number[];
  /** RECTILINEAR_GRID's X_, Y_, Z_COORDINATES. */
  axes: (Float64Array | undefined)[];
}

function gridPointCount(dims: [number, number, number]): number {
  return dims[0] * dims[1] * dims[2];
}

/** Cells of a grid as gridCells makes them: over the axes with more than one point layer. */
function gridCellCount(dims: [number, number, number]): number {
  const spans = dims.filter((n) => n > 1);
  return spans.length === 0 ? 0 : spans.reduce((a, n) => a * (n - 1), 1);
}

/** The header: version line, title, ASCII/BINARY, DATASET type. */
function readHeader(s: TextScanner): { reader: LegacyReader; dataset: Dataset; warnings: string[] } {
  s.detectLineEnds();
  const first = s.restOfLine();
  const m = /^# vtk DataFile Version\s+([0-9]+(?:\.[0-9]+)?)/i.exec(first);
  if (!m) {
    throw new ZSweepError(
      'PARSE_ERROR',
      `VTK line 1: not a legacy VTK file: expected "# vtk DataFile Version x.x", found ${showToken(first)}`,
    );
  }
  const warnings: string[] = [];
  if (Number(m[1]) > 5.1) warnings.push(`VTK file version ${m[1]} is newer than 5.1; read as 5.1`);
  s.restOfLine(); // title
  const mode = s.token().toUpperCase();
  if (mode !== 'ASCII' && mode !== 'BINARY') unexpected(s, mode, 'expected ASCII or BINARY');
  const kw = s.token();
  if (kw.toUpperCase() !== 'DATASET') unexpected(s, kw, 'expected DATASET');
  const dataset = s.token().toUpperCase();
  if (!(DATASETS as readonly string[]).includes(dataset)) {
    if (dataset === '' || s.atEnd()) unexpected(s, dataset, 'expected the DATASET type');
    throw new ZSweepError(
      'UNSUPPORTED_FORMAT',
      `VTK ${s.where()}: DATASET ${dataset.slice(0, 40)} is not supported; zsweep reads ${DATASETS.join(', ')} (volume data)`,
    );
  }
  return { reader: new LegacyReader(s, mode === 'BINARY'), dataset: dataset as Dataset, warnings };
}

/** Reads three numbers (DIMENSIONS, ORIGIN, SPACING). */
function triple(s: TextScanner, what: string): number[] {
  return [0, 1, 2].map((a) => s.number(`${what} ${'xyz'[a]}`));
}

/**
 * One keyword of the dataset section; false if it is not one. UNSTRUCTURED_GRID: POINTS, CELLS,
 * CELL_TYPES; STRUCTURED_POINTS: DIMENSIONS, ORIGIN, SPACING or ASPECT_RATIO; STRUCTURED_GRID:
 * DIMENSIONS, POINTS; RECTILINEAR_GRID: DIMENSIONS, X_/Y_/Z_COORDINATES.
 */
function geometryKeyword(k: string, dataset: Dataset, g: Geometry, r: LegacyReader): boolean {
  const s = r.s;
  const structured = dataset !== 'UNSTRUCTURED_GRID';
  if (k === 'DIMENSIONS' && structured) {
    const d = [0, 1, 2].map((a) => s.count(`the DIMENSIONS ${'xyz'[a]} count`));
    if (d.some((n) => n < 1)) s.fail(`DIMENSIONS ${d.join(' ')} must be at least 1 in every axis`);
    g.dims = d as [number, number, number];
    return true;
  }
  if (k === 'ORIGIN' && dataset === 'STRUCTURED_POINTS') {
    g.origin = triple(s, 'ORIGIN');
    return true;
  }
  if ((k === 'SPACING' || k === 'ASPECT_RATIO') && dataset === 'STRUCTURED_POINTS') {
    g.spacing = triple(s, k);
    return true;
  }
  const axis = ['X_COORDINATES', 'Y_COORDINATES', 'Z_COORDINATES'].indexOf(k);
  if (axis >= 0 && dataset === 'RECTILINEAR_GRID') {
    const n = s.count(`the ${k} count`);
    if (g.dims && n !== g.dims[axis]) s.fail(`${k} has ${n} values, but DIMENSIONS has ${g.dims[axis]} in ${'xyz'[axis]}`);
    g.axes[axis] = r.points(r.type(s.token(), k), n, k);
    r.metadata();
    return true;
  }
  if (k === 'POINTS' && (dataset === 'UNSTRUCTURED_GRID' || dataset === 'STRUCTURED_GRID')) {
    const n = s.count('the point count');
    if (g.dims && n !== gridPointCount(g.dims))
      s.fail(`POINTS has ${n} points, but DIMENSIONS ${g.dims.join(' x ')} make ${gridPointCount(g.dims)}`);
    g.points = r.points(r.type(s.token(), 'POINTS'), n * 3, 'POINTS');
    r.metadata();
    return true;
  }
  if (k === 'CELLS' && !structured) {
    readCells(r, g);
    return true;
  }
  if (k === 'CELL_TYPES' && !structured) {
    const n = s.count('the CELL_TYPES count');
    if (g.offsets && n !== g.offsets.length - 1) s.fail(`CELL_TYPES declares ${n} cells, but CELLS has ${g.offsets.length - 1}`);
    const { ids, bad } = r.ids('int32', n, 'CELL_TYPES');
    if (bad) checkCellTypeValue(bad.position, bad.value);
    g.cellTypes = new Uint8Array(n);
    for (let c = 0; c < n; c++) {
      checkCellTypeValue(c, ids[c]);
      g.cellTypes[c] = ids[c];
    }
    r.metadata();
    return true;
  }
  return false;
}

/** CELLS: inline counts (up to 4.2) or, from 5.1, OFFSETS and CONNECTIVITY arrays. */
function readCells(r: LegacyReader, g: Geometry): void {
  const s = r.s;
  const a = s.count('the CELLS count');
  const b = s.count('the CELLS size');
  if (s.peekToken().toUpperCase() !== 'OFFSETS') {
    const c = r.inlineCells(a, b);
    g.offsets = c.offsets;
    g.connectivity = c.connectivity;
    g.badId = c.bad;
    r.metadata();
    return;
  }
  s.token();
  const off = r.ids(r.type(s.token(), 'OFFSETS'), a, 'OFFSETS');
  r.metadata();
  const ck = s.token();
  if (ck.toUpperCase() !== 'CONNECTIVITY') r.unexpected(ck, 'expected CONNECTIVITY after OFFSETS');
  const conn = r.ids(r.type(s.token(), 'CONNECTIVITY'), b, 'CONNECTIVITY');
  r.metadata();
  if (off.bad) s.fail(`OFFSETS value ${off.bad.position} is ${off.bad.value}`);
  if (a === 0) {
    g.offsets = new Uint32Array(1);
  } else {
    const o = off.ids;
    if (o[0] !== 0) s.fail(`OFFSETS must start at 0, found ${o[0]}`);
    for (let c = 1; c < a; c++) if (o[c] < o[c - 1]) s.fail(`OFFSETS decrease at cell ${c - 1} (${o[c - 1]} then ${o[c]})`);
    if (o[a - 1] !== b) s.fail(`the last OFFSETS value is ${o[a - 1]}, but CONNECTIVITY has ${b} ids`);
    g.offsets = o;
  }
  g.connectivity = conn.ids;
  g.badId = conn.bad;
}

/**
 * Polyhedron cells (VTK 42) hold a face stream where other cells hold points: [nFaces, nPts0,
 * ids..., nPts1, ids...], in 4.2's inline CELLS (after the cell's value count) and in 5.1's
 * CONNECTIVITY alike (what vtkUnstructuredGridWriter 9.x writes). The faces go to `polyhedra`;
 * the cell's connectivity becomes its distinct points, in first-use order.
 */
function splitPolyhedra(
  g: Required<Pick<Geometry, 'offsets' | 'connectivity' | 'cellTypes'>> & { badId?: BadId },
  fail: (m: string) => never,
) {
  const { offsets, connectivity: conn, cellTypes } = g;
  const polyhedra = new Map<number, number[][]>();
  const offOut = new Uint32Array(offsets.length);
  const connOut = new Uint32Array(conn.length);
  let badId: BadId | undefined;
  let w = 0;
  // A face id stored as 0xffffffff stands for the bad value the parser kept aside.
  const idAt = (i: number) => (conn[i] === 0xffffffff && g.badId?.position === i ? g.badId.value : conn[i]);
  for (let c = 0; c < cellTypes.length; c++) {
    const s = offsets[c];
    const e = offsets[c + 1];
    if (cellTypes[c] !== 42) {
      if (g.badId && g.badId.position >= s && g.badId.position < e) badId = { ...g.badId, position: w + g.badId.position - s };
      connOut.set(conn.subarray(s, e), w);
      w += e - s;
      offOut[c + 1] = w;
      continue;
    }
    const nFaces = idAt(s);
    if (!(nFaces >= 4 && nFaces <= e - s - 1))
      fail(`polyhedron cell ${c} declares ${nFaces} faces in a face stream of ${e - s} values`);
    const faces: number[][] = [];
    const seen = new Set<number>();
    let q = s + 1;
    for (let f = 0; f < nFaces; f++) {
      const k = q < e ? idAt(q) : -1;
      if (!(k >= 3 && q + 1 + k <= e))
        fail(
          `polyhedron cell ${c}: face ${f} of ${nFaces} declares ${k} points, but ${Math.max(e - q - 1, 0)} values of its face stream remain`,
        );
      const face: number[] = [];
      for (let j = q + 1; j <= q + k; j++) {
        const v = idAt(j);
        face.push(v);
        if (seen.has(v)) continue;
        seen.add(v);
        if (v === g.badId?.value && j === g.badId.position) badId = { ...g.badId, position: w };
        connOut[w++] = conn[j];
      }
      faces.push(face);
      q += k + 1;
    }
    if (q !== e) fail(`polyhedron cell ${c}: its ${nFaces} faces use ${q - s} of the ${e - s} values of its face stream`);
    polyhedra.set(c, faces);
    offOut[c + 1] = w;
  }
  return { offsets: offOut, connectivity: connOut.slice(0, w), polyhedra, badId };
}

interface Sections {
  arrays: ScalarArrayInfo[];
  ghost: Partial<Record<Assoc, () => NumArray>>;
  declared: Partial<Record<Assoc, number>>;
  warnings: string[];
}

/**
 * One attribute of a POINT_DATA / CELL_DATA section of `n` tuples. Every numeric attribute is a
 * candidate scalar with its components: SCALARS (1-4), COLOR_SCALARS (n, as VTK stores them:
 * bytes 0-255, ASCII's [0, 1] floats scaled), VECTORS and NORMALS (3), TENSORS (9), TENSORS6
 * (6), FIELD arrays. LOOKUP_TABLE, TEXTURE_COORDINATES, ids and edge flags are skipped.
 */
function attribute(k: string, assoc: Assoc, n: number, r: LegacyReader, out: Sections): void {
  const s = r.s;
  const where = assoc === 'point' ? 'POINT_DATA' : 'CELL_DATA';
  const add = (name: string, type: VtkType, components: number, what: string) => {
    if (isNumeric(type)) keep(r, out, { assoc, name, type, components, n, what });
    else r.skip(type, n * components, what);
    r.metadata();
  };
  switch (k) {
    case 'SCALARS': {
      const name = decodeName(s.token());
      const type = r.type(s.token(), `SCALARS '${name}'`);
      let t = s.token();
      let ncomp = 1;
      if (t.toUpperCase() !== 'LOOKUP_TABLE') {
        ncomp = Number(t);
        if (!Number.isInteger(ncomp) || ncomp < 1 || ncomp > 4)
          r.unexpected(t, `SCALARS '${name}': expected a component count (1-4) or LOOKUP_TABLE`);
        t = s.token();
      }
      if (t.toUpperCase() !== 'LOOKUP_TABLE') r.unexpected(t, `SCALARS '${name}' must be followed by LOOKUP_TABLE`);
      s.token(); // table name
      add(name, type, ncomp, `${where} SCALARS '${name}'`);
      return;
    }
    case 'COLOR_SCALARS': {
      const name = decodeName(s.token());
      const nv = s.count(`the value count of COLOR_SCALARS '${name}'`);
      const what = `${where} COLOR_SCALARS '${name}'`;
      const read = r.values(r.binary ? 'uint8' : 'float32', n * nv, what);
      const bytes = r.binary ? read : () => Uint8Array.from(read(), (v) => Math.floor(255 * v + 0.5));
      out.arrays.push({ name, association: assoc, ...(nv > 1 ? { components: nv } : {}), read: bytes });
      r.metadata();
      return;
    }
    case 'LOOKUP_TABLE': {
      const name = s.token();
      const size = s.count(`the size of LOOKUP_TABLE '${name}'`);
      r.skip(r.binary ? 'uint8' : 'float32', size * 4, `LOOKUP_TABLE '${name}'`);
      return;
    }
    case 'VECTORS':
    case 'NORMALS':
    case 'TENSORS':
    case 'TENSORS6': {
      const name = decodeName(s.token());
      const type = r.type(s.token(), `${k} '${name}'`);
      add(name, type, k === 'TENSORS' ? 9 : k === 'TENSORS6' ? 6 : 3, `${where} ${k} '${name}'`);
      return;
    }
    case 'TEXTURE_COORDINATES': {
      const name = decodeName(s.token());
      const dim = s.count(`the dimension of TEXTURE_COORDINATES '${name}'`);
      r.skip(r.type(s.token(), `TEXTURE_COORDINATES '${name}'`), n * dim, `TEXTURE_COORDINATES '${name}'`);
      r.metadata();
      return;
    }
    case 'GLOBAL_IDS':
    case 'PEDIGREE_IDS':
    case 'EDGE_FLAGS': {
      const name = decodeName(s.token());
      r.skip(r.type(s.token(), `${k} '${name}'`), n, `${k} '${name}'`);
      r.metadata();
      return;
    }
    case 'FIELD':
      field(r, assoc, n, out);
      return;
    default:
      unknownKeyword(s, k, ` in ${where}`);
  }
}

/** A numeric array of `n` tuples: the ghost array, or a candidate scalar. */
function keep(
  r: LegacyReader,
  out: Sections,
  a: { assoc: Assoc; name: string; type: DType; components: number; n: number; what: string },
): void {
  if (a.name === GHOST_ARRAY && a.components === 1) out.ghost[a.assoc] = r.values(a.type, a.n, a.what);
  else
    out.arrays.push({
      name: a.name,
      association: a.assoc,
      ...(a.components > 1 ? { components: a.components } : {}),
      read: r.values(a.type, a.n * a.components, a.what),
    });
}

function isNumeric(t: VtkType): t is DType {
  return t !== 'bit' && t !== 'string' && t !== 'variant';
}

/** A FIELD block: in POINT_DATA / CELL_DATA its arrays of `n` tuples are candidates; dataset-level ones are skipped. */
function field(r: LegacyReader, assoc: Assoc | undefined, n: number, out: Sections): void {
  const s = r.s;
  s.token(); // the field's name
  const narrays = s.count('the FIELD array count');
  for (let a = 0; a < narrays; a++) {
    const rawName = s.token();
    if (rawName === '') s.fail(`the file ends after ${a} of ${narrays} FIELD arrays`);
    if (rawName.toUpperCase() === 'NULL_ARRAY') continue;
    const name = decodeName(rawName);
    const ncomp = s.count(`the component count of FIELD array '${name}'`);
    const ntuples = s.count(`the tuple count of FIELD array '${name}'`);
    const type = r.type(s.token(), `FIELD array '${name}'`);
    const what = `FIELD array '${name}'`;
    if (assoc && ntuples === n && ncomp >= 1 && isNumeric(type)) {
      keep(r, out, { assoc, name, type, components: ncomp, n, what });
    } else {
      if (assoc && ntuples !== n) {
        out.warnings.push(
          `FIELD array '${name}' has ${ntuples} tuples, not the ${n} of its ${assoc === 'point' ? 'POINT_DATA' : 'CELL_DATA'}; ignored`,
        );
      }
      r.skip(type, ncomp * ntuples, what);
    }
    r.metadata();
  }
}

/** Points and cells of a structured dataset (gridCells: voxels where axis-aligned). */
function structuredMesh(dataset: Dataset, g: Geometry, fail: (m: string) => never, fileBytes: number) {
  if (!g.dims) fail(`DATASET ${dataset} has no DIMENSIONS (truncated?)`);
  const dims = g.dims;
  const npts = gridPointCount(dims);
  // Sections may come in any order: DIMENSIONS after the coordinates is checked here.
  if (dataset === 'STRUCTURED_GRID') {
    if (!g.points) fail('DATASET STRUCTURED_GRID has no POINTS section (truncated?)');
    if (g.points.length / 3 !== npts)
      fail(`POINTS has ${g.points.length / 3} points, but DIMENSIONS ${dims.join(' x ')} make ${npts}`);
  }
  if (dataset === 'RECTILINEAR_GRID') {
    for (let i = 0; i < 3; i++) {
      const a = g.axes[i];
      if (!a) fail(`DATASET RECTILINEAR_GRID has no ${'XYZ'[i]}_COORDINATES section (truncated?)`);
      if (a.length !== dims[i])
        fail(`${'XYZ'[i]}_COORDINATES has ${a.length} values, but DIMENSIONS has ${dims[i]} in ${'xyz'[i]}`);
    }
  }
  checkGridSize(dims, fileBytes, `DIMENSIONS ${dims.join(' x ')}`, fail);
  const voxels = dataset !== 'STRUCTURED_GRID';
  const cells = gridCells(dims, voxels, `DATASET ${dataset}`);
  const points =
    dataset === 'STRUCTURED_POINTS'
      ? imagePoints(dims, g.origin, g.spacing)
      : dataset === 'RECTILINEAR_GRID'
        ? rectilinearPoints(g.axes[0]!, g.axes[1]!, g.axes[2]!)
        : g.points!;
  return { points, ...cells };
}

export function parseLegacyVtk(bytes: Uint8Array): ParsedMesh {
  const s: TextScanner = new TextScanner(bytes, 'VTK');
  let read: Sections & { r: LegacyReader; dataset: Dataset; g: Geometry };
  try {
    read = readSections(s);
  } catch (e) {
    throw truncation(e, s);
  }
  return datasetMesh(s, read, bytes.length);
}

/** Reads the header and every section, checking counts as they come. */
function readSections(s: TextScanner): Sections & { r: LegacyReader; dataset: Dataset; g: Geometry } {
  const { reader: r, dataset, warnings } = readHeader(s);
  const g: Geometry = { origin: [0, 0, 0], spacing: [1, 1, 1], axes: [undefined, undefined, undefined] };
  const out: Sections = { arrays: [], ghost: {}, declared: {}, warnings };
  const nPoints = () => (g.dims ? gridPointCount(g.dims) : g.points ? g.points.length / 3 : undefined);
  const nCells = () => (g.dims ? gridCellCount(g.dims) : g.offsets ? g.offsets.length - 1 : undefined);
  let section: Assoc | undefined;
  for (;;) {
    const key = s.token();
    if (key === '') break;
    const k = key.toUpperCase();
    if (section === undefined && geometryKeyword(k, dataset, g, r)) continue;
    if (section === undefined && k === 'FIELD') {
      field(r, undefined, 0, out);
      continue;
    }
    if (k === 'POINT_DATA' || k === 'CELL_DATA') {
      section = k === 'POINT_DATA' ? 'point' : 'cell';
      const n = s.count(`the ${k} count`);
      // Checked here too (not only at the end) so a wrong count fails before reading data.
      const have = section === 'point' ? nPoints() : nCells();
      if (have !== undefined && n !== have) {
        s.fail(
          section === 'point'
            ? `POINT_DATA declares ${n} values, but POINTS has ${have} points`
            : `CELL_DATA declares ${n} values, but CELLS has ${have} cells`,
        );
      }
      out.declared[section] = n;
      continue;
    }
    if (section === undefined) {
      unknownKeyword(s, key, '');
    } else {
      attribute(k, section, out.declared[section]!, r, out);
    }
  }
  return { ...out, r, dataset, g };
}

/** The mesh of what was read: cells and points of the dataset, counts cross-checked, hidden cells. */
function datasetMesh(
  s: TextScanner,
  read: Sections & { r: LegacyReader; dataset: Dataset; g: Geometry },
  fileBytes: number,
): ParsedMesh {
  const { r, dataset, g } = read;
  const fail = (m: string): never => s.fail(m);
  let mesh: Pick<ParsedMesh, 'points' | 'cellTypes' | 'offsets' | 'connectivity' | 'badId' | 'polyhedra'>;
  if (dataset !== 'UNSTRUCTURED_GRID') {
    mesh = structuredMesh(dataset, g, fail, fileBytes);
  } else {
    if (!g.points) s.fail('the file has no POINTS section (truncated?)');
    if (!g.offsets || !g.connectivity) s.fail('the file has no CELLS section (truncated?)');
    if (!g.cellTypes) s.fail('the file has no CELL_TYPES section (truncated?)');
    if (g.cellTypes.length !== g.offsets.length - 1)
      s.fail(`CELL_TYPES lists ${g.cellTypes.length} cells, but CELLS has ${g.offsets.length - 1}`);
    const poly = g.cellTypes.includes(42)
      ? splitPolyhedra({ offsets: g.offsets, connectivity: g.connectivity, cellTypes: g.cellTypes, badId: g.badId }, fail)
      : undefined;
    mesh = {
      points: g.points,
      cellTypes: g.cellTypes,
      ...(poly ?? { offsets: g.offsets, connectivity: g.connectivity, badId: g.badId }),
    };
  }
  const npoints = mesh.points.length / 3;
  const ncells = mesh.cellTypes.length;
  if (read.declared.point !== undefined && read.declared.point !== npoints)
    fail(`POINT_DATA declares ${read.declared.point} values, but POINTS has ${npoints} points`);
  if (read.declared.cell !== undefined && read.declared.cell !== ncells)
    fail(`CELL_DATA declares ${read.declared.cell} values, but CELLS has ${ncells} cells`);
  const hiddenCells = hiddenGridCells(mesh, read.ghost.cell?.(), read.ghost.point?.());
  return {
    format: r.binary ? 'vtk-binary' : 'vtk-ascii',
    ...mesh,
    ...(hiddenCells ? { hiddenCells } : {}),
    arrays: read.arrays,
    warnings: read.warnings,
    conversions: [],
  };
}
