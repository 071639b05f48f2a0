/**
 * VTK XML UnstructuredGrid (.vtu): DataArrays in ascii, binary (base64) or appended (raw or
 * base64) form; UInt32 or UInt64 headers (header_type); zlib compression
 * (compressor="vtkZLibDataCompressor", inflated with fflate) with VTK's block header
 * [nblocks, blockSize, lastBlockSize, compressedSize...]; either byte_order. Several Pieces
 * are merged. Only the arrays needed are decoded; sizes are checked before allocating.
 */
import { unzlibSync } from 'fflate';
import { ZSweepError } from '../core/errors';
import { decodeArray, decodeFloat64, decodeIds, DTYPE_SIZE } from './binary';
import type { BadId, DType } from './binary';
import { checkCellTypeValue } from './celltypes';
import type { NumArray, ParsedMesh, ScalarArrayInfo } from './mesh';
import { showToken, TextScanner } from './text';
import { lineOf, parseXml } from './xml';
import type { XmlElement } from './xml';

const TYPES: Record<string, DType> = {
  Int8: 'int8',
  UInt8: 'uint8',
  Int16: 'int16',
  UInt16: 'uint16',
  Int32: 'int32',
  UInt32: 'uint32',
  Int64: 'int64',
  UInt64: 'uint64',
  Float32: 'float32',
  Float64: 'float64',
};

/** zlib cannot expand data more than about 1032:1; a header claiming more is corrupt. */
const MAX_ZLIB_RATIO = 1032;

const B64 = new Int16Array(256).fill(-1);
'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/'.split('').forEach((c, i) => (B64[c.charCodeAt(0)] = i));
B64[45] = 62; // '-' and '_' of the URL-safe alphabet, harmless to accept
B64[95] = 63;

/**
 * Decodes base64 text on demand, skipping whitespace. A padded quad ends one stream and the
 * next quad starts another: VTK writes a compressed array's header and data as two streams.
 */
class Base64Reader {
  private pos: number;
  private pending: number[] = [];

  constructor(
    private readonly b: Uint8Array,
    start: number,
    private readonly end: number,
    private readonly what: () => string,
  ) {
    this.pos = start;
  }

  /** Upper bound of the bytes still decodable. */
  available(): number {
    return Math.floor(((this.end - this.pos) * 3) / 4) + this.pending.length;
  }

  read(count: number): Uint8Array {
    if (count > this.available()) {
      throw new ZSweepError('PARSE_ERROR', `VTU ${this.what()}: needs ${count} more bytes, but the base64 text holds at most ${this.available()} (truncated or wrong count?)`);
    }
    const out = new Uint8Array(count);
    let w = 0;
    while (w < count && this.pending.length) out[w++] = this.pending.shift()!;
    const b = this.b;
    const end = this.end;
    let p = this.pos;
    const q = [0, 0, 0, 0];
    while (w < count) {
      let k = 0;
      let pad = 0;
      while (k < 4) {
        if (p >= end) {
          throw new ZSweepError('PARSE_ERROR', `VTU ${this.what()}: the base64 text ends after ${w} of ${count} bytes`);
        }
        const c = b[p++];
        if (c === 32 || c === 10 || c === 13 || c === 9) continue;
        if (c === 61 /* = */) {
          if (k < 2) this.bad(c, p - 1);
          pad++;
          q[k++] = 0;
          continue;
        }
        if (pad > 0) this.bad(c, p - 1);
        const v = B64[c];
        if (v < 0) this.bad(c, p - 1);
        q[k++] = v;
      }
      const v = (q[0] << 18) | (q[1] << 12) | (q[2] << 6) | q[3];
      const nb = 3 - pad;
      for (let i = 0; i < nb; i++) {
        const byte = (v >>> (16 - 8 * i)) & 255;
        if (w < count) out[w++] = byte;
        else this.pending.push(byte);
      }
    }
    this.pos = p;
    return out;
  }

