/**
 * Legacy VTK `DATASET UNSTRUCTURED_GRID`, ASCII or BINARY (big-endian), file versions 2.0 to
 * 5.1, read the way vtkUnstructuredGridReader reads it:
 * - POINTS of any numeric type; CELLS either with inline counts (up to 4.2) or, from 5.1,
 *   as OFFSETS and CONNECTIVITY arrays of int32 or int64; CELL_TYPES.
 * - POINT_DATA / CELL_DATA: one-component SCALARS and one-component FIELD arrays become
 *   candidate scalars; VECTORS, NORMALS, TENSORS, COLOR_SCALARS, LOOKUP_TABLE,
 *   TEXTURE_COORDINATES, ids and the rest are skipped by their exact binary size.
 * - METADATA blocks after arrays (5.1) are skipped. Names are %XX-decoded as VTK does.
 * Binary blocks are decoded only for the scalar chosen; counts are checked against the
 * bytes present before anything is allocated.
 */
import { ZSweepError } from '../core/errors';
import { decodeArray, decodeFloat64, decodeIds, DTYPE_SIZE } from './binary';
import type { BadId, DType } from './binary';
import { checkCellTypeValue } from './celltypes';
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

class LegacyReader {
  readonly s: TextScanner;
  readonly binary: boolean;

