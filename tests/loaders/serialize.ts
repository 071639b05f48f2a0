/**
 * Test-side writers of TOFF, legacy VTK (ASCII/BINARY, 4.2 and 5.1) and VTU (ascii, base64,
 * zlib, appended raw/base64, UInt32/UInt64 headers, either byte order). Independent of the
 * loaders: they follow the file formats' documentation, so that reading back what they write
 * checks the loaders. They also generate the fixtures in tests/loaders/fixtures.
 */
import { zlibSync } from 'fflate';
import { DTYPE_SIZE } from '../../web/loaders/binary';

export type NumType = 'int8' | 'uint8' | 'int16' | 'uint16' | 'int32' | 'uint32' | 'int64' | 'uint64' | 'float32' | 'float64';

export interface NamedArray {
  name: string;
  type: NumType;
  ncomp: number;
  values: ArrayLike<number>;
}

/** Extra legacy-VTK attribute blocks, to check that the reader skips them by their size. */
export type LegacyBlock =
  | { kind: 'SCALARS'; array: NamedArray; omitNcomp?: boolean; metadata?: boolean }
  | { kind: 'VECTORS' | 'NORMALS' | 'TENSORS' | 'TENSORS6'; array: NamedArray; metadata?: boolean }
  | { kind: 'TEXTURE_COORDINATES'; array: NamedArray }
  | { kind: 'COLOR_SCALARS'; name: string; ncomp: number; values: ArrayLike<number> } // values in [0,1]
  | { kind: 'LOOKUP_TABLE'; name: string; rgba: ArrayLike<number> } // values in [0,1]
  | { kind: 'FIELD'; name: string; arrays: NamedArray[]; metadata?: boolean }
  | { kind: 'GLOBAL_IDS'; array: NamedArray }
  | { kind: 'STRINGS'; name: string; values: string[] }; // a one-component FIELD string array

export interface SerialMesh {
  points: ArrayLike<number>; // xyz
  cellTypes: ArrayLike<number>;
  cells: number[][];
  pointData?: LegacyBlock[];
  cellData?: LegacyBlock[];
  /** Dataset-level FIELD (as VTK 3.0 writes it before POINTS). */
  fieldData?: NamedArray[];
}

const SIZE: Readonly<Record<NumType, number>> = DTYPE_SIZE;
const LEGACY_NAME: Record<NumType, string> = {
  int8: 'char',
  uint8: 'unsigned_char',
  int16: 'short',
  uint16: 'unsigned_short',
  int32: 'int',
  uint32: 'unsigned_int',
  int64: 'vtktypeint64',
  uint64: 'vtktypeuint64',
  float32: 'float',
  float64: 'double',
};
const VTU_NAME: Record<NumType, string> = {
  int8: 'Int8',
  uint8: 'UInt8',
  int16: 'Int16',
  uint16: 'UInt16',
  int32: 'Int32',
  uint32: 'UInt32',
  int64: 'Int64',
  uint64: 'UInt64',
  float32: 'Float32',
  float64: 'Float64',
};

class Out {
  chunks: Uint8Array[] = [];
  text(s: string): void {
    this.chunks.push(new TextEncoder().encode(s));
  }
  bytes(b: Uint8Array): void {
    this.chunks.push(b);
  }
  concat(): Uint8Array {
    const n = this.chunks.reduce((a, c) => a + c.length, 0);
    const out = new Uint8Array(n);
    let o = 0;
    for (const c of this.chunks) {
      out.set(c, o);
      o += c.length;
    }
    return out;
  }
}

/** Binary encoding of values in the given byte order. */
export function encodeValues(values: ArrayLike<number>, type: NumType, little: boolean): Uint8Array {
  const size = SIZE[type];
  const out = new Uint8Array(values.length * size);
  const dv = new DataView(out.buffer);
  for (let i = 0; i < values.length; i++) {
    const v = values[i];
    const o = i * size;
    switch (type) {
      case 'int8':
        dv.setInt8(o, v);
        break;
      case 'uint8':
        dv.setUint8(o, v);
        break;
      case 'int16':
        dv.setInt16(o, v, little);
        break;
      case 'uint16':
        dv.setUint16(o, v, little);
        break;
      case 'int32':
        dv.setInt32(o, v, little);
        break;
      case 'uint32':
        dv.setUint32(o, v, little);
        break;
      case 'int64':
        dv.setBigInt64(o, BigInt(v), little);
        break;
      case 'uint64':
        dv.setBigUint64(o, BigInt(v), little);
        break;
      case 'float32':
        dv.setFloat32(o, v, little);
        break;
      case 'float64':
        dv.setFloat64(o, v, little);
        break;
    }
  }
  return out;
}