  private bad(c: number, at: number): never {
    throw new ZSweepError('PARSE_ERROR', `VTU line ${lineOf(this.b, at)}: ${this.what()}: invalid base64 character ${showToken(String.fromCharCode(c))}`);
  }
}

interface FileInfo {
  b: Uint8Array;
  little: boolean;
  headerSize: 4 | 8;
  compressed: boolean;
  compressor?: string;
  appendedStart?: number;
  appendedEncoding?: string;
}

function header(bytes: Uint8Array, off: number, f: FileInfo, i: number): number {
  const dv = new DataView(bytes.buffer, bytes.byteOffset + off + i * f.headerSize, f.headerSize);
  if (f.headerSize === 4) return dv.getUint32(0, f.little);
  const lo = dv.getUint32(f.little ? 0 : 4, f.little);
  const hi = dv.getUint32(f.little ? 4 : 0, f.little);
  if (hi >= 2 ** 21) return Infinity; // beyond 2^53: nothing real
  return hi * 4294967296 + lo;
}

/** A source of bytes for one array's binary form: raw appended bytes or base64 text. */
interface ByteSource {
  read(count: number): Uint8Array;
  available(): number;
}

class RawSource implements ByteSource {
  constructor(
    private readonly b: Uint8Array,
    private pos: number,
    private readonly what: () => string,
  ) {}
  available(): number {
    return this.b.length - this.pos;
  }
  read(count: number): Uint8Array {
    if (count > this.available()) {
      throw new ZSweepError('PARSE_ERROR', `VTU ${this.what()}: needs ${count} more bytes of appended data, but only ${Math.max(0, this.available())} remain (truncated or wrong count?)`);
    }
    const out = this.b.subarray(this.pos, this.pos + count);
    this.pos += count;
    return out;
  }
}

class VtuReader {
  constructor(private readonly f: FileInfo) {}

  private fail(el: XmlElement, msg: string): never {
    throw new ZSweepError('PARSE_ERROR', `VTU line ${lineOf(this.f.b, el.start)}: ${msg}`);
  }

  describe(el: XmlElement): string {
    return `DataArray '${el.attrs.Name ?? '(unnamed)'}'`;
  }

  dtype(el: XmlElement): DType {
    const t = el.attrs.type;
    const d = t === undefined ? undefined : TYPES[t];
    if (!d) {
      if (t === 'String' || t === 'Bit') {
        throw new ZSweepError('UNSUPPORTED_FORMAT', `VTU line ${lineOf(this.f.b, el.start)}: ${this.describe(el)} of type ${t} cannot be read as numbers`);
      }
      this.fail(el, `${this.describe(el)} has ${t === undefined ? 'no type' : `an unknown type '${t}'`}`);
    }
    return d;
  }

  components(el: XmlElement): number {
    const c = el.attrs.NumberOfComponents;
    if (c === undefined) return 1;
    const n = Number(c);
    if (!Number.isInteger(n) || n < 1) this.fail(el, `${this.describe(el)} has NumberOfComponents="${c}"`);
    return n;
  }