  constructor(s: TextScanner, binary: boolean) {
    this.s = s;
    this.binary = binary;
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
        s.fail(`${what}: ${count} ${type} values need ${size} bytes, but only ${s.remaining} bytes remain (truncated file or wrong count?)`);
      }
    } else {
      if (type === 'string') s.restOfLine();
      if (count > 0 && count * 2 - 1 > s.remaining) {
        s.fail(`${what}: ${count} values need at least ${count * 2 - 1} bytes of text, but only ${s.remaining} bytes remain (truncated file or wrong count?)`);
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
        for (let i = 0; i < 2 * count; i++) if (s.token() === '') s.fail(`${what}: the file ends after ${i >> 1} of ${count} values`);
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

  points(type: VtkType, count: number): Float64Array {
    const s: TextScanner = this.s;
    const what = 'POINTS';
    if (type === 'bit' || type === 'string' || type === 'variant') s.fail(`POINTS of type ${type} are not supported`);
    this.begin(type, count, what);
    if (this.binary) {
      const out = decodeFloat64(s.b, s.pos, count, type, false);
      s.pos += count * DTYPE_SIZE[type];
      return out;
    }
    const out = new Float64Array(count);
    for (let i = 0; i < count; i++) out[i] = s.number(`coordinate ${'xyz'[i % 3]} of point ${Math.floor(i / 3)}`);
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

export function parseLegacyVtk(bytes: Uint8Array): ParsedMesh {
  const s: TextScanner = new TextScanner(bytes, 'VTK');
  const first = s.restOfLine();
  const m = /^# vtk DataFile Version\s+([0-9]+(?:\.[0-9]+)?)/i.exec(first);
  if (!m) {
    throw new ZSweepError('PARSE_ERROR', `VTK line 1: not a legacy VTK file: expected "# vtk DataFile Version x.x", found ${showToken(first)}`);
  }
  const version = Number(m[1]);
  const warnings: string[] = [];
  if (version > 5.1) warnings.push(`VTK file version ${m[1]} is newer than 5.1; read as 5.1`);
  s.restOfLine(); // title
  const mode = s.token().toUpperCase();
  if (mode !== 'ASCII' && mode !== 'BINARY') s.fail(`expected ASCII or BINARY, found '${mode.slice(0, 40)}'`);
  const binary = mode === 'BINARY';
  const r = new LegacyReader(s, binary);

  const kw = s.token();
  if (kw.toUpperCase() !== 'DATASET') {
    if (kw === '') s.fail('unexpected end of file, expected DATASET');
    s.fail(`expected DATASET, found '${kw.slice(0, 40)}'`);
  }
  const dataset = s.token().toUpperCase();
  if (dataset !== 'UNSTRUCTURED_GRID') {
    throw new ZSweepError('UNSUPPORTED_FORMAT', `VTK ${s.where()}: DATASET ${dataset} is not supported; zsweep reads UNSTRUCTURED_GRID`);
  }

  let points: Float64Array | undefined;
  let offsets: Uint32Array | undefined;
  let connectivity: Uint32Array | undefined;
  let badId: BadId | undefined;
  let cellTypes: Uint8Array | undefined;
  const arrays: ScalarArrayInfo[] = [];
  let section: 'point' | 'cell' | undefined;
  let sectionCount = 0;
  const declared: { point?: number; cell?: number } = {};

  const skipField = (assoc: 'point' | 'cell' | undefined, n: number) => {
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
      if (assoc && ncomp === 1 && ntuples === n && type !== 'bit' && type !== 'string' && type !== 'variant') {
        arrays.push({ name, association: assoc, read: r.values(type, ntuples, what) });
      } else {
        if (assoc && ncomp === 1 && ntuples !== n) {
          warnings.push(`FIELD array '${name}' has ${ntuples} tuples, not the ${n} of its ${assoc === 'point' ? 'POINT_DATA' : 'CELL_DATA'}; ignored`);
        }
        r.skip(type, ncomp * ntuples, what);
      }
      r.metadata();
    }
  };

  for (;;) {
    const key = s.token();
    if (key === '') break;
    const k = key.toUpperCase();
    if (section === undefined) {
      if (k === 'POINTS') {
        const n = s.count('the point count');
        const type = r.type(s.token(), 'POINTS');
        points = r.points(type, n * 3);
        r.metadata();
        continue;
      }
      if (k === 'CELLS') {
        const a = s.count('the CELLS count');
        const b = s.count('the CELLS size');
        // 5.1 writes OFFSETS and CONNECTIVITY arrays; older files counts inline.
        const newStyle = s.peekToken().toUpperCase() === 'OFFSETS';
        if (newStyle) {
          s.token();
          const otype = r.type(s.token(), 'OFFSETS');
          const off = r.ids(otype, a, 'OFFSETS');
          r.metadata();
          const ck = s.token();
          if (ck.toUpperCase() !== 'CONNECTIVITY') s.fail(`expected CONNECTIVITY after OFFSETS, found '${ck.slice(0, 40)}'`);
          const ctype = r.type(s.token(), 'CONNECTIVITY');
          const conn = r.ids(ctype, b, 'CONNECTIVITY');
          r.metadata();
          if (off.bad) s.fail(`OFFSETS value ${off.bad.position} is ${off.bad.value}`);
          if (a === 0) {
            offsets = new Uint32Array(1);
          } else {
            offsets = off.ids;
            if (offsets[0] !== 0) s.fail(`OFFSETS must start at 0, found ${offsets[0]}`);
            for (let c = 1; c < a; c++) {
              if (offsets[c] < offsets[c - 1]) s.fail(`OFFSETS decrease at cell ${c - 1} (${offsets[c - 1]} then ${offsets[c]})`);
            }
            if (offsets[a - 1] !== b) s.fail(`the last OFFSETS value is ${offsets[a - 1]}, but CONNECTIVITY has ${b} ids`);
          }
          connectivity = conn.ids;
          badId = conn.bad;
        } else {
          const c = r.inlineCells(a, b);
          offsets = c.offsets;
          connectivity = c.connectivity;
          badId = c.bad;
          r.metadata();
        }
        continue;
      }
      if (k === 'CELL_TYPES') {
        const n = s.count('the CELL_TYPES count');
        if (offsets && n !== offsets.length - 1) s.fail(`CELL_TYPES declares ${n} cells, but CELLS has ${offsets.length - 1}`);
        const { ids, bad } = r.ids('int32', n, 'CELL_TYPES');
        if (bad) checkCellTypeValue(bad.position, bad.value);
        cellTypes = new Uint8Array(n);
        for (let c = 0; c < n; c++) {
          checkCellTypeValue(c, ids[c]);
          cellTypes[c] = ids[c];
        }
        r.metadata();
        continue;
      }
      if (k === 'FIELD') {
        skipField(undefined, 0);
        continue;
      }
    }
    if (k === 'POINT_DATA' || k === 'CELL_DATA') {
      section = k === 'POINT_DATA' ? 'point' : 'cell';
      sectionCount = s.count(`the ${k} count`);
      // Checked here too (not only at the end) so a wrong count fails before reading data.
      if (section === 'point' && points && sectionCount !== points.length / 3) {
        s.fail(`POINT_DATA declares ${sectionCount} values, but POINTS has ${points.length / 3} points`);
      }
      if (section === 'cell' && offsets && sectionCount !== offsets.length - 1) {
        s.fail(`CELL_DATA declares ${sectionCount} values, but CELLS has ${offsets.length - 1} cells`);
      }
      declared[section] = sectionCount;
      continue;
    }
    if (section === undefined) s.fail(`unknown keyword '${key.slice(0, 40)}'`);
    const n = sectionCount;
    const where = section === 'point' ? 'POINT_DATA' : 'CELL_DATA';
    switch (k) {
      case 'SCALARS': {
        const name = decodeName(s.token());
        const type = r.type(s.token(), `SCALARS '${name}'`);
        let t = s.token();
        let ncomp = 1;
        if (t.toUpperCase() !== 'LOOKUP_TABLE') {
          ncomp = Number(t);
          if (!Number.isInteger(ncomp) || ncomp < 1 || ncomp > 4) s.fail(`SCALARS '${name}': expected a component count (1-4) or LOOKUP_TABLE, found '${t.slice(0, 40)}'`);
          t = s.token();
        }
        if (t.toUpperCase() !== 'LOOKUP_TABLE') s.fail(`SCALARS '${name}' must be followed by LOOKUP_TABLE, found '${t.slice(0, 40)}'`);
        s.token(); // table name
        const what = `${where} SCALARS '${name}'`;
        if (ncomp === 1 && type !== 'bit' && type !== 'string' && type !== 'variant') {
          arrays.push({ name, association: section, read: r.values(type, n, what) });
        } else {
          r.skip(type, n * ncomp, what);
        }
        r.metadata();
        break;
      }
      case 'COLOR_SCALARS': {
        const name = decodeName(s.token());
        const nv = s.count(`the value count of COLOR_SCALARS '${name}'`);
        r.skip(binary ? 'uint8' : 'float32', n * nv, `COLOR_SCALARS '${name}'`);
        r.metadata();
        break;
      }
      case 'LOOKUP_TABLE': {
        const name = s.token();
        const size = s.count(`the size of LOOKUP_TABLE '${name}'`);
        r.skip(binary ? 'uint8' : 'float32', size * 4, `LOOKUP_TABLE '${name}'`);
        break;
      }
      case 'VECTORS':
      case 'NORMALS':
      case 'TENSORS':
      case 'TENSORS6': {
        const name = decodeName(s.token());
        const type = r.type(s.token(), `${k} '${name}'`);
        const per = k === 'TENSORS' ? 9 : k === 'TENSORS6' ? 6 : 3;
        r.skip(type, n * per, `${where} ${k} '${name}'`);
        r.metadata();
        break;
      }
      case 'TEXTURE_COORDINATES': {
        const name = decodeName(s.token());
        const dim = s.count(`the dimension of TEXTURE_COORDINATES '${name}'`);
        const type = r.type(s.token(), `TEXTURE_COORDINATES '${name}'`);
        r.skip(type, n * dim, `TEXTURE_COORDINATES '${name}'`);
        r.metadata();
        break;
      }
      case 'GLOBAL_IDS':
      case 'PEDIGREE_IDS':
      case 'EDGE_FLAGS': {
        const name = decodeName(s.token());
        const type = r.type(s.token(), `${k} '${name}'`);
        r.skip(type, n, `${k} '${name}'`);
        r.metadata();
        break;
      }
      case 'FIELD':
        skipField(section, n);
        break;
      default:
        s.fail(`unknown keyword '${key.slice(0, 40)}' in ${where}`);
    }
  }

  if (!points) s.fail('the file has no POINTS section (truncated?)');
  if (!offsets || !connectivity) s.fail('the file has no CELLS section (truncated?)');
  if (!cellTypes) s.fail('the file has no CELL_TYPES section (truncated?)');
  const npoints = points.length / 3;
  const ncells = offsets.length - 1;
  if (cellTypes.length !== ncells) {
    s.fail(`CELL_TYPES lists ${cellTypes.length} cells, but CELLS has ${ncells}`);
  }
  if (declared.point !== undefined && declared.point !== npoints) {
    s.fail(`POINT_DATA declares ${declared.point} values, but POINTS has ${npoints} points`);
  }
  if (declared.cell !== undefined && declared.cell !== ncells) {
    s.fail(`CELL_DATA declares ${declared.cell} values, but CELLS has ${ncells} cells`);
  }
  return {
    format: binary ? 'vtk-binary' : 'vtk-ascii',
    points,
    cellTypes,
    offsets,
    connectivity,
    badId,
    arrays,
    warnings,
    conversions: [],
  };
}