/** ASCII form of a value of `type`: shortest text that reads back to the same value. */
function asText(v: number, type: NumType): string {
  return num(type === 'float32' ? Math.fround(v) : v);
}

/** String(v), except that -0 keeps its sign. */
export function num(v: number): string {
  return Object.is(v, -0) ? '-0' : String(v);
}

function textValues(values: ArrayLike<number>, type: NumType, perLine = 9): string {
  let s = '';
  for (let i = 0; i < values.length; i++) {
    s += asText(values[i], type);
    s += (i + 1) % perLine === 0 || i === values.length - 1 ? '\n' : ' ';
  }
  return s;
}

function pct(name: string): string {
  return name.replace(/[^A-Za-z0-9_\-.]/g, (c) => '%' + c.charCodeAt(0).toString(16).toUpperCase().padStart(2, '0'));
}

export interface LegacyOptions {
  binary: boolean;
  version?: '2.0' | '3.0' | '4.2' | '5.1';
  pointType?: 'float32' | 'float64';
  /** 5.1 only: OFFSETS / CONNECTIVITY type. */
  idType?: 'int32' | 'int64';
  title?: string;
}

export function writeLegacyVtk(mesh: SerialMesh, opts: LegacyOptions): Uint8Array {
  const o = new Out();
  const bin = opts.binary;
  const version = opts.version ?? '4.2';
  const ptype = opts.pointType ?? 'float32';
  o.text(
    `# vtk DataFile Version ${version}\n${opts.title ?? 'zsweep test mesh'}\n${bin ? 'BINARY' : 'ASCII'}\nDATASET UNSTRUCTURED_GRID\n`,
  );
  const data = (values: ArrayLike<number>, type: NumType) => {
    if (bin) {
      o.bytes(encodeValues(values, type, false));
      o.text('\n');
    } else {
      o.text(textValues(values, type));
    }
  };
  const fieldArrays = (arrays: NamedArray[], metadata?: boolean) => {
    for (const a of arrays) {
      o.text(`${pct(a.name)} ${a.ncomp} ${a.values.length / a.ncomp} ${LEGACY_NAME[a.type]}\n`);
      data(a.values, a.type);
      if (metadata) o.text('METADATA\nINFORMATION 1\nNAME L2_NORM_RANGE LOCATION vtkDataArray\nDATA 2 0 1\n\n');
    }
  };
  if (mesh.fieldData) {
    o.text(`FIELD FieldData ${mesh.fieldData.length}\n`);
    fieldArrays(mesh.fieldData);
  }
  const npts = mesh.points.length / 3;
  o.text(`POINTS ${npts} ${LEGACY_NAME[ptype]}\n`);
  data(mesh.points, ptype);
  const ncells = mesh.cells.length;
  const conn = mesh.cells.flat();
  if (version === '5.1') {
    const itype = opts.idType ?? 'int64';
    const offsets = [0];
    for (const c of mesh.cells) offsets.push(offsets[offsets.length - 1] + c.length);
    o.text(`CELLS ${ncells + 1} ${conn.length}\nOFFSETS ${LEGACY_NAME[itype]}\n`);
    data(offsets, itype);
    o.text(`CONNECTIVITY ${LEGACY_NAME[itype]}\n`);
    data(conn, itype);
  } else {
    o.text(`CELLS ${ncells} ${conn.length + ncells}\n`);
    data(
      mesh.cells.flatMap((c) => [c.length, ...c]),
      'int32',
    );
  }
  o.text(`CELL_TYPES ${ncells}\n`);
  data(mesh.cellTypes, 'int32');

  const blocks = (list: LegacyBlock[]) => {
    for (const b of list) {
      switch (b.kind) {
        case 'SCALARS': {
          const a = b.array;
          o.text(`SCALARS ${pct(a.name)} ${LEGACY_NAME[a.type]}${b.omitNcomp ? '' : ' ' + a.ncomp}\nLOOKUP_TABLE default\n`);
          data(a.values, a.type);
          if (b.metadata) o.text('METADATA\nINFORMATION 1\nNAME L2_NORM_RANGE LOCATION vtkDataArray\nDATA 2 0 1\n\n');
          break;
        }
        case 'VECTORS':
        case 'NORMALS':
        case 'TENSORS':
        case 'TENSORS6':
          o.text(`${b.kind} ${pct(b.array.name)} ${LEGACY_NAME[b.array.type]}\n`);
          data(b.array.values, b.array.type);
          if (b.metadata) o.text('METADATA\nCOMPONENT_NAMES\nX\nY\nZ\n\n');
          break;
        case 'TEXTURE_COORDINATES':
          o.text(`TEXTURE_COORDINATES ${pct(b.array.name)} ${b.array.ncomp} ${LEGACY_NAME[b.array.type]}\n`);
          data(b.array.values, b.array.type);
          break;
        case 'COLOR_SCALARS':
          o.text(`COLOR_SCALARS ${pct(b.name)} ${b.ncomp}\n`);
          if (bin)
            data(
              Array.from(b.values, (v) => Math.round(v * 255)),
              'uint8',
            );
          else data(b.values, 'float32');
          break;
        case 'LOOKUP_TABLE':
          o.text(`LOOKUP_TABLE ${pct(b.name)} ${b.rgba.length / 4}\n`);
          if (bin)
            data(
              Array.from(b.rgba, (v) => Math.round(v * 255)),
              'uint8',
            );
          else data(b.rgba, 'float32');
          break;
        case 'FIELD':
          o.text(`FIELD ${pct(b.name)} ${b.arrays.length}\n`);
          fieldArrays(b.arrays, b.metadata);
          break;
        case 'GLOBAL_IDS':
          o.text(`GLOBAL_IDS ${pct(b.array.name)} ${LEGACY_NAME[b.array.type]}\n`);
          data(b.array.values, b.array.type);
          break;
        case 'STRINGS': {
          o.text(`FIELD Labels 1\n${pct(b.name)} 1 ${b.values.length} string\n`);
          if (bin) {
            for (const str of b.values) {
              const u = new TextEncoder().encode(str);
              if (u.length >= 64) throw new Error('test writer: short strings only');
              o.bytes(new Uint8Array([0xc0 | u.length]));
              o.bytes(u);
            }
            o.text('\n');
          } else {
            for (const str of b.values) o.text(pct(str) + '\n');
          }
          break;
        }
      }
    }
  };
  if (mesh.pointData) {
    o.text(`POINT_DATA ${npts}\n`);
    blocks(mesh.pointData);
  }
  if (mesh.cellData) {
    o.text(`CELL_DATA ${ncells}\n`);
    blocks(mesh.cellData);
  }
  return o.concat();
}