  /** The bytes of `count` values of `type`, in the file's byte order. */
  private binaryBytes(el: XmlElement, count: number, type: DType): Uint8Array {
    const f = this.f;
    const what = () => `${this.describe(el)} (line ${lineOf(f.b, el.start)})`;
    const format = el.attrs.format;
    let src: ByteSource;
    if (format === 'binary') {
      src = new Base64Reader(f.b, el.textStart, el.textEnd, what);
    } else {
      if (f.appendedStart === undefined) this.fail(el, `${this.describe(el)} is format="appended" but the file has no <AppendedData>`);
      const off = Number(el.attrs.offset);
      if (!Number.isInteger(off) || off < 0) this.fail(el, `${this.describe(el)} has a bad offset "${el.attrs.offset}"`);
      const at = f.appendedStart + off;
      if (at > f.b.length) this.fail(el, `${this.describe(el)}: offset ${off} lies past the end of the file`);
      if (f.appendedEncoding === 'raw') src = new RawSource(f.b, at, what);
      else if (f.appendedEncoding === 'base64') {
        let end = f.b.indexOf(60 /* < */, at);
        if (end < 0) end = f.b.length;
        src = new Base64Reader(f.b, at, end, what);
      } else {
        throw new ZSweepError('UNSUPPORTED_FORMAT', `VTU: AppendedData encoding "${f.appendedEncoding}" is not supported (raw or base64)`);
      }
    }
    const need = count * DTYPE_SIZE[type];
    const hs = f.headerSize;
    if (!f.compressed) {
      const h = src.read(hs);
      const nbytes = header(h, 0, f, 0);
      if (nbytes !== need) {
        throw new ZSweepError('PARSE_ERROR', `VTU ${what()}: its header says ${nbytes} bytes, but ${count} ${el.attrs.type} values need ${need}`);
      }
      return src.read(need);
    }
    const h3 = src.read(3 * hs);
    const nblocks = header(h3, 0, f, 0);
    const blockSize = header(h3, 0, f, 1);
    const lastSize = header(h3, 0, f, 2);
    if (nblocks * hs > src.available()) {
      throw new ZSweepError('PARSE_ERROR', `VTU ${what()}: its compression header lists ${nblocks} blocks, more than the data can hold`);
    }
    const total = nblocks === 0 ? 0 : (nblocks - 1) * blockSize + (lastSize === 0 ? blockSize : lastSize);
    if (total !== need || (nblocks > 0 && lastSize > blockSize)) {
      throw new ZSweepError('PARSE_ERROR', `VTU ${what()}: its compression header gives ${total} bytes (${nblocks} blocks of ${blockSize}, last ${lastSize}), but ${count} ${el.attrs.type} values need ${need}`);
    }
    const hc = src.read(nblocks * hs);
    const csizes: number[] = [];
    let csum = 0;
    for (let i = 0; i < nblocks; i++) {
      csizes.push(header(hc, 0, f, i));
      csum += csizes[i];
    }
    if (csum > src.available()) {
      throw new ZSweepError('PARSE_ERROR', `VTU ${what()}: its ${nblocks} compressed blocks total ${csum} bytes, but only ${src.available()} remain (truncated?)`);
    }
    if (need > csum * MAX_ZLIB_RATIO + 64 * nblocks) {
      throw new ZSweepError('PARSE_ERROR', `VTU ${what()}: ${csum} compressed bytes cannot inflate to the ${need} bytes declared`);
    }
    const out = new Uint8Array(need);
    const scratch = new Uint8Array(Math.min(blockSize, need) + 1); // one block: blockSize may exceed the data
    let w = 0;
    for (let i = 0; i < nblocks; i++) {
      const expect = i === nblocks - 1 ? need - w : blockSize;
      const block = src.read(csizes[i]);
      let got: Uint8Array;
      try {
        got = unzlibSync(block, { out: scratch });
      } catch (e) {
        throw new ZSweepError('PARSE_ERROR', `VTU ${what()}: zlib block ${i} of ${nblocks} is corrupt (${(e as Error).message})`);
      }
      if (got.length !== expect) {
        throw new ZSweepError('PARSE_ERROR', `VTU ${what()}: zlib block ${i} of ${nblocks} inflates to ${got.length > blockSize ? `more than ${blockSize}` : got.length} bytes, expected ${expect}`);
      }
      out.set(got, w);
      w += expect;
    }
    return out;
  }

  private asciiValues(el: XmlElement, count: number, what: string): Float64Array {
    const b = this.f.b;
    const text = b.subarray(0, el.textEnd);
    const s: TextScanner = new TextScanner(text, 'VTU', el.textStart, lineOf(b, el.textStart));
    if (count > 0 && count * 2 - 1 > el.textEnd - el.textStart) {
      s.fail(`${what}: ${count} values need at least ${count * 2 - 1} bytes of text, but the element holds ${el.textEnd - el.textStart} (wrong count?)`);
    }
    const out = new Float64Array(count);
    for (let i = 0; i < count; i++) out[i] = s.number(`value ${i} of ${count} of ${what}`);
    s.skipWs();
    if (!s.atEnd()) s.fail(`${what} holds more than the ${count} values expected`);
    return out;
  }

