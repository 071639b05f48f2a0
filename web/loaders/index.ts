/**
 * Mesh loading shared by the command line (Node) and the browser viewer: bytes in, typed
 * arrays out (no Node-only API). Formats (FORMATS below): TOFF; legacy VTK (unstructured and
 * structured datasets); VTK XML .vtu/.vti/.vts/.vtr; their parallel forms .pvtu/.pvti/.pvts/
 * .pvtr, .vtm multiblock and .pvd time series; Gmsh .msh 2.2 and 4.1.
 *
 * Files that name other files (collections) are loaded in two steps: referencedFiles()
 * lists what a file names, and loadMesh() takes those files' bytes in `related`, keyed by
 * their path relative to the main file's folder (resolveRelative). openMesh() does both with
 * a reader the caller supplies (fs under Node, fetch or a dropped folder in the browser).
 *
 * A file a collection names is parsed once per load, however often it is named; its errors
 * read "'piece' (named by 'parent'): ...". Exodus II, netCDF, HDF5, XDMF and PolyData are
 * recognised (extension, signature) and refused by name (NOT_READ).
 *
 * Scalars: see scalars.ts. Cells: see cells.ts. Errors are ZSweepError: PARSE_ERROR
 * (malformed), UNSUPPORTED_FORMAT (e.g. no 3D cell, a format not read), INVALID_MESH (ids out of range,
 * non-finite values, empty mesh), INVALID_ARGUMENT (a scalar or time step the file does not
 * have), MISSING_FILE (a piece, block or step a collection names is not given). Messages
 * name the file when `fileName` is given.
 */
import { ZSweepError } from '../core/errors';
import type { MeshData } from '../core/types';
import { parseCollection, collectionReferences } from './collection';
import type { CollectionFormat } from './collection';
import { parseGmsh } from './gmsh';
import { finalizeMesh } from './mesh';
import type { FinalizeOptions, ParsedMesh } from './mesh';
import { parseToff } from './toff';
import { parseLegacyVtk } from './vtk';
import { parseVtkXml, parseVtu, VTK_XML_TYPE } from './vtu';

/** Every format, by the file extensions that select it. */
export const FORMATS = {
  toff: ['off', 'toff'],
  vtk: ['vtk'],
  vtu: ['vtu'],
  vti: ['vti'],
  vts: ['vts'],
  vtr: ['vtr'],
  pvtu: ['pvtu'],
  pvti: ['pvti'],
  pvts: ['pvts'],
  pvtr: ['pvtr'],
  vtm: ['vtm'],
  pvd: ['pvd'],
  msh: ['msh'],
} as const;

export type MeshFormat = keyof typeof FORMATS;

/** The formats whose files name other files. */
export const COLLECTION_FORMATS: ReadonlySet<string> = new Set<CollectionFormat>(['pvtu', 'pvti', 'pvts', 'pvtr', 'vtm', 'pvd']);

function isCollection(f: MeshFormat): f is CollectionFormat {
  return COLLECTION_FORMATS.has(f);
}

/** For a file input's accept attribute: ".off,.toff,.vtk,...". */
export const MESH_FILE_ACCEPT = Object.values(FORMATS)
  .flat()
  .map((e) => `.${e}`)
  .join(',');

export interface LoadMeshOptions extends FinalizeOptions {
  /** Skips sniffing. */
  format?: MeshFormat;
  /** Used for its extension when format is not given, and in error messages. */
  fileName?: string;
  /**
   * The files a collection names, by their path relative to the main file's folder
   * (resolveRelative of the naming file's path and the reference as written).
   */
  related?: ReadonlyMap<string, Uint8Array>;
}

function startsWith(b: Uint8Array, at: number, s: string): boolean {
  if (at + s.length > b.length) return false;
  for (let i = 0; i < s.length; i++) if (b[at + i] !== s.charCodeAt(i)) return false;
  return true;
}

function formatOfExtension(fileName: string): MeshFormat | undefined {
  const ext = /\.([^./\\]+)$/.exec(fileName)?.[1]?.toLowerCase();
  if (!ext) return undefined;
  for (const [f, exts] of Object.entries(FORMATS)) if ((exts as readonly string[]).includes(ext)) return f as MeshFormat;
  return undefined;
}