export function writeToff(
  points: ArrayLike<number>,
  scalars: ArrayLike<number>,
  cells: number[][],
  twoLineHeader = false,
): Uint8Array {
  const np = points.length / 3;
  let s = '# written by the zsweep loader tests\n';
  s += twoLineHeader ? `${np}\n${cells.length}\n` : `${np} ${cells.length}\n`;
  for (let i = 0; i < np; i++)
    s += `${num(points[3 * i])} ${num(points[3 * i + 1])} ${num(points[3 * i + 2])} ${num(scalars[i])}\n`;
  for (const c of cells) s += c.join(' ') + '\n';
  return new TextEncoder().encode(s);
}

// ---------------------------------------------------------------------------------------
// VTU

export interface VtuOptions {
  format: 'ascii' | 'binary' | 'appended';
  /** appended only. */
  encoding?: 'raw' | 'base64';
  compressed?: boolean;
  headerType?: 'UInt32' | 'UInt64';
  byteOrder?: 'LittleEndian' | 'BigEndian';
  pointType?: 'float32' | 'float64';
  idType?: 'int32' | 'int64';
  /** Compression block size in bytes (VTK's default is 32768; small ones test multi-block). */
  blockSize?: number;
}

export interface VtuMesh {
  points: ArrayLike<number>;
  cellTypes: ArrayLike<number>;
  cells: number[][];
  pointData?: NamedArray[];
  cellData?: NamedArray[];
}

function b64(bytes: Uint8Array): string {
  let s = '';
  for (let i = 0; i < bytes.length; i += 8192) s += String.fromCharCode(...bytes.subarray(i, i + 8192));
  return btoa(s);
}

function concatBytes(parts: Uint8Array[]): Uint8Array {
  const o = new Out();
  for (const p of parts) o.bytes(p);
  return o.concat();
}