  private format(el: XmlElement): string {
    const fmt = el.attrs.format ?? 'ascii';
    if (fmt !== 'ascii' && fmt !== 'binary' && fmt !== 'appended') this.fail(el, `${this.describe(el)} has an unknown format "${fmt}"`);
    if (fmt !== 'ascii' && this.f.compressor && !this.f.compressed) {
      throw new ZSweepError('UNSUPPORTED_FORMAT', `VTU: compressor "${this.f.compressor}" is not supported; zsweep reads vtkZLibDataCompressor`);
    }
    return fmt;
  }

  /** All values of a numeric array, in their natural typed array (ascii: Float64Array). */
  values(el: XmlElement, count: number): NumArray {
    const type = this.dtype(el);
    if (this.format(el) === 'ascii') return this.asciiValues(el, count, this.describe(el));
    return decodeArray(this.binaryBytes(el, count, type), 0, count, type, this.f.little);
  }

  points(el: XmlElement, count: number): Float64Array {
    const type = this.dtype(el);
    if (this.format(el) === 'ascii') return this.asciiValues(el, count, 'Points');
    return decodeFloat64(this.binaryBytes(el, count, type), 0, count, type, this.f.little);
  }

  ids(el: XmlElement, count: number): { ids: Uint32Array; bad?: BadId } {
    const type = this.dtype(el);
    if (type === 'float32' || type === 'float64') this.fail(el, `${this.describe(el)} must have an integer type, not ${el.attrs.type}`);
    if (this.format(el) === 'ascii') {
      const v = this.asciiValues(el, count, this.describe(el));
      const ids = new Uint32Array(count);
      let bad: BadId | undefined;
      for (let i = 0; i < count; i++) {
        if (!Number.isInteger(v[i])) this.fail(el, `${this.describe(el)}: value ${i} is ${v[i]}, not an integer`);
        if (v[i] >= 0 && v[i] <= 0xfffffffe) ids[i] = v[i];
        else {
          ids[i] = 0xffffffff;
          bad ??= { position: i, value: v[i] };
        }
      }
      return { ids, bad };
    }
    return decodeIds(this.binaryBytes(el, count, type), 0, count, type, this.f.little);
  }
}

interface Piece {
  points: Float64Array;
  offsets: Uint32Array;
  connectivity: Uint32Array;
  badId?: BadId;
  cellTypes: Uint8Array;
  arrays: ScalarArrayInfo[];
}

function child(el: XmlElement, name: string): XmlElement | undefined {
  return el.children.find((c) => c.name === name);
}

function count(el: XmlElement, attr: string, f: FileInfo): number {
  const v = el.attrs[attr];
  const n = Number(v);
  if (v === undefined || !Number.isInteger(n) || n < 0) {
    throw new ZSweepError('PARSE_ERROR', `VTU line ${lineOf(f.b, el.start)}: <${el.name}> needs a non-negative integer ${attr}, found ${v === undefined ? 'none' : `"${v}"`}`);
  }
  if (n > 0xffffffff) {
    throw new ZSweepError('PARSE_ERROR', `VTU line ${lineOf(f.b, el.start)}: ${attr}="${v}" is more than zsweep supports (2^32 - 1)`);
  }
  return n;
}

