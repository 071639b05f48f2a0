/**
 * The `zsweep` command line (launched by bin/zsweep.js). Renders under Node with
 * the same WASM module and wrapper the browser uses. A bad argument or input
 * prints one line on stderr and exits with 2, leaving no partial output file.
 */
import { readFile, rename, stat, unlink, writeFile } from 'node:fs/promises';
import { basename, dirname, resolve } from 'node:path';
import { PNG } from 'pngjs';
import { rotateCamera } from '../core/camera';
import { ZSweepError } from '../core/errors';
import { ZSweepRenderer, parseCamera, parseTransferFunction } from '../core/renderer';
import type { CameraJSON, RenderStats, TransferFunctionJSON } from '../core/types';
import { loadMesh } from '../loaders';
import { USAGE, UsageError, parseArgs } from './args';
import type { RenderArgs } from './args';

/** Errors that mean "the user's input is wrong": exit status 2. */
const INPUT_CODES = new Set([
  'INVALID_ARGUMENT',
  'INVALID_MESH',
  'INVALID_TRANSFER_FUNCTION',
  'INVALID_CAMERA',
  'NO_MESH',
  'PARSE_ERROR',
  'UNSUPPORTED_FORMAT',
]);

/** A failure with the exit status it maps to. */
class CliError extends Error {
  constructor(
    message: string,
    readonly status: number,
  ) {
    super(message);
  }
}

function inputError(what: string, e: unknown): CliError {
  if (e instanceof CliError) return e;
  if (e instanceof ZSweepError) return new CliError(`${what}: ${e.message}`, INPUT_CODES.has(e.code) ? 2 : 1);
  return new CliError(`${what}: ${(e as Error)?.message ?? String(e)}`, 1);
}

async function readInput(flag: string, path: string): Promise<Buffer> {
  try {
    return await readFile(path);
  } catch (e) {
    const code = (e as NodeJS.ErrnoException).code;
    const why = code === 'ENOENT' ? 'no such file' : code === 'EISDIR' ? 'is a directory' : (e as Error).message;
    throw new CliError(`cannot read ${flag} ${JSON.stringify(path)}: ${why}`, 2);
  }
}

async function readJson(flag: string, path: string): Promise<unknown> {
  const text = (await readInput(flag, path)).toString('utf8');
  try {
    return JSON.parse(text);
  } catch (e) {
    throw new CliError(`${flag} ${JSON.stringify(path)} is not valid JSON: ${(e as Error).message}`, 2);
  }
}

async function checkOutputDir(flag: string, path: string): Promise<void> {
  const dir = dirname(resolve(path));
  let ok = false;
  try {
    ok = (await stat(dir)).isDirectory();
  } catch {
    ok = false;
  }
  if (!ok) throw new CliError(`${flag} ${JSON.stringify(path)}: directory ${JSON.stringify(dir)} does not exist`, 2);
}

/** Writes atomically: a temporary file in the same directory, then a rename. */
async function writeAtomic(path: string, data: Uint8Array | string): Promise<void> {
  const tmp = resolve(dirname(resolve(path)), `.${basename(path)}.${process.pid}.tmp`);
  try {
    await writeFile(tmp, data);
    await rename(tmp, path);
  } catch (e) {
    await unlink(tmp).catch(() => {});
    throw new CliError(`cannot write ${JSON.stringify(path)}: ${(e as Error).message}`, 1);
  }
}

export { rotateCamera };