export function writeVtu(mesh: VtuMesh, opts: VtuOptions): Uint8Array {
  const little = (opts.byteOrder ?? 'LittleEndian') === 'LittleEndian';
  const htype: NumType = (opts.headerType ?? 'UInt32') === 'UInt64' ? 'uint64' : 'uint32';
  const blockSize = opts.blockSize ?? 32768;
  const appended: Uint8Array[] = [];
  let appendedText = '';
  let appendedOffset = 0;

  /** Header + payload bytes of one array, as VTK lays them out (compressed or not). */
  const binaryParts = (raw: Uint8Array): { header: Uint8Array; body: Uint8Array } => {
    if (!opts.compressed) return { header: encodeValues([raw.length], htype, little), body: raw };
    const nblocks = Math.max(1, Math.ceil(raw.length / blockSize));
    const comp: Uint8Array[] = [];
    for (let i = 0; i < nblocks; i++) comp.push(zlibSync(raw.subarray(i * blockSize, Math.min(raw.length, (i + 1) * blockSize))));
    const last = raw.length - (nblocks - 1) * blockSize;
    const header = encodeValues([nblocks, blockSize, last === blockSize ? 0 : last, ...comp.map((c) => c.length)], htype, little);
    return { header, body: concatBytes(comp) };
  };

  const dataArray = (a: NamedArray, indent: string): string => {
    const attrs = `type="${VTU_NAME[a.type]}" Name="${a.name}"${a.ncomp !== 1 ? ` NumberOfComponents="${a.ncomp}"` : ''}`;
    if (opts.format === 'ascii') {
      return `${indent}<DataArray ${attrs} format="ascii">\n${indent}  ${textValues(a.values, a.type, 1e9).trim()}\n${indent}</DataArray>\n`;
    }
    const raw = encodeValues(a.values, a.type, little);
    const { header, body } = binaryParts(raw);
    if (opts.format === 'binary') {
      // Uncompressed: header and data in one base64 stream; compressed: two (as VTK writes).
      const text = opts.compressed ? b64(header) + b64(body) : b64(concatBytes([header, body]));
      return `${indent}<DataArray ${attrs} format="binary">\n${indent}  ${text}\n${indent}</DataArray>\n`;
    }
    const offset = appendedOffset;
    if ((opts.encoding ?? 'raw') === 'raw') {
      appended.push(header, body);
      appendedOffset += header.length + body.length;
    } else {
      const text = opts.compressed ? b64(header) + b64(body) : b64(concatBytes([header, body]));
      appendedText += text;
      appendedOffset += text.length;
    }
    return `${indent}<DataArray ${attrs} format="appended" offset="${offset}"/>\n`;
  };

  const ptype = opts.pointType ?? 'float32';
  const itype = opts.idType ?? 'int64';
  const offsets: number[] = [];
  let acc = 0;
  for (const c of mesh.cells) offsets.push((acc += c.length));
  let x = '<?xml version="1.0"?>\n<!-- written by the zsweep loader tests -->\n';
  x += `<VTKFile type="UnstructuredGrid" version="1.0" byte_order="${little ? 'LittleEndian' : 'BigEndian'}" header_type="${opts.headerType ?? 'UInt32'}"`;
  x += opts.compressed ? ' compressor="vtkZLibDataCompressor">\n' : '>\n';
  x += '  <UnstructuredGrid>\n';
  x += `    <Piece NumberOfPoints="${mesh.points.length / 3}" NumberOfCells="${mesh.cells.length}">\n`;
  x += '      <PointData>\n';
  for (const a of mesh.pointData ?? []) x += dataArray(a, '        ');
  x += '      </PointData>\n      <CellData>\n';
  for (const a of mesh.cellData ?? []) x += dataArray(a, '        ');
  x += '      </CellData>\n      <Points>\n';
  x += dataArray({ name: 'Points', type: ptype, ncomp: 3, values: mesh.points }, '        ');
  x += '      </Points>\n      <Cells>\n';
  x += dataArray({ name: 'connectivity', type: itype, ncomp: 1, values: mesh.cells.flat() }, '        ');
  x += dataArray({ name: 'offsets', type: itype, ncomp: 1, values: offsets }, '        ');
  x += dataArray({ name: 'types', type: 'uint8', ncomp: 1, values: mesh.cellTypes }, '        ');
  x += '      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n';
  const o = new Out();
  if (opts.format === 'appended') {
    const enc = opts.encoding ?? 'raw';
    o.text(x + `  <AppendedData encoding="${enc}">\n   _`);
    if (enc === 'raw') for (const p of appended) o.bytes(p);
    else o.text(appendedText);
    o.text('\n  </AppendedData>\n</VTKFile>\n');
  } else {
    o.text(x + '</VTKFile>\n');
  }
  return o.concat();
}