function readPiece(piece: XmlElement, r: VtuReader, f: FileInfo): Piece {
  const np = count(piece, 'NumberOfPoints', f);
  const nc = count(piece, 'NumberOfCells', f);
  const where = (el: XmlElement) => `VTU line ${lineOf(f.b, el.start)}`;
  const pointsEl = child(piece, 'Points');
  const pa = pointsEl && child(pointsEl, 'DataArray');
  if (!pa) throw new ZSweepError('PARSE_ERROR', `${where(piece)}: <Piece> has no <Points> DataArray`);
  if (r.components(pa) !== 3) throw new ZSweepError('PARSE_ERROR', `${where(pa)}: Points must have 3 components, found ${r.components(pa)}`);
  const points = r.points(pa, np * 3);

  const cellsEl = child(piece, 'Cells');
  const byName = (n: string) => cellsEl?.children.find((c) => c.name === 'DataArray' && c.attrs.Name === n);
  const connEl = byName('connectivity');
  const offEl = byName('offsets');
  const typesEl = byName('types');
  let offsets: Uint32Array = new Uint32Array(1);
  let connectivity: Uint32Array = new Uint32Array(0);
  let badId: BadId | undefined;
  let cellTypes: Uint8Array = new Uint8Array(0);
  if (nc > 0 || connEl) {
    if (!connEl || !offEl || !typesEl) {
      throw new ZSweepError('PARSE_ERROR', `${where(cellsEl ?? piece)}: <Cells> needs DataArrays named connectivity, offsets and types`);
    }
    const off = r.ids(offEl, nc);
    if (off.bad) throw new ZSweepError('PARSE_ERROR', `${where(offEl)}: offsets value ${off.bad.position} is ${off.bad.value}`);
    offsets = new Uint32Array(nc + 1);
    offsets.set(off.ids, 1);
    for (let c = 0; c < nc; c++) {
      if (offsets[c + 1] < offsets[c]) throw new ZSweepError('PARSE_ERROR', `${where(offEl)}: offsets decrease at cell ${c} (${offsets[c]} then ${offsets[c + 1]})`);
    }
    const conn = r.ids(connEl, offsets[nc]);
    connectivity = conn.ids;
    badId = conn.bad;
    const types = r.values(typesEl, nc);
    cellTypes = new Uint8Array(nc);
    for (let c = 0; c < nc; c++) {
      checkCellTypeValue(c, types[c]);
      cellTypes[c] = types[c];
    }
  }

  const arrays: ScalarArrayInfo[] = [];
  for (const [tag, association, n] of [['PointData', 'point', np], ['CellData', 'cell', nc]] as const) {
    const sec = child(piece, tag);
    if (!sec) continue;
    sec.children.forEach((el, i) => {
      if (el.name !== 'DataArray') return;
      if (r.components(el) !== 1) return;
      const t = el.attrs.type;
      if (t === 'String' || t === 'Bit') return; // not a scalar
      r.dtype(el); // throws on a missing or unknown type
      const name = el.attrs.Name ?? `${tag} array ${i}`;
      arrays.push({ name, association, read: () => r.values(el, n) });
    });
  }
  return { points, offsets, connectivity, badId, cellTypes, arrays };
}

function mergePieces(pieces: Piece[]): Piece {
  if (pieces.length === 1) return pieces[0];
  let np = 0;
  let nc = 0;
  let nconn = 0;
  for (const p of pieces) {
    np += p.points.length / 3;
    nc += p.cellTypes.length;
    nconn += p.connectivity.length;
  }
  const points = new Float64Array(np * 3);
  const offsets = new Uint32Array(nc + 1);
  const connectivity = new Uint32Array(nconn);
  const cellTypes = new Uint8Array(nc);
  let badId: BadId | undefined;
  let po = 0;
  let co = 0;
  let wo = 0;
  for (const p of pieces) {
    points.set(p.points, po * 3);
    cellTypes.set(p.cellTypes, co);
    for (let c = 0; c < p.cellTypes.length; c++) offsets[co + c + 1] = wo + p.offsets[c + 1];
    for (let i = 0; i < p.connectivity.length; i++) {
      const v = p.connectivity[i];
      // Ids are per piece; one out of its piece's range stays out of range after merging.
      connectivity[wo + i] = v >= p.points.length / 3 ? 0xffffffff : v + po;
    }
    if (p.badId && !badId) badId = { position: wo + p.badId.position, value: p.badId.value };
    po += p.points.length / 3;
    co += p.cellTypes.length;
    wo += p.connectivity.length;
  }
  // Arrays present, one-component, in every piece (matched by name and association).
  const arrays: ScalarArrayInfo[] = [];
  for (const a of pieces[0].arrays) {
    const parts = pieces.map((p) => p.arrays.find((x) => x.name === a.name && x.association === a.association));
    if (parts.some((x) => !x)) continue;
    arrays.push({
      name: a.name,
      association: a.association,
      read: () => {
        const vals = parts.map((x) => x!.read());
        const out = new Float64Array(vals.reduce((s, v) => s + v.length, 0));
        let o = 0;
        for (const v of vals) {
          out.set(v, o);
          o += v.length;
        }
        return out;
      },
    });
  }
  return { points, offsets, connectivity, badId, cellTypes, arrays };
}