/** The VTKFile type attribute's format, for an XML file without a known extension. */
function sniffXmlType(bytes: Uint8Array): MeshFormat {
  const head = new TextDecoder('latin1').decode(bytes.subarray(0, Math.min(bytes.length, 4096)));
  if (/<Xdmf[\s>/]/.test(head)) refuse('xdmf');
  const type = /<VTKFile[^>]*\btype\s*=\s*["']([A-Za-z]+)["']/.exec(head)?.[1];
  if (type === 'PolyData' || type === 'PPolyData') refuse('polydata');
  const byType = Object.entries(VTK_XML_TYPE).find(([, t]) => t === type)?.[0] as MeshFormat | undefined;
  return byType ?? 'vtu';
}

/**
 * Formats users have (issue 13) that zsweep does not read, refused by name instead of failing
 * as a TOFF or VTU parse: by extension, or by signature (netCDF "CDF\x01"/"CDF\x02", HDF5)
 * or XML root (<Xdmf>, VTKFile PolyData) whatever the name.
 */
const NOT_READ = {
  exodus: { exts: ['e', 'exo', 'ex2', 'g'], what: 'Exodus II files are not read yet' },
  netcdf: { exts: ['nc', 'ncdf'], what: 'netCDF files are not read yet' },
  hdf5: { exts: ['h5', 'hdf5', 'vtkhdf', 'hdf'], what: 'HDF5 files (including VTKHDF) are not read yet' },
  xdmf: { exts: ['xdmf', 'xmf'], what: 'XDMF files are not read yet' },
  polydata: { exts: ['vtp', 'pvtp'], what: 'PolyData (surfaces) files are not read: zsweep renders volumes' },
} as const;

function refuse(kind: keyof typeof NOT_READ): never {
  const reads = Object.values(FORMATS)
    .flat()
    .map((e) => `.${e}`)
    .join(' ');
  throw new ZSweepError('UNSUPPORTED_FORMAT', `${NOT_READ[kind].what} (zsweep reads: ${reads})`);
}

/** A format zsweep does not read, from a signature no format it reads can start with. */
function notReadBySignature(bytes: Uint8Array): keyof typeof NOT_READ | undefined {
  if (startsWith(bytes, 0, 'CDF\x01') || startsWith(bytes, 0, 'CDF\x02') || startsWith(bytes, 0, 'CDF\x05')) {
    // Exodus II is netCDF with its own dimensions (num_nodes, num_dim) in the header.
    const head = new TextDecoder('latin1').decode(bytes.subarray(0, Math.min(bytes.length, 4096)));
    return /num_nodes|num_dim|num_el_blk/.test(head) ? 'exodus' : 'netcdf';
  }
  if (startsWith(bytes, 0, '\x89HDF\r\n\x1a\n')) return 'hdf5';
  return undefined;
}

function notReadByExtension(fileName: string): keyof typeof NOT_READ | undefined {
  const ext = /\.([^./\\]+)$/.exec(fileName)?.[1]?.toLowerCase() ?? '';
  for (const [k, v] of Object.entries(NOT_READ))
    if ((v.exts as readonly string[]).includes(ext)) return k as keyof typeof NOT_READ;
  return undefined;
}

/**
 * Picks the format: from the file name's extension, else from the first bytes, else TOFF.
 * A format zsweep does not read (NOT_READ) is an UNSUPPORTED_FORMAT error naming it.
 */
export function detectFormat(bytes: Uint8Array, fileName?: string): MeshFormat {
  const bySignature = notReadBySignature(bytes);
  // The name may say more (netCDF-4 Exodus is HDF5): a name zsweep does not read wins.
  if (bySignature) refuse((fileName && notReadByExtension(fileName)) || bySignature);
  const byName = fileName ? formatOfExtension(fileName) : undefined;
  if (byName) return byName;
  const notRead = fileName ? notReadByExtension(fileName) : undefined;
  if (notRead) refuse(notRead);
  let p = 0;
  if (startsWith(bytes, 0, '\xef\xbb\xbf')) p = 3; // UTF-8 byte order mark
  if (startsWith(bytes, p, '# vtk DataFile')) return 'vtk';
  if (startsWith(bytes, p, '$MeshFormat')) return 'msh';
  while (p < bytes.length && (bytes[p] === 32 || bytes[p] === 9 || bytes[p] === 10 || bytes[p] === 13)) p++;
  if (startsWith(bytes, p, '<?xml') || startsWith(bytes, p, '<VTKFile') || startsWith(bytes, p, '<Xdmf'))
    return sniffXmlType(bytes);
  return 'toff';
}

function asBytes(data: ArrayBuffer | Uint8Array): Uint8Array {
  if (data instanceof Uint8Array) return data;
  if (data instanceof ArrayBuffer) return new Uint8Array(data);
  if (data != null && ArrayBuffer.isView(data)) {
    const v = data as ArrayBufferView;
    return new Uint8Array(v.buffer, v.byteOffset, v.byteLength);
  }
  throw new ZSweepError('INVALID_ARGUMENT', 'loadMesh takes an ArrayBuffer or a Uint8Array');
}

/**
 * `ref` as written in the file at `fromFile` (a path relative to the main file's folder, '/'
 * separated), as a normalised path relative to the main file's folder. Absolute paths and
 * URLs stay as they are.
 */
export function resolveRelative(fromFile: string, ref: string): string {
  const r = ref.replace(/\\/g, '/');
  if (r.startsWith('/') || /^[A-Za-z][A-Za-z0-9+.-]*:/.test(r)) return r;
  const dir = fromFile.replace(/\\/g, '/').split('/').slice(0, -1);
  const parts = [...dir];
  for (const seg of r.split('/')) {
    if (seg === '' || seg === '.') continue;
    if (seg === '..' && parts.length > 0 && parts[parts.length - 1] !== '..') parts.pop();
    else parts.push(seg);
  }
  return parts.join('/');
}

/** The base name of a path or URL, the key of the main file itself. */
export function baseName(path: string): string {
  return (
    path
      .replace(/\\/g, '/')
      .replace(/[?#].*$/, '')
      .split('/')
      .pop() ?? path
  );
}

/** Errors already naming the file they come from, so that outer collections do not name theirs too. */
const NAMED_ERRORS = new WeakSet<ZSweepError>();

/**
 * A file a collection names, parsed once for the whole load (`parsed`, by path): nested
 * collections naming the same files parse each once (they did once per naming: 8 files
 * named by each of 8 at 7 levels were parsed 8^7 times). Its errors name it and its namer.
 */
function openNamed(path: string, key: string, options: LoadMeshOptions, parsed: Map<string, ParsedMesh>): ParsedMesh {
  const done = parsed.get(path);
  if (done) return done;
  const b = options.related?.get(path);
  if (!b) throw new ZSweepError('MISSING_FILE', `'${path}', named by '${key}', was not found`);
  const format = detectFormat(b, path); // a format not read says so; the caller names the file
  let m: ParsedMesh;
  try {
    m = parseMeshFile(b, path, format, options, parsed);
  } catch (e) {
    if (!(e instanceof ZSweepError) || NAMED_ERRORS.has(e) || e.code === 'MISSING_FILE') throw e;
    const named = new ZSweepError(e.code, `'${path}' (named by '${key}'): ${e.message}`);
    NAMED_ERRORS.add(named);
    throw named;
  }
  parsed.set(path, m);
  return m;
}

/**
 * Parses one file (a collection parses the files it names, from options.related, through
 * `parsed`: the files parsed so far in this load).
 */
export function parseMeshFile(
  bytes: Uint8Array,
  key: string,
  format: MeshFormat,
  options: LoadMeshOptions,
  parsed = new Map<string, ParsedMesh>(),
): ParsedMesh {
  if (bytes.length === 0) throw new ZSweepError('PARSE_ERROR', 'the file is empty');
  switch (format) {
    case 'toff':
      return parseToff(bytes);
    case 'vtk':
      return parseLegacyVtk(bytes);
    case 'vtu':
      return parseVtu(bytes, { scalar: options.scalar });
    case 'vti':
    case 'vts':
    case 'vtr':
      return parseVtkXml(bytes, format, { scalar: options.scalar });
    case 'msh':
      return parseGmsh(bytes, { timeStep: options.timeStep });
    case 'pvtu':
    case 'pvti':
    case 'pvts':
    case 'pvtr':
    case 'vtm':
    case 'pvd':
      return parseCollection(bytes, key, format, {
        timeStep: options.timeStep,
        scalar: options.scalar,
        open: (path) => openNamed(path, key, options, parsed),
      });
    default:
      throw new ZSweepError(
        'INVALID_ARGUMENT',
        `unknown mesh format '${String(format)}'; expected one of ${Object.keys(FORMATS)
          .map((f) => `'${f}'`)
          .join(', ')}`,
      );
  }
}

function checkOptions(opts: LoadMeshOptions | null | undefined): LoadMeshOptions {
  if (opts === undefined || opts === null) return {};
  if (typeof opts !== 'object')
    throw new ZSweepError('INVALID_ARGUMENT', `loadMesh options must be an object, not ${typeof opts}`);
  if (opts.fileName !== undefined && typeof opts.fileName !== 'string')
    throw new ZSweepError('INVALID_ARGUMENT', 'loadMesh: fileName must be a string');
  if (opts.timeStep !== undefined && !(Number.isInteger(opts.timeStep) && opts.timeStep >= 0)) {
    throw new ZSweepError('INVALID_ARGUMENT', `loadMesh: timeStep must be a non-negative integer, not ${String(opts.timeStep)}`);
  }
  if (opts.higherOrder !== undefined && opts.higherOrder !== 'subdivide' && opts.higherOrder !== 'corners') {
    throw new ZSweepError(
      'INVALID_ARGUMENT',
      `loadMesh: higherOrder must be 'subdivide' or 'corners', not ${JSON.stringify(opts.higherOrder)}`,
    );
  }
  return opts;
}

/** Prefixes a loader error with the file's name (once). */
function named(e: unknown, fileName: string | undefined): unknown {
  if (!(e instanceof ZSweepError) || !fileName || e.message.startsWith(`${fileName}:`)) return e;
  return new ZSweepError(e.code, `${fileName}: ${e.message}`);
}

/** Parses a mesh file's bytes into MeshData, validated (see the module comment). */
export function loadMesh(data: ArrayBuffer | Uint8Array, opts?: LoadMeshOptions | null): MeshData {
  const options = checkOptions(opts);
  try {
    const bytes = asBytes(data);
    const format = options.format ?? detectFormat(bytes, options.fileName);
    const key = baseName(options.fileName ?? `mesh.${FORMATS[format]?.[0] ?? format}`);
    return finalizeMesh(parseMeshFile(bytes, key, format, options), options);
  } catch (e) {
    throw named(e, options.fileName);
  }
}

/**
 * The files a file names directly (pieces, blocks, the chosen time step), resolved relative
 * to the main file's folder; [] for a file that names none. `key` is the file's own path
 * relative to that folder (its base name for the main file).
 */
export function referencedFiles(bytes: Uint8Array, key: string, options: LoadMeshOptions = {}): string[] {
  let format: MeshFormat;
  try {
    format = options.format && key === baseName(options.fileName ?? key) ? options.format : detectFormat(bytes, key);
  } catch (e) {
    if (e instanceof ZSweepError && e.code === 'UNSUPPORTED_FORMAT') return []; // loadMesh refuses it (or leaves the block out)
    throw e;
  }
  if (!isCollection(format)) return [];
  return collectionReferences(bytes, key, format, { timeStep: options.timeStep }).map((r) => resolveRelative(key, r));
}

/** Reads a file by its path relative to the main file's folder. */
export type ReadRelated = (path: string) => Promise<Uint8Array>;

/** Most files one collection may pull in (pieces of all nested collections). */
export const MAX_RELATED_FILES = 10000;

/**
 * Loads a mesh and every file it names, recursively. `read(path)` reads a file named by a
 * collection (path relative to the main file's folder); a read that fails becomes a
 * MISSING_FILE error naming the file and the one that names it.
 */
export async function openMesh(main: Uint8Array, read: ReadRelated, opts?: LoadMeshOptions | null): Promise<MeshData> {
  const options = checkOptions(opts);
  const related = new Map<string, Uint8Array>(options.related ?? []);
  const root = baseName(options.fileName ?? 'mesh');
  try {
    const queue: [string, Uint8Array][] = [[root, main]];
    while (queue.length > 0) {
      const [key, bytes] = queue.shift()!;
      for (const ref of referencedFiles(bytes, key, { ...options, fileName: options.fileName ?? root })) {
        if (related.has(ref)) continue;
        if (related.size >= MAX_RELATED_FILES) {
          throw new ZSweepError('INVALID_MESH', `the collection names more than ${MAX_RELATED_FILES} files`);
        }
        let b: Uint8Array;
        try {
          b = await read(ref);
        } catch (e) {
          if (e instanceof ZSweepError && e.code !== 'MISSING_FILE') throw e;
          const why = e instanceof Error ? e.message : String(e);
          throw new ZSweepError('MISSING_FILE', `'${ref}', named by '${key}', cannot be read: ${why}`);
        }
        related.set(ref, b);
        queue.push([ref, b]);
      }
    }
  } catch (e) {
    throw named(e, options.fileName);
  }
  return loadMesh(main, { ...options, related });
}

export { parseToff, parseLegacyVtk, parseVtu };
