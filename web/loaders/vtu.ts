/**
 * VTK XML datasets: UnstructuredGrid (.vtu, polyhedra included), ImageData (.vti),
 * StructuredGrid (.vts), RectilinearGrid (.vtr). DataArrays in ascii, binary (base64) or
 * appended (raw or base64) form; UInt32 or UInt64 headers (header_type); zlib compression
 * (compressor="vtkZLibDataCompressor", inflated with fflate) with VTK's block header
 * [nblocks, blockSize, lastBlockSize, compressedSize...]; either byte_order. Several Pieces
 * are merged (unstructured: by collection.ts's mergeParts; structured: by extent into one
 * grid). vtkGhostType arrays hide cells instead of being scalars. Only the arrays needed are
 * decoded; sizes are checked before allocating; line numbers are counted only for errors.
 */
import { unzlibSync } from 'fflate';
import { ZSweepError } from '../core/errors';
import { decodeArray, decodeFloat64, decodeIds, DTYPE_SIZE } from './binary';
import type { BadId, DType } from './binary';
import { checkCellTypeValue } from './celltypes';
import { commonArrays, mergeParts } from './collection';
import { checkGridSize, gridCells, hiddenGridCells, imagePoints, rectilinearPoints } from './grid';
import { MAX_COMPONENTS } from './scalars';
import type { GridCells } from './grid';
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
    private readonly label: string,
  ) {
    this.pos = start;
  }

  /** Upper bound of the bytes still decodable. */
  available(): number {
    return Math.floor(((this.end - this.pos) * 3) / 4) + this.pending.length;
  }

  read(count: number): Uint8Array {
    if (count > this.available()) {
      throw new ZSweepError(
        'PARSE_ERROR',
        `${this.label} ${this.what()}: needs ${count} more bytes, but the base64 text holds at most ${this.available()} (truncated or wrong count?)`,
      );
    }
    const out = new Uint8Array(count);
    let w = 0;
    while (w < count && this.pending.length) out[w++] = this.pending.shift()!;
    const b = this.b;
    const end = this.end;
    let p = this.pos;
    const q = [0, 0, 0, 0];
    while (w < count) {
      // Fast path: four plain base64 characters making three whole bytes of the output.
      if (p + 4 <= end && w + 3 <= count) {
        const c0 = B64[b[p]];
        const c1 = B64[b[p + 1]];
        const c2 = B64[b[p + 2]];
        const c3 = B64[b[p + 3]];
        if ((c0 | c1 | c2 | c3) >= 0) {
          const v = (c0 << 18) | (c1 << 12) | (c2 << 6) | c3;
          out[w] = v >>> 16;
          out[w + 1] = (v >>> 8) & 255;
          out[w + 2] = v & 255;
          w += 3;
          p += 4;
          continue;
        }
      }
      let k = 0;
      let pad = 0;
      while (k < 4) {
        if (p >= end) {
          throw new ZSweepError('PARSE_ERROR', `${this.label} ${this.what()}: the base64 text ends after ${w} of ${count} bytes`);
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
    throw new ZSweepError(
      'PARSE_ERROR',
      `${this.label} line ${lineOf(this.b, at)}: ${this.what()}: invalid base64 character ${showToken(String.fromCharCode(c))}`,
    );
  }
}

/**
 * A TextScanner that counts lines only when it reports an error: counting from the file's
 * start for every ascii array made a file of many pieces quadratic (issue 17).
 */
class LazyLineScanner extends TextScanner {
  override where(): string {
    return `line ${lineOf(this.b, this.pos)}`;
  }
}

interface FileInfo {
  b: Uint8Array;
  /** Prefix of messages: VTU, VTI, VTS, VTR. */
  label: string;
  little: boolean;
  headerSize: 4 | 8;
  compressed: boolean;
  compressor?: string;
  appendedStart?: number;
  appendedEncoding?: string;
  /** End of base64 appended data (the '<' of </AppendedData>), found on first use. */
  appendedEnd?: number;
}

/** Header word i; `what` names the array for the message when a UInt64 word passes 2^53. */
function header(bytes: Uint8Array, off: number, f: FileInfo, i: number, what: () => string): number {
  const dv = new DataView(bytes.buffer, bytes.byteOffset + off + i * f.headerSize, f.headerSize);
  if (f.headerSize === 4) return dv.getUint32(0, f.little);
  const lo = dv.getUint32(f.little ? 0 : 4, f.little);
  const hi = dv.getUint32(f.little ? 4 : 0, f.little);
  if (hi >= 2 ** 21) {
    throw new ZSweepError('PARSE_ERROR', `${f.label} ${what()}: its UInt64 header word ${i} is more than 2^53 (corrupt header)`);
  }
  return hi * 4294967296 + lo;
}

/** Bytes one decoded array may take: the WebAssembly memory limit (4 GiB). */
export const MAX_ARRAY_BYTES = 2 ** 32;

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
    private readonly label: string,
  ) {}
  available(): number {
    return this.b.length - this.pos;
  }
  read(count: number): Uint8Array {
    if (count > this.available()) {
      throw new ZSweepError(
        'PARSE_ERROR',
        `${this.label} ${this.what()}: needs ${count} more bytes of appended data, but only ${Math.max(0, this.available())} remain (truncated or wrong count?)`,
      );
    }
    const out = this.b.subarray(this.pos, this.pos + count);
    this.pos += count;
    return out;
  }
}

