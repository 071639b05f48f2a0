/**
 * Reading the CLI's inputs from disk with a size limit: a device or a pipe that never ends
 * (/dev/zero, `<(yes)`) is read in chunks with a running count and refused once it passes
 * the limit, so memory stays bounded by the limit. Meshes and the files a collection names
 * go through openMesh (web/loaders) with the same reader.
 */
import { constants } from 'node:fs';
import { open, stat } from 'node:fs/promises';
import { dirname, isAbsolute, resolve } from 'node:path';
import { ZSweepError } from '../core/errors';
import type { ZSweepErrorCode } from '../core/errors';
import type { MeshData } from '../core/types';
import { openMesh } from '../loaders';
import { DEFAULT_MAX_JSON_BYTES, DEFAULT_MAX_MESH_BYTES } from './args';
import type { MeshArgs } from './args';

/** A failure with the exit status it maps to (2: the user's input, 1: internal). */
export class CliError extends Error {
  constructor(
    message: string,
    readonly status: number,
  ) {
    super(message);
  }
}

/** A file that cannot be read, or is larger than the limit (`tooLarge`). */
class ReadFailure extends CliError {
  constructor(
    label: string,
    readonly reason: string,
    readonly tooLarge = false,
  ) {
    super(tooLarge ? `${label}: ${reason}` : `cannot read ${label}: ${reason}`, 2);
  }
}

/** Bytes read per call from a stream, and the largest single read (fs.read's own limit is 2 GiB - 1). */
const CHUNK = 1 << 20;
const MAX_READ = 1 << 30;

/** A read failure, as a phrase: "no such file", "is a directory", ... */
function why(e: unknown): string {
  const code = (e as NodeJS.ErrnoException).code;
  if (code === 'ENOENT') return 'no such file';
  if (code === 'EISDIR') return 'is a directory';
  if (code === 'EACCES') return 'permission denied';
  return (e as Error).message;
}

/** The limit's phrase in an error message. */
function limitText(limit: number): string {
  return `more than ${limit} bytes, the input limit (--max-input-bytes raises it)`;
}

/** What a file that is not a regular one is, as a phrase. */
function kind(st: {
  isDirectory(): boolean;
  isFIFO(): boolean;
  isSocket(): boolean;
  isCharacterDevice(): boolean;
  isBlockDevice(): boolean;
}): string {
  if (st.isDirectory()) return 'is a directory';
  if (st.isFIFO()) return 'is a pipe (FIFO), not a regular file';
  if (st.isSocket()) return 'is a socket, not a regular file';
  return 'is a device, not a regular file';
}

/**
 * Reads a file whole, at most `limit` bytes; more is a ReadFailure (status 2) naming `label`. A
 * regular file is read into one buffer of its size; a stream in 1 MiB chunks. `regularOnly`
 * (the files a collection names): anything else is refused before it is opened, and the open
 * does not block, since opening a FIFO waits for a writer that may never come.
 */
export async function readLimited(label: string, path: string, limit: number, regularOnly = false): Promise<Buffer> {
  let fh;
  try {
    if (regularOnly) {
      const st = await stat(path);
      if (!st.isFile()) throw new ReadFailure(label, kind(st));
    }
    fh = await open(path, regularOnly ? constants.O_RDONLY | constants.O_NONBLOCK : 'r');
  } catch (e) {
    if (e instanceof CliError) throw e;
    throw new ReadFailure(label, why(e));
  }
  try {
    const st = await fh.stat();
    if (st.isDirectory() || (regularOnly && !st.isFile())) throw new ReadFailure(label, kind(st));
    if (st.isFile() && st.size > limit) throw new ReadFailure(label, `${limitText(limit)}; the file has ${st.size}`, true);
    // One byte more than expected tells a file that grows from one read to its end.
    let buf = Buffer.allocUnsafe(st.isFile() ? st.size + 1 : Math.min(CHUNK, limit + 1));
    const chunks: Buffer[] = [];
    let used = 0;
    let total = 0;
    for (;;) {
      if (used === buf.length) {
        chunks.push(buf);
        buf = Buffer.allocUnsafe(Math.min(CHUNK, limit + 1 - total));
        used = 0;
      }
      const { bytesRead } = await fh.read(buf, used, Math.min(buf.length - used, MAX_READ), null);
      if (bytesRead === 0) break;
      used += bytesRead;
      total += bytesRead;
      if (total > limit) throw new ReadFailure(label, limitText(limit), true);
    }
    chunks.push(buf.subarray(0, used));
    return chunks.length === 1 ? chunks[0] : Buffer.concat(chunks, total);
  } catch (e) {
    if (e instanceof CliError) throw e;
    throw new ReadFailure(label, why(e));
  } finally {
    await fh.close();
  }
}

