/**
 * Mesh loading shared by the command line (Node) and the browser viewer: bytes in, typed
 * arrays out (no Node-only API). Formats: TOFF, legacy VTK UNSTRUCTURED_GRID (ASCII/BINARY,
 * 2.0-5.1) and VTK XML UnstructuredGrid (.vtu).
 *
 * Scalars: `report.availableScalars` lists every one-component point and cell array by its
 * plain name; a name used by both a point and a cell array appears as "name (point)" and
 * "name (cell)". `options.scalar` takes either form. Default: the first one-component point
 * array, else the first cell array averaged to points (reported in `report.conversions`),
 * else 0 everywhere (reported in `report.warnings`). TOFF's one scalar is named "scalar".
 *
 * Errors are ZSweepError: PARSE_ERROR (malformed), UNSUPPORTED_FORMAT (e.g. a cell type
 * zsweep does not render), INVALID_MESH (ids out of range, non-finite values, empty mesh),
 * INVALID_ARGUMENT (a scalar name the file does not have).
 */
import { ZSweepError } from '../core/errors';
import type { MeshData } from '../core/types';
import { finalizeMesh } from './mesh';
import type { ParsedMesh } from './mesh';
import { parseToff } from './toff';
import { parseLegacyVtk } from './vtk';
import { parseVtu } from './vtu';

export type MeshFormat = 'toff' | 'vtk' | 'vtu';

export interface LoadMeshOptions {
  /** Skips sniffing. */
  format?: MeshFormat;
  /** Used for its extension (.off/.toff, .vtk, .vtu) when format is not given. */
  fileName?: string;
  /** The scalar to render, as listed in report.availableScalars. */
  scalar?: string;
  /**
   * Keep the corner nodes of quadratic cells (VTK 24 -> 10, 25 -> 12, 26 -> 13, 27 -> 14,
   * 29 -> 12) instead of rejecting them; points left unused are dropped. Reported.
   */
  linearizeQuadratic?: boolean;
}

function startsWith(b: Uint8Array, at: number, s: string): boolean {
  if (at + s.length > b.length) return false;
  for (let i = 0; i < s.length; i++) if (b[at + i] !== s.charCodeAt(i)) return false;
  return true;
}

/** Picks the format: from the file name's extension, else from the first bytes, else TOFF. */
export function detectFormat(bytes: Uint8Array, fileName?: string): MeshFormat {
  if (fileName) {
    const ext = /\.([^./\\]+)$/.exec(fileName)?.[1]?.toLowerCase();
    if (ext === 'vtk') return 'vtk';
    if (ext === 'vtu') return 'vtu';
    if (ext === 'off' || ext === 'toff') return 'toff';
  }
  let p = 0;
  if (startsWith(bytes, 0, '\xef\xbb\xbf')) p = 3; // UTF-8 byte order mark
  if (startsWith(bytes, p, '# vtk DataFile')) return 'vtk';
  while (p < bytes.length && (bytes[p] === 32 || bytes[p] === 9 || bytes[p] === 10 || bytes[p] === 13)) p++;
  if (startsWith(bytes, p, '<?xml') || startsWith(bytes, p, '<VTKFile')) return 'vtu';
  return 'toff';
}

function asBytes(data: ArrayBuffer | Uint8Array): Uint8Array {
  if (data instanceof Uint8Array) return data;
  if (data instanceof ArrayBuffer) return new Uint8Array(data);
  if (ArrayBuffer.isView(data)) {
    const v = data as ArrayBufferView;
    return new Uint8Array(v.buffer, v.byteOffset, v.byteLength);
  }
  throw new ZSweepError('INVALID_ARGUMENT', 'loadMesh takes an ArrayBuffer or a Uint8Array');
}

/** Parses a mesh file's bytes into MeshData, validated (see the module comment). */
export function loadMesh(data: ArrayBuffer | Uint8Array, options: LoadMeshOptions = {}): MeshData {
  const bytes = asBytes(data);
  const format = options.format ?? detectFormat(bytes, options.fileName);
  let parsed: ParsedMesh;
  switch (format) {
    case 'toff':
      parsed = parseToff(bytes);
      break;
    case 'vtk':
      parsed = parseLegacyVtk(bytes);
      break;
    case 'vtu':
      parsed = parseVtu(bytes);
      break;
    default:
      throw new ZSweepError('INVALID_ARGUMENT', `unknown mesh format '${String(format)}'; expected 'toff', 'vtk' or 'vtu'`);
  }
  return finalizeMesh(parsed, options);
}

export { parseToff, parseLegacyVtk, parseVtu };