class VtuReader {
  constructor(private readonly f: FileInfo) {}

  private fail(el: XmlElement, msg: string): never {
    throw new ZSweepError('PARSE_ERROR', `${this.f.label} line ${lineOf(this.f.b, el.start)}: ${msg}`);
  }

  describe(el: XmlElement): string {
    return `DataArray '${el.attrs.Name ?? '(unnamed)'}'`;
  }

  dtype(el: XmlElement): DType {
    const t = el.attrs.type;
    const d = t === undefined ? undefined : TYPES[t];
    if (!d) {
      if (t === 'String' || t === 'Bit') {
        throw new ZSweepError(
          'UNSUPPORTED_FORMAT',
          `${this.f.label} line ${lineOf(this.f.b, el.start)}: ${this.describe(el)} of type ${t} cannot be read as numbers`,
        );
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
    // Each component becomes a scalar label: a corrupt count would make billions of them.
    if (n > MAX_COMPONENTS)
      this.fail(el, `${this.describe(el)} has NumberOfComponents="${c}", more than zsweep reads (${MAX_COMPONENTS})`);
    return n;
  }

  /** The bytes of `count` values of `type` (all the array holds if undefined), in the file's byte order. */
  private binaryBytes(el: XmlElement, wanted: number | undefined, type: DType): Uint8Array {
    const f = this.f;
    const what = () => `${this.describe(el)} (line ${lineOf(f.b, el.start)})`;
    const format = el.attrs.format;
    let src: ByteSource;
    if (format === 'binary') {
      src = new Base64Reader(f.b, el.textStart, el.textEnd, what, f.label);
    } else {
      if (f.appendedStart === undefined)
        this.fail(el, `${this.describe(el)} is format="appended" but the file has no <AppendedData>`);
      const off = Number(el.attrs.offset);
      if (!Number.isInteger(off) || off < 0) this.fail(el, `${this.describe(el)} has a bad offset "${el.attrs.offset}"`);
      const at = f.appendedStart + off;
      if (at > f.b.length) this.fail(el, `${this.describe(el)}: offset ${off} lies past the end of the file`);
      if (f.appendedEncoding === 'raw') src = new RawSource(f.b, at, what, f.label);
      else if (f.appendedEncoding === 'base64') {
        // Found once per file: searching from each array's offset made many arrays quadratic.
        if (f.appendedEnd === undefined) {
          const end = f.b.indexOf(60 /* < */, f.appendedStart);
          f.appendedEnd = end < 0 ? f.b.length : end;
        }
        src = new Base64Reader(f.b, at, f.appendedEnd, what, f.label);
      } else {
        throw new ZSweepError(
          'UNSUPPORTED_FORMAT',
          `${f.label}: AppendedData encoding "${f.appendedEncoding}" is not supported (raw or base64)`,
        );
      }
    }
    const size = DTYPE_SIZE[type];
    const checkNeed = (count: number) => {
      const need = count * size;
      if (need > MAX_ARRAY_BYTES) {
        throw new ZSweepError(
          'PARSE_ERROR',
          `${f.label} ${what()}: ${count} ${el.attrs.type} values need ${need} bytes, more than one array may take (${MAX_ARRAY_BYTES}, the WebAssembly memory limit)`,
        );
      }
      return need;
    };
    /** The count the header gives when the caller does not know it. */
    const countOf = (nbytes: number) => {
      if (nbytes % size !== 0)
        throw new ZSweepError(
          'PARSE_ERROR',
          `${f.label} ${what()}: its header says ${nbytes} bytes, not a whole number of ${el.attrs.type} values`,
        );
      return nbytes / size;
    };
    let count = wanted ?? 0;
    let need = count * size; // checked against MAX_ARRAY_BYTES once the header agrees with it
    const hs = f.headerSize;
    if (!f.compressed) {
      const h = src.read(hs);
      const nbytes = header(h, 0, f, 0, what);
      if (wanted === undefined) need = (count = countOf(nbytes)) * size;
      if (nbytes !== need) {
        throw new ZSweepError(
          'PARSE_ERROR',
          `${f.label} ${what()}: its header says ${nbytes} bytes, but ${count} ${el.attrs.type} values need ${need}`,
        );
      }
      return src.read(checkNeed(count));
    }
    const h3 = src.read(3 * hs);
    const nblocks = header(h3, 0, f, 0, what);
    const blockSize = header(h3, 0, f, 1, what);
    const lastSize = header(h3, 0, f, 2, what);
    if (nblocks * hs > src.available()) {
      throw new ZSweepError(
        'PARSE_ERROR',
        `${f.label} ${what()}: its compression header lists ${nblocks} blocks, more than the data can hold`,
      );
    }
    const total = nblocks === 0 ? 0 : (nblocks - 1) * blockSize + (lastSize === 0 ? blockSize : lastSize);
    if (wanted === undefined && !(nblocks > 0 && lastSize > blockSize)) need = (count = countOf(total)) * size;
    if (total !== need || (nblocks > 0 && lastSize > blockSize)) {
      throw new ZSweepError(
        'PARSE_ERROR',
        `${f.label} ${what()}: its compression header gives ${total} bytes (${nblocks} blocks of ${blockSize}, last ${lastSize}), but ${count} ${el.attrs.type} values need ${need}`,
      );
    }
    const hc = src.read(nblocks * hs);
    const csizes: number[] = [];
    let csum = 0;
    for (let i = 0; i < nblocks; i++) {
      csizes.push(header(hc, 0, f, i, what));
      csum += csizes[i];
    }
    if (csum > src.available()) {
      throw new ZSweepError(
        'PARSE_ERROR',
        `${f.label} ${what()}: its ${nblocks} compressed blocks total ${csum} bytes, but only ${src.available()} remain (truncated?)`,
      );
    }
    if (need > csum * MAX_ZLIB_RATIO + 64 * nblocks) {
      throw new ZSweepError(
        'PARSE_ERROR',
        `${f.label} ${what()}: ${csum} compressed bytes cannot inflate to the ${need} bytes declared`,
      );
    }
    const out = new Uint8Array(checkNeed(count));
    const scratch = new Uint8Array(Math.min(blockSize, need) + 1); // one block: blockSize may exceed the data
    let w = 0;
    for (let i = 0; i < nblocks; i++) {
      const expect = i === nblocks - 1 ? need - w : blockSize;
      const block = src.read(csizes[i]);
      let got: Uint8Array;
      try {
        got = unzlibSync(block, { out: scratch });
      } catch (e) {
        throw new ZSweepError(
          'PARSE_ERROR',
          `${f.label} ${what()}: zlib block ${i} of ${nblocks} is corrupt (${(e as Error).message})`,
        );
      }
      if (got.length !== expect) {
        throw new ZSweepError(
          'PARSE_ERROR',
          `${f.label} ${what()}: zlib block ${i} of ${nblocks} inflates to ${got.length > blockSize ? `more than ${blockSize}` : got.length} bytes, expected ${expect}`,
        );
      }
      out.set(got, w);
      w += expect;
    }
    return out;
  }

  private asciiValues(el: XmlElement, count: number | undefined, what: string): Float64Array {
    const b = this.f.b;
    const text = b.subarray(0, el.textEnd);
    const s = new LazyLineScanner(text, this.f.label, el.textStart);
    if (count === undefined) {
      const all: number[] = [];
      for (s.skipWs(); !s.atEnd(); s.skipWs()) all.push(s.number(`value ${all.length} of ${what}`));
      return Float64Array.from(all);
    }
    if (count > 0 && count * 2 - 1 > el.textEnd - el.textStart) {
      s.fail(
        `${what}: ${count} values need at least ${count * 2 - 1} bytes of text, but the element holds ${el.textEnd - el.textStart} (wrong count?)`,
      );
    }
    const out = new Float64Array(count);
    for (let i = 0; i < count; i++) out[i] = s.number(`value ${i} of ${count} of ${what}`);
    s.skipWs();
    if (!s.atEnd()) s.fail(`${what} holds more than the ${count} values expected`);
    return out;
  }

  private format(el: XmlElement): string {
    const fmt = el.attrs.format ?? 'ascii';
    if (fmt !== 'ascii' && fmt !== 'binary' && fmt !== 'appended')
      this.fail(el, `${this.describe(el)} has an unknown format "${fmt}"`);
    if (fmt !== 'ascii' && this.f.compressor && !this.f.compressed) {
      throw new ZSweepError(
        'UNSUPPORTED_FORMAT',
        `${this.f.label}: compressor "${this.f.compressor}" is not supported; zsweep reads vtkZLibDataCompressor`,
      );
    }
    return fmt;
  }

  /** Ascii values as the declared type holds them (VTK reads Float32 text into floats). */
  private asciiTyped(el: XmlElement, count: number | undefined, type: DType, what: string): Float64Array {
    const v = this.asciiValues(el, count, what);
    if (type === 'float32') for (let i = 0; i < v.length; i++) v[i] = Math.fround(v[i]);
    return v;
  }

  /** All values of a numeric array, in their natural typed array (ascii: Float64Array); count undefined: as many as it holds. */
  values(el: XmlElement, count: number | undefined): NumArray {
    const type = this.dtype(el);
    if (this.format(el) === 'ascii') return this.asciiTyped(el, count, type, this.describe(el));
    const bytes = this.binaryBytes(el, count, type);
    return decodeArray(bytes, 0, bytes.length / DTYPE_SIZE[type], type, this.f.little);
  }

  points(el: XmlElement, count: number): Float64Array {
    const type = this.dtype(el);
    if (this.format(el) === 'ascii') return this.asciiTyped(el, count, type, 'Points');
    return decodeFloat64(this.binaryBytes(el, count, type), 0, count, type, this.f.little);
  }

  ids(el: XmlElement, count: number): { ids: Uint32Array; bad?: BadId } {
    const type = this.dtype(el);
    if (type === 'float32' || type === 'float64')
      this.fail(el, `${this.describe(el)} must have an integer type, not ${el.attrs.type}`);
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

function child(el: XmlElement, name: string): XmlElement | undefined {
  return el.children.find((c) => c.name === name);
}

function count(el: XmlElement, attr: string, f: FileInfo): number {
  const v = el.attrs[attr];
  const n = v === undefined || v.trim() === '' ? NaN : Number(v); // Number('') is 0
  if (!Number.isInteger(n) || n < 0) {
    throw new ZSweepError(
      'PARSE_ERROR',
      `${f.label} line ${lineOf(f.b, el.start)}: <${el.name}> needs a non-negative integer ${attr}, found ${v === undefined ? 'none' : `"${v}"`}`,
    );
  }
  if (n > 0xffffffff) {
    throw new ZSweepError(
      'PARSE_ERROR',
      `${f.label} line ${lineOf(f.b, el.start)}: ${attr}="${v}" is more than zsweep supports (2^32 - 1)`,
    );
  }
  return n;
}

/** VTK's ghost array: not a scalar, but the cells and points to leave out. */
const GHOST = 'vtkGhostType';

interface PieceData {
  arrays: ScalarArrayInfo[];
  pointGhost?: () => NumArray;
  cellGhost?: () => NumArray;
}

/** The numeric PointData and CellData arrays of a piece (read on demand), ghost arrays apart. */
function pieceData(piece: XmlElement, r: VtuReader, np: number, nc: number): PieceData {
  const out: PieceData = { arrays: [] };
  for (const [tag, association, n] of [
    ['PointData', 'point', np],
    ['CellData', 'cell', nc],
  ] as const) {
    const sec = child(piece, tag);
    if (!sec) continue;
    sec.children.forEach((el, i) => {
      if (el.name !== 'DataArray') return;
      const t = el.attrs.type;
      if (t === 'String' || t === 'Bit') return; // not a scalar
      r.dtype(el); // throws on a missing or unknown type
      const components = r.components(el);
      const name = el.attrs.Name ?? `${tag} array ${i}`;
      const read = () => r.values(el, n * components);
      if (name === GHOST && components === 1) {
        if (association === 'point') out.pointGhost = read;
        else out.cellGhost = read;
        return;
      }
      out.arrays.push({ name, association, components, read });
    });
  }
  return out;
}

/** Cells left out by the ghost arrays (HIDDENCELL, DUPLICATECELL, cells on a HIDDENPOINT). */
function hiddenOf(cells: GridCells, d: PieceData): Uint8Array | undefined {
  return hiddenGridCells(cells, d.cellGhost?.(), d.pointGhost?.());
}

/** Opens a VTK XML file of the given dataset type: its header attributes and the dataset element. */
function openVtkXml(bytes: Uint8Array, label: string, type: string): { f: FileInfo; r: VtuReader; grid: XmlElement } {
  const doc = parseXml(bytes, label);
  const root = doc.root;
  if (root.name !== 'VTKFile') {
    throw new ZSweepError(
      'PARSE_ERROR',
      `${label} line ${lineOf(bytes, root.start)}: the root element is <${root.name}>, expected <VTKFile>`,
    );
  }
  if (root.attrs.type !== type) {
    throw new ZSweepError(
      'UNSUPPORTED_FORMAT',
      `${label}: VTKFile type "${root.attrs.type ?? ''}" is not supported; expected ${type}`,
    );
  }
  const order = root.attrs.byte_order ?? 'LittleEndian';
  if (order !== 'LittleEndian' && order !== 'BigEndian') {
    throw new ZSweepError('PARSE_ERROR', `${label}: unknown byte_order "${order}"`);
  }
  const ht = root.attrs.header_type ?? 'UInt32';
  if (ht !== 'UInt32' && ht !== 'UInt64')
    throw new ZSweepError('UNSUPPORTED_FORMAT', `${label}: header_type "${ht}" is not supported (UInt32 or UInt64)`);
  const compressor = root.attrs.compressor;
  const f: FileInfo = {
    b: bytes,
    label,
    little: order === 'LittleEndian',
    headerSize: ht === 'UInt64' ? 8 : 4,
    compressed: compressor === 'vtkZLibDataCompressor',
    compressor,
    appendedStart: doc.appendedStart,
    appendedEncoding: doc.appendedEncoding,
  };
  const grid = child(root, type);
  if (!grid) throw new ZSweepError('PARSE_ERROR', `${label} line ${lineOf(bytes, root.start)}: <VTKFile> has no <${type}>`);
  return { f, r: new VtuReader(f), grid };
}

function pieces(grid: XmlElement, f: FileInfo): XmlElement[] {
  const els = grid.children.filter((c) => c.name === 'Piece');
  if (els.length === 0)
    throw new ZSweepError('PARSE_ERROR', `${f.label} line ${lineOf(f.b, grid.start)}: <${grid.name}> has no <Piece>`);
  return els;
}

/** A Cells DataArray by any of its names (VTK renamed some in 9.4). */
function cellArray(cellsEl: XmlElement | undefined, ...names: string[]): XmlElement | undefined {
  return cellsEl?.children.find((c) => c.name === 'DataArray' && names.includes(c.attrs.Name ?? ''));
}

/** The ends of consecutive runs (VTK's offsets arrays, a leading 0 allowed): ascending integers. */
function ends(r: VtuReader, el: XmlElement, n: number | undefined, where: () => string): NumArray {
  let v = r.values(el, n);
  if (n !== undefined && v.length === n + 1 && v[0] === 0) v = v.subarray(1);
  for (let i = 0; i < v.length; i++) {
    if (!Number.isInteger(v[i]) || v[i] < (i > 0 ? v[i - 1] : 0)) {
      throw new ZSweepError(
        'PARSE_ERROR',
        `${where()}: ${r.describe(el)} value ${i} (${v[i]}) is not an integer at least the previous one`,
      );
    }
  }
  return v;
}

/**
 * Polyhedron faces (VTK 42), by cell: the 9.4+ arrays face_connectivity/face_offsets/
 * polyhedron_to_faces/polyhedron_offsets, or the older faces/faceoffsets (each polyhedron's
 * stream [nfaces, n0, ids..., n1, ids...], faceoffsets the end of each cell's stream, -1 for
 * other cells).
 */
function readPolyhedra(
  cellsEl: XmlElement | undefined,
  r: VtuReader,
  cellTypes: Uint8Array,
  where: () => string,
): Map<number, number[][]> | undefined {
  const nc = cellTypes.length;
  const polyCells: number[] = [];
  for (let c = 0; c < nc; c++) if (cellTypes[c] === 42) polyCells.push(c);
  if (polyCells.length === 0) return undefined;
  const out = new Map<number, number[][]>();
  const fconn = cellArray(cellsEl, 'face_connectivity', 'FaceConnectivity');
  if (fconn) {
    const foffEl = cellArray(cellsEl, 'face_offsets', 'FaceOffsets');
    const p2fEl = cellArray(cellsEl, 'polyhedron_to_faces', 'PolyhedronToFaces');
    const poffEl = cellArray(cellsEl, 'polyhedron_offsets', 'PolyhedronOffsets');
    if (!foffEl || !p2fEl || !poffEl)
      throw new ZSweepError(
        'PARSE_ERROR',
        `${where()}: polyhedra need face_connectivity, face_offsets, polyhedron_to_faces and polyhedron_offsets`,
      );
    const foff = ends(r, foffEl, undefined, where);
    const nfaces = foff.length;
    const conn = r.values(fconn, nfaces > 0 ? foff[nfaces - 1] : 0);
    const poff = ends(r, poffEl, undefined, where);
    if (poff.length !== nc)
      throw new ZSweepError('PARSE_ERROR', `${where()}: ${r.describe(poffEl)} has ${poff.length} values for ${nc} cells`);
    const p2f = r.values(p2fEl, nc > 0 ? poff[nc - 1] : 0);
    for (const c of polyCells) {
      const faces: number[][] = [];
      for (let k = c > 0 ? poff[c - 1] : 0; k < poff[c]; k++) {
        const fi = p2f[k];
        if (!(Number.isInteger(fi) && fi >= 0 && fi < nfaces))
          throw new ZSweepError(
            'PARSE_ERROR',
            `${where()}: polyhedron cell ${c} names face ${fi}, but the file has ${nfaces} faces`,
          );
        faces.push(Array.from(conn.subarray(fi > 0 ? foff[fi - 1] : 0, foff[fi])));
      }
      out.set(c, faces);
    }
    return out;
  }
  const facesEl = cellArray(cellsEl, 'faces');
  const offEl = cellArray(cellsEl, 'faceoffsets');
  if (!facesEl || !offEl)
    throw new ZSweepError(
      'PARSE_ERROR',
      `${where()}: the piece has polyhedron cells (VTK 42) but no face arrays (faces/faceoffsets or face_connectivity/...)`,
    );
  const offs = r.values(offEl, nc);
  const stream = r.values(facesEl, undefined);
  let start = 0;
  for (let c = 0; c < nc; c++) {
    const end = offs[c];
    if (end < 0) continue;
    if (!(Number.isInteger(end) && end >= start && end <= stream.length))
      throw new ZSweepError(
        'PARSE_ERROR',
        `${where()}: faceoffsets value ${c} (${end}) is not between ${start} and the ${stream.length} values of faces`,
      );
    if (cellTypes[c] === 42) {
      const faces: number[][] = [];
      let p = start;
      const nf = stream[p++];
      for (let k = 0; k < nf && p < end; k++) {
        const n = stream[p++];
        if (!(Number.isInteger(n) && n >= 0 && p + n <= end)) break;
        faces.push(Array.from(stream.subarray(p, p + n)));
        p += n;
      }
      if (faces.length !== nf || p !== end)
        throw new ZSweepError(
          'PARSE_ERROR',
          `${where()}: the face stream of polyhedron cell ${c} (faces ${start}..${end}) is malformed`,
        );
      out.set(c, faces);
    }
    start = end;
  }
  for (const c of polyCells)
    if (!out.has(c)) throw new ZSweepError('PARSE_ERROR', `${where()}: polyhedron cell ${c} has no faces (faceoffsets is -1)`);
  return out;
}

/** One Piece of a .vtu as a mesh of its own (ids local to the piece). */
function readPiece(piece: XmlElement, r: VtuReader, f: FileInfo): ParsedMesh {
  const np = count(piece, 'NumberOfPoints', f);
  const nc = count(piece, 'NumberOfCells', f);
  const where = (el: XmlElement) => `${f.label} line ${lineOf(f.b, el.start)}`;
  const pointsEl = child(piece, 'Points');
  const pa = pointsEl && child(pointsEl, 'DataArray');
  if (!pa) throw new ZSweepError('PARSE_ERROR', `${where(piece)}: <Piece> has no <Points> DataArray`);
  if (r.components(pa) !== 3)
    throw new ZSweepError('PARSE_ERROR', `${where(pa)}: Points must have 3 components, found ${r.components(pa)}`);
  const points = r.points(pa, np * 3);

  const cellsEl = child(piece, 'Cells');
  const connEl = cellArray(cellsEl, 'connectivity');
  const offEl = cellArray(cellsEl, 'offsets');
  const typesEl = cellArray(cellsEl, 'types');
  let offsets: Uint32Array = new Uint32Array(1);
  let connectivity: Uint32Array = new Uint32Array(0);
  let badId: BadId | undefined;
  let cellTypes: Uint8Array = new Uint8Array(0);
  let polyhedra: Map<number, number[][]> | undefined;
  if (nc > 0 || connEl) {
    if (!connEl || !offEl || !typesEl) {
      throw new ZSweepError(
        'PARSE_ERROR',
        `${where(cellsEl ?? piece)}: <Cells> needs DataArrays named connectivity, offsets and types`,
      );
    }
    const off = r.ids(offEl, nc);
    if (off.bad) throw new ZSweepError('PARSE_ERROR', `${where(offEl)}: offsets value ${off.bad.position} is ${off.bad.value}`);
    offsets = new Uint32Array(nc + 1);
    offsets.set(off.ids, 1);
    for (let c = 0; c < nc; c++) {
      if (offsets[c + 1] < offsets[c])
        throw new ZSweepError(
          'PARSE_ERROR',
          `${where(offEl)}: offsets decrease at cell ${c} (${offsets[c]} then ${offsets[c + 1]})`,
        );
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
    polyhedra = readPolyhedra(cellsEl, r, cellTypes, () => where(cellsEl!));
  }
  const data = pieceData(piece, r, np, nc);
  const hiddenCells = hiddenOf({ cellTypes, offsets, connectivity }, data);
  return {
    format: 'vtu',
    points,
    cellTypes,
    offsets,
    connectivity,
    ...(badId ? { badId } : {}),
    ...(polyhedra ? { polyhedra } : {}),
    ...(hiddenCells ? { hiddenCells } : {}),
    arrays: data.arrays,
    warnings: [],
    conversions: [],
  };
}

export interface XmlParseOptions {
  /** The scalar asked for: an array missing from some pieces is then an error naming them. */
  scalar?: string;
}

export function parseVtu(bytes: Uint8Array, opts: XmlParseOptions = {}): ParsedMesh {
  const { f, r, grid } = openVtkXml(bytes, 'VTU', VTK_XML_TYPE.vtu);
  const els = pieces(grid, f);
  const parts = els.map((p, i) => ({ name: `piece ${i}`, mesh: readPiece(p, r, f) }));
  if (parts.length === 1) return parts[0].mesh;
  return mergeParts(parts, 'vtu', 'pieces', opts.scalar);
}

// ---- Structured datasets (.vti, .vts, .vtr) ----

type StructuredFormat = 'vti' | 'vts' | 'vtr';
/** [x0, x1, y0, y1, z0, z1], inclusive point indices. */
export type Extent = [number, number, number, number, number, number];

/** The VTKFile type attribute of each VTK XML format: the one table the readers and detection use. */
export const VTK_XML_TYPE = {
  vtu: 'UnstructuredGrid',
  vti: 'ImageData',
  vts: 'StructuredGrid',
  vtr: 'RectilinearGrid',
  pvtu: 'PUnstructuredGrid',
  pvti: 'PImageData',
  pvts: 'PStructuredGrid',
  pvtr: 'PRectilinearGrid',
  vtm: 'vtkMultiBlockDataSet',
  pvd: 'Collection',
} as const;

const STRUCTURED: Record<StructuredFormat, { type: string; label: string }> = {
  vti: { type: VTK_XML_TYPE.vti, label: 'VTI' },
  vts: { type: VTK_XML_TYPE.vts, label: 'VTS' },
  vtr: { type: VTK_XML_TYPE.vtr, label: 'VTR' },
};

/** One piece of a structured dataset: its extent and what it holds over it. */
export interface GridPiece {
  name: string;
  extent: Extent;
  /** .vts: the piece's points. */
  points?: Float64Array;
  /** .vtr: the piece's x, y and z coordinates. */
  coords?: [Float64Array, Float64Array, Float64Array];
  data: PieceData;
}

/** Origin, Spacing and Direction of an image (.vti, .pvti). */
export interface ImageGeometry {
  origin: number[];
  spacing: number[];
  direction: number[];
}

/** A structured dataset before assembly: its whole extent and pieces (see assembleGrid). */
export interface GridFile {
  format: StructuredFormat;
  whole: Extent;
  image?: ImageGeometry;
  pieces: GridPiece[];
}

/** The grid a structured ParsedMesh was assembled from, so a parallel file can merge pieces by extent. */
const GRIDS = new WeakMap<ParsedMesh, GridFile>();

export function gridOf(mesh: ParsedMesh): GridFile | undefined {
  return GRIDS.get(mesh);
}

function numbers(el: XmlElement, attr: string, n: number, label: string, b: Uint8Array, fallback?: number[]): number[] {
  const v = el.attrs[attr];
  if (v === undefined && fallback) return fallback;
  const parts = (v ?? '')
    .trim()
    .split(/\s+/)
    .filter((s) => s !== '')
    .map(Number);
  if (parts.length !== n || parts.some((x) => !Number.isFinite(x))) {
    throw new ZSweepError(
      'PARSE_ERROR',
      `${label} line ${lineOf(b, el.start)}: <${el.name}> needs ${attr} of ${n} numbers, found ${v === undefined ? 'none' : `"${v.length > 60 ? v.slice(0, 60) + '...' : v}"`}`,
    );
  }
  return parts;
}

export function extentOf(el: XmlElement, attr: string, label: string, b: Uint8Array): Extent {
  const e = numbers(el, attr, 6, label, b);
  for (let a = 0; a < 3; a++) {
    if (!Number.isInteger(e[2 * a]) || !Number.isInteger(e[2 * a + 1]) || e[2 * a + 1] < e[2 * a]) {
      throw new ZSweepError(
        'PARSE_ERROR',
        `${label} line ${lineOf(b, el.start)}: ${attr} "${el.attrs[attr]}" is not an integer extent (x0 x1 y0 y1 z0 z1, each pair ascending)`,
      );
    }
  }
  return e as Extent;
}

export function imageGeometry(el: XmlElement, label: string, b: Uint8Array): ImageGeometry {
  return {
    origin: numbers(el, 'Origin', 3, label, b, [0, 0, 0]),
    spacing: numbers(el, 'Spacing', 3, label, b, [1, 1, 1]),
    direction: numbers(el, 'Direction', 9, label, b, [1, 0, 0, 0, 1, 0, 0, 0, 1]),
  };
}

function extentDims(e: Extent): [number, number, number] {
  return [e[1] - e[0] + 1, e[3] - e[2] + 1, e[5] - e[4] + 1];
}

/** Cells along each axis of a point grid (a flat axis still has one cell layer, as gridCells). */
function cellDims(d: [number, number, number]): [number, number, number] {
  return [Math.max(d[0] - 1, 1), Math.max(d[1] - 1, 1), Math.max(d[2] - 1, 1)];
}

function hasDataArray(el: XmlElement): boolean {
  return el.children.some((c) => c.name === 'DataArray' || hasDataArray(c));
}

function readGridPiece(el: XmlElement, format: StructuredFormat, r: VtuReader, f: FileInfo, name: string): GridPiece {
  const extent = extentOf(el, 'Extent', f.label, f.b);
  const dims = extentDims(extent);
  // Compressed arrays hold up to MAX_ZLIB_RATIO bytes a file byte; a piece without arrays holds none.
  const inflation = f.compressed && hasDataArray(el) ? MAX_ZLIB_RATIO : 1;
  const np = checkGridSize(
    dims,
    f.b.length,
    `${f.label} line ${lineOf(f.b, el.start)}: Extent "${el.attrs.Extent}"`,
    undefined,
    inflation,
  );
  const cd = cellDims(dims);
  const nc = dims.some((n) => n > 1) ? cd[0] * cd[1] * cd[2] : 0;
  const piece: GridPiece = { name, extent, data: pieceData(el, r, np, nc) };
  const where = () => `${f.label} line ${lineOf(f.b, el.start)}`;
  if (format === 'vts') {
    const pa = child(el, 'Points') && child(child(el, 'Points')!, 'DataArray');
    if (!pa) throw new ZSweepError('PARSE_ERROR', `${where()}: <Piece> has no <Points> DataArray`);
    if (r.components(pa) !== 3)
      throw new ZSweepError('PARSE_ERROR', `${where()}: Points must have 3 components, found ${r.components(pa)}`);
    piece.points = r.points(pa, np * 3);
  } else if (format === 'vtr') {
    const arrs = child(el, 'Coordinates')?.children.filter((c) => c.name === 'DataArray') ?? [];
    if (arrs.length !== 3)
      throw new ZSweepError('PARSE_ERROR', `${where()}: <Coordinates> needs 3 DataArrays (x, y, z), found ${arrs.length}`);
    piece.coords = [r.points(arrs[0], dims[0]), r.points(arrs[1], dims[1]), r.points(arrs[2], dims[2])];
  }
  return piece;
}

/** VTK XML ImageData (.vti), StructuredGrid (.vts), RectilinearGrid (.vtr): pieces merged by extent. */
export function parseVtkXml(bytes: Uint8Array, format: StructuredFormat, opts: XmlParseOptions = {}): ParsedMesh {
  const { type, label } = STRUCTURED[format];
  const { f, r, grid } = openVtkXml(bytes, label, type);
  const els = pieces(grid, f);
  const g: GridFile = {
    format,
    whole: extentOf(grid, 'WholeExtent', label, bytes),
    ...(format === 'vti' ? { image: imageGeometry(grid, label, bytes) } : {}),
    pieces: els.map((el, i) => readGridPiece(el, format, r, f, `piece ${i}`)),
  };
  return assembleGrid(g, label, opts.scalar);
}

/** Copies piece-local tuples into the whole grid's array, tuple (i, j, k) by (i, j, k). */
function scatter(
  out: NumArray,
  whole: [number, number, number],
  wholeStart: number[],
  v: NumArray,
  dims: [number, number, number],
  start: number[],
  ncomp: number,
): void {
  const [nx, ny, nz] = dims;
  for (let k = 0; k < nz; k++) {
    for (let j = 0; j < ny; j++) {
      const src = (j + ny * k) * nx;
      const dst =
        start[0] - wholeStart[0] + whole[0] * (start[1] - wholeStart[1] + j + whole[1] * (start[2] - wholeStart[2] + k));
      for (let t = 0; t < nx * ncomp; t++) out[dst * ncomp + t] = v[src * ncomp + t];
    }
  }
}

/** One structured mesh from a grid file's pieces (which must lie inside, and cover, the whole extent). */
export function assembleGrid(g: GridFile, label: string, wanted?: string): ParsedMesh {
  const { whole, pieces: ps } = g;
  const wdims = extentDims(whole);
  const np = wdims[0] * wdims[1] * wdims[2];
  // Each piece passed checkGridSize against its file; pieces that cover the whole extent hold
  // at least its points, so fewer is refused before the coverage mask is allocated.
  const inPieces = ps.reduce((n, p) => n + extentDims(p.extent).reduce((a, b) => a * b, 1), 0);
  if (np > inPieces)
    throw new ZSweepError(
      'PARSE_ERROR',
      `${label}: the pieces do not cover the WholeExtent ${whole.join(' ')} (${inPieces} points in pieces for ${np})`,
    );
  const covered = new Uint8Array(np);
  for (const p of ps) {
    for (let a = 0; a < 3; a++) {
      if (p.extent[2 * a] < whole[2 * a] || p.extent[2 * a + 1] > whole[2 * a + 1]) {
        throw new ZSweepError(
          'PARSE_ERROR',
          `${label}: ${p.name}'s Extent ${p.extent.join(' ')} lies outside the WholeExtent ${whole.join(' ')}`,
        );
      }
    }
    const d = extentDims(p.extent);
    scatter(
      covered,
      wdims,
      [whole[0], whole[2], whole[4]],
      new Uint8Array(d[0] * d[1] * d[2]).fill(1),
      d,
      [p.extent[0], p.extent[2], p.extent[4]],
      1,
    );
  }
  const missing = covered.indexOf(0);
  if (missing >= 0)
    throw new ZSweepError(
      'PARSE_ERROR',
      `${label}: the pieces do not cover the WholeExtent ${whole.join(' ')} (point ${missing} is in none)`,
    );

  const start = [whole[0], whole[2], whole[4]];
  let points: Float64Array;
  if (g.format === 'vti') {
    const { origin, spacing, direction: dir } = g.image!;
    // VTK places point (i, j, k) of the extent at origin + Direction * (index * spacing).
    const s = [start[0] * spacing[0], start[1] * spacing[1], start[2] * spacing[2]];
    const o = [0, 1, 2].map((r) => origin[r] + dir[3 * r] * s[0] + dir[3 * r + 1] * s[1] + dir[3 * r + 2] * s[2]);
    points = imagePoints(wdims, o, spacing, dir);
  } else if (g.format === 'vtr') {
    const axes = [0, 1, 2].map((a) => {
      const out = new Float64Array(wdims[a]);
      for (const p of ps) out.set(p.coords![a], p.extent[2 * a] - whole[2 * a]);
      return out;
    });
    points = rectilinearPoints(axes[0], axes[1], axes[2]);
  } else {
    points = new Float64Array(np * 3);
    for (const p of ps)
      scatter(points, wdims, start, p.points!, extentDims(p.extent), [p.extent[0], p.extent[2], p.extent[4]], 3);
  }
  const cells = gridCells(wdims, g.format !== 'vts', label);
  const wcells = cellDims(wdims);
  const ncells = cells.cellTypes.length;
  /** One array over the whole grid from each piece's part of it. */
  const merged = (reads: ((() => NumArray) | undefined)[], association: 'point' | 'cell', ncomp: number) => (): NumArray => {
    if (ps.length === 1 && ps[0].extent.every((v, i) => v === whole[i])) return reads[0]!();
    const out = new Float64Array((association === 'point' ? np : ncells) * ncomp);
    ps.forEach((p, i) => {
      const read = reads[i];
      if (!read) return; // a piece without ghost array: nothing hidden there
      const d = extentDims(p.extent);
      scatter(
        out,
        association === 'point' ? wdims : wcells,
        start,
        read(),
        association === 'point' ? d : cellDims(d),
        [p.extent[0], p.extent[2], p.extent[4]],
        ncomp,
      );
    });
    return out;
  };
  const warnings: string[] = [];
  const arrays = commonArrays(
    ps.map((p) => ({ name: p.name, arrays: p.data.arrays })),
    warnings,
    wanted,
  ).map((parts) => ({
    ...parts[0],
    read: merged(
      parts.map((a) => a.read),
      parts[0].association,
      parts[0].components ?? 1,
    ),
  }));
  const ghost = (k: 'pointGhost' | 'cellGhost', assoc: 'point' | 'cell') =>
    ps.some((p) => p.data[k])
      ? merged(
          ps.map((p) => p.data[k]),
          assoc,
          1,
        )()
      : undefined;
  const hiddenCells = hiddenGridCells(cells, ghost('cellGhost', 'cell'), ghost('pointGhost', 'point'));
  const mesh: ParsedMesh = {
    format: g.format,
    points,
    ...cells,
    ...(hiddenCells ? { hiddenCells } : {}),
    arrays,
    ...(ps.length > 1 ? { blocks: ps.map((p) => p.name) } : {}),
    warnings,
    conversions: ps.length > 1 ? [`${ps.length} pieces merged into one ${wdims.join(' x ')} grid`] : [],
  };
  GRIDS.set(mesh, g);
  return mesh;
}