/** Reads and parses a JSON input (--tf, --camera). */
export async function readJson(label: string, path: string, maxBytes = DEFAULT_MAX_JSON_BYTES): Promise<unknown> {
  const bytes = await readLimited(label, path, maxBytes);
  try {
    return JSON.parse(bytes.toString('utf8'));
  } catch (e) {
    // A RangeError: more characters than a JavaScript string holds (only past a raised limit).
    const what = e instanceof RangeError ? 'too large for a JavaScript string' : (e as Error).message;
    throw new CliError(`${label} is not valid JSON: ${what}`, 2);
  }
}

/** ZSweepError codes that mean "the user's input is wrong" (or too large): exit status 2. */
const INPUT_CODES = new Set<ZSweepErrorCode>([
  'INVALID_ARGUMENT',
  'INVALID_MESH',
  'INVALID_TRANSFER_FUNCTION',
  'INVALID_CAMERA',
  'NO_MESH',
  'PARSE_ERROR',
  'UNSUPPORTED_FORMAT',
  'MISSING_FILE',
  'OUT_OF_MEMORY',
]);

/**
 * A CliError for a failure concerning `label` (e.g. `--tf "a.json"`). `named`: the message
 * already names the file (loadMesh prefixes it), so the label is not repeated. A RangeError
 * ("Invalid typed array length", "Invalid string length") is JavaScript refusing a size the
 * input asked for: the input's fault, status 2.
 */
export function inputError(label: string, e: unknown, named?: string): CliError {
  if (e instanceof CliError) return e;
  const msg = (e as Error)?.message ?? String(e);
  const text = named && msg.startsWith(`${named}:`) ? msg : `${label}: ${msg}`;
  if (e instanceof ZSweepError) return new CliError(text, INPUT_CODES.has(e.code) ? 2 : 1);
  if (e instanceof RangeError) return new CliError(`${label}: the file asks for more memory than JavaScript allows (${msg})`, 2);
  return new CliError(text, 1);
}

/** Loads MESH and every file it names, from disk, relative to MESH's folder. */
export async function readMesh(args: MeshArgs, extra: { arrayRanges?: boolean } = {}): Promise<MeshData> {
  const label = `MESH ${JSON.stringify(args.mesh)}`;
  const limit = args.maxInputBytes ?? DEFAULT_MAX_MESH_BYTES;
  const main = await readLimited(label, args.mesh, limit);
  let total = main.length;
  const folder = dirname(args.mesh);
  const read = async (ref: string): Promise<Uint8Array> => {
    if (/^[A-Za-z][A-Za-z0-9+.-]+:/.test(ref))
      throw new ZSweepError('MISSING_FILE', `'${ref}' is a URL; the command line reads files only`);
    const path = isAbsolute(ref) ? ref : resolve(folder, ref);
    let b: Buffer;
    try {
      b = await readLimited(`'${ref}'`, path, limit - total, true);
    } catch (e) {
      // The limit holds for the mesh and its files together; openMesh names a file it cannot read.
      if (e instanceof ReadFailure && e.tooLarge) {
        throw new ZSweepError('INVALID_ARGUMENT', `'${ref}': the mesh and the files it names have ${limitText(limit)}`);
      }
      throw new Error(e instanceof ReadFailure ? e.reason : why(e));
    }
    total += b.length;
    return b;
  };
  try {
    return await openMesh(main, read, {
      fileName: args.mesh,
      scalar: args.scalar,
      timeStep: args.timeStep,
      higherOrder: args.cornersOnly ? 'corners' : 'subdivide',
      arrayRanges: extra.arrayRanges,
    });
  } catch (e) {
    throw inputError(label, e, args.mesh);
  }
}