function median(values: number[]): number {
  const s = [...values].sort((x, y) => x - y);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

function toPng(rgba: Uint8ClampedArray, width: number, height: number): Buffer {
  const png = new PNG({ width, height });
  png.data = Buffer.from(rgba.buffer, rgba.byteOffset, rgba.byteLength);
  // 8-bit RGB: the contract's alpha is not part of the picture (colour is over the background).
  return PNG.sync.write(png, { colorType: 2, inputColorType: 6, inputHasAlpha: true });
}

async function render(args: RenderArgs, out: (line: string) => void): Promise<void> {
  const [meshBytes, tfJson, camJson] = await Promise.all([
    readInput('MESH', args.mesh),
    readJson('--tf', args.tf),
    readJson('--camera', args.camera),
  ]);
  let tf: TransferFunctionJSON;
  let camera: CameraJSON;
  try {
    tf = parseTransferFunction(tfJson);
  } catch (e) {
    throw inputError(`--tf ${JSON.stringify(args.tf)}`, e);
  }
  try {
    camera = parseCamera(camJson);
  } catch (e) {
    throw inputError(`--camera ${JSON.stringify(args.camera)}`, e);
  }
  await checkOutputDir('--out', args.out);
  if (args.stats) await checkOutputDir('--stats', args.stats);

  let mesh;
  try {
    mesh = loadMesh(meshBytes, { fileName: args.mesh, scalar: args.scalar });
  } catch (e) {
    throw inputError(`MESH ${JSON.stringify(args.mesh)}`, e);
  }

  const renderer = await ZSweepRenderer.create().catch((e) => {
    throw inputError('cannot start the WebAssembly renderer', e);
  });
  try {
    let coreReport;
    try {
      coreReport = renderer.setMesh(mesh);
    } catch (e) {
      throw inputError(`MESH ${JSON.stringify(args.mesh)}`, e);
    }
    try {
      renderer.setTransferFunction(tf);
    } catch (e) {
      throw inputError(`--tf ${JSON.stringify(args.tf)}`, e);
    }
    try {
      renderer.setCamera(camera);
    } catch (e) {
      throw inputError(`--camera ${JSON.stringify(args.camera)}`, e);
    }
    try {
      renderer.setOptions({
        width: args.width,
        height: args.height,
        integrator: args.integrator,
        background: args.background,
        threads: args.threads,
      });
    } catch (e) {
      throw inputError('options', e);
    }

    const frames: (RenderStats & { frame: number; rotationDeg: number })[] = [];
    for (let f = 0; f < args.frames; f++) {
      const deg = f * args.rotate;
      if (f > 0 && args.rotate !== 0) {
        try {
          renderer.setCamera(rotateCamera(camera, deg));
        } catch (e) {
          throw inputError(`--camera rotated by ${deg} degrees`, e);
        }
      }
      let stats: RenderStats;
      try {
        stats = renderer.render();
      } catch (e) {
        throw inputError(`render of frame ${f + 1}`, e);
      }
      frames.push({ frame: f + 1, rotationDeg: deg, ...stats });
      out(
        `frame ${f + 1}/${args.frames}: ${args.width}x${args.height} ${args.integrator}, ` +
          `render ${stats.renderMs.toFixed(1)} ms (sort ${stats.sortMs.toFixed(1)} ms, ` +
          `order ${stats.orderReused ? 'reused' : 'new'}), ${stats.intersections} intersections, ` +
          `${stats.cellsKept}/${stats.cellsTotal} cells` +
          (stats.threadsUsed !== undefined && stats.threadsUsed > 1 ? `, ${stats.threadsUsed} threads` : ''),
      );
    }

    const png = toPng(renderer.readPixels(), renderer.width, renderer.height);
    if (args.stats) {
      const doc = {
        mesh: args.mesh,
        width: args.width,
        height: args.height,
        integrator: args.integrator,
        background: args.background,
        rotateDeg: args.rotate,
        threads: args.threads,
        loadReport: mesh.report,
        coreLoadReport: coreReport,
        frames,
        medianRenderMs: median(frames.map((s) => s.renderMs)),
      };
      await writeAtomic(args.stats, JSON.stringify(doc, null, 2) + '\n');
    }
    await writeAtomic(args.out, png);
    out(`wrote ${args.out}${args.stats ? ` and ${args.stats}` : ''}`);
  } finally {
    renderer.dispose();
  }
}

/** Runs the command line; returns the exit status. Never throws. */
export async function main(
  argv: string[],
  io: { out: (line: string) => void; err: (line: string) => void } = {
    out: (l) => process.stdout.write(l + '\n'),
    err: (l) => process.stderr.write(l + '\n'),
  },
): Promise<number> {
  try {
    const args = parseArgs(argv);
    if (args.command === 'help') {
      io.out(USAGE);
      return 0;
    }
    await render(args, io.out);
    return 0;
  } catch (e) {
    if (e instanceof UsageError) {
      io.err(`zsweep: ${e.message}`);
      return 2;
    }
    if (e instanceof CliError) {
      io.err(`zsweep: ${e.message.replace(/\s*\n\s*/g, ' ')}`);
      return e.status;
    }
    io.err(`zsweep: internal error: ${String((e as Error)?.message ?? e).replace(/\s*\n\s*/g, ' ')}`);
    return 1;
  }
}