export function parseVtu(bytes: Uint8Array): ParsedMesh {
  const doc = parseXml(bytes, 'VTU');
  const root = doc.root;
  if (root.name !== 'VTKFile') {
    throw new ZSweepError('PARSE_ERROR', `VTU line ${lineOf(bytes, root.start)}: the root element is <${root.name}>, expected <VTKFile>`);
  }
  if (root.attrs.type !== 'UnstructuredGrid') {
    throw new ZSweepError('UNSUPPORTED_FORMAT', `VTU: VTKFile type "${root.attrs.type ?? ''}" is not supported; zsweep reads UnstructuredGrid`);
  }
  const order = root.attrs.byte_order ?? 'LittleEndian';
  if (order !== 'LittleEndian' && order !== 'BigEndian') {
    throw new ZSweepError('PARSE_ERROR', `VTU: unknown byte_order "${order}"`);
  }
  const ht = root.attrs.header_type ?? 'UInt32';
  if (ht !== 'UInt32' && ht !== 'UInt64') throw new ZSweepError('UNSUPPORTED_FORMAT', `VTU: header_type "${ht}" is not supported (UInt32 or UInt64)`);
  const compressor = root.attrs.compressor;
  const f: FileInfo = {
    b: bytes,
    little: order === 'LittleEndian',
    headerSize: ht === 'UInt64' ? 8 : 4,
    compressed: compressor === 'vtkZLibDataCompressor',
    compressor,
    appendedStart: doc.appendedStart,
    appendedEncoding: doc.appendedEncoding,
  };
  const grid = child(root, 'UnstructuredGrid');
  if (!grid) throw new ZSweepError('PARSE_ERROR', `VTU line ${lineOf(bytes, root.start)}: <VTKFile> has no <UnstructuredGrid>`);
  const pieceEls = grid.children.filter((c) => c.name === 'Piece');
  if (pieceEls.length === 0) throw new ZSweepError('PARSE_ERROR', `VTU line ${lineOf(bytes, grid.start)}: <UnstructuredGrid> has no <Piece>`);
  const r = new VtuReader(f);
  const merged = mergePieces(pieceEls.map((p) => readPiece(p, r, f)));
  return {
    format: 'vtu',
    points: merged.points,
    cellTypes: merged.cellTypes,
    offsets: merged.offsets,
    connectivity: merged.connectivity,
    badId: merged.badId,
    arrays: merged.arrays,
    warnings: pieceEls.length > 1 ? [`${pieceEls.length} pieces merged`] : [],
    conversions: [],
  };
}

/** VTK XML ImageData (.vti), StructuredGrid (.vts), RectilinearGrid (.vtr). TODO(xml-structured). */
export function parseVtkXml(_bytes: Uint8Array, format: 'vti' | 'vts' | 'vtr'): ParsedMesh {
  throw new ZSweepError('UNSUPPORTED_FORMAT', `.${format} files are not read yet`);
}
