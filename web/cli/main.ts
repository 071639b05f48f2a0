/**
 * The `zsweep` command line (launched by bin/zsweep.js). Renders under Node with
 * the same WASM module and wrapper the browser uses. A bad argument or input
 * prints one line on stderr and exits with 2, leaving no output file behind.
 */
import { PNG } from 'pngjs';
import { frameBounds, rotateCamera } from '../core/camera';
import { defaultTransferFunction } from '../core/defaults';
import { ZSweepRenderer, parseCamera, parseTransferFunction } from '../core/renderer';
import type { CameraJSON, CoreLoadReport, MeshData, RenderStats, TransferFunctionJSON } from '../core/types';
import { USAGE, UsageError, parseArgs } from './args';
import type { RenderArgs } from './args';
import { formatInfo, infoJson } from './info';
import { CliError, inputError, readJson, readMesh } from './input';
import { checkDistinct, checkOutput, writeAll } from './output';

export { rotateCamera };

interface Io {
  out: (line: string) => void;
  err: (line: string) => void;
}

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

/**
 * The core's warnings (zero volume, cells that cancel). Inverted cells are not among them:
 * the core reorders them and the image is what the file means (the --stats report counts them).
 */
function coreWarnings(r: CoreLoadReport): string[] {
  return [...(r.warnings ?? [])];
}

function warn(io: Io, warnings: readonly string[]): void {
  for (const w of warnings) io.err(`warning: ${w.replace(/\s*\n\s*/g, ' ')}`);
}

/** Runs `f`, turning what it throws into a CliError about `label`. */
function about<T>(label: string, f: () => T): T {
  try {
    return f();
  } catch (e) {
    throw inputError(label, e);
  }
}

/** --tf and --camera as given, validated; undefined when not given (the defaults need the mesh). */
async function readScene(args: RenderArgs): Promise<{ tf?: TransferFunctionJSON; camera?: CameraJSON }> {
  const limit = args.maxInputBytes;
  const tfLabel = `--tf ${JSON.stringify(args.tf)}`;
  const camLabel = `--camera ${JSON.stringify(args.camera)}`;
  const [tfJson, camJson] = await Promise.all([
    args.tf === undefined ? undefined : readJson(tfLabel, args.tf, limit),
    args.camera === undefined ? undefined : readJson(camLabel, args.camera, limit),
  ]);
  return {
    tf: tfJson === undefined ? undefined : about(tfLabel, () => parseTransferFunction(tfJson)),
    camera: camJson === undefined ? undefined : about(camLabel, () => parseCamera(camJson)),
  };
}

/** The viewer's defaults for what was not given, each printed as one line of JSON. */
function defaults(args: RenderArgs, mesh: MeshData, given: { tf?: TransferFunctionJSON; camera?: CameraJSON }, io: Io) {
  let { tf, camera } = given;
  if (!tf) {
    tf = defaultTransferFunction(mesh.scalarRange, mesh.bounds);
    io.err(`default --tf: ${JSON.stringify(tf)}`);
  }
  if (!camera) {
    camera = frameBounds(mesh.bounds, { aspect: args.width / args.height });
    io.err(`default --camera: ${JSON.stringify(camera)}`);
  }
  return { tf, camera };
}

async function render(args: RenderArgs, io: Io): Promise<void> {
  await checkOutput('--out', args.out);
  if (args.stats) {
    await checkOutput('--stats', args.stats);
    await checkDistinct(['--out', args.out], ['--stats', args.stats]);
  }
  const scene = await readScene(args);
  const mesh = await readMesh(args);
  warn(io, mesh.report.warnings);
  const { tf, camera } = defaults(args, mesh, scene, io);
  const tfLabel = args.tf ? `--tf ${JSON.stringify(args.tf)}` : 'the default transfer function';
  const camLabel = args.camera ? `--camera ${JSON.stringify(args.camera)}` : 'the default camera';

  const renderer = await ZSweepRenderer.create().catch((e) => {
    throw inputError('cannot start the WebAssembly renderer', e);
  });
  try {
    const threads = Math.min(args.threads, renderer.maxThreads);
    if (threads < args.threads)
      io.err(`note: --threads ${args.threads} capped to ${threads}, the most this WebAssembly module runs`);
    const coreReport = about(`MESH ${JSON.stringify(args.mesh)}`, () => renderer.setMesh(mesh));
    warn(io, coreWarnings(coreReport));
    about(tfLabel, () => renderer.setTransferFunction(tf));
    about(camLabel, () => renderer.setCamera(camera));
    about('options', () =>
      renderer.setOptions({
        width: args.width,
        height: args.height,
        integrator: args.integrator,
        background: args.background,
        threads,
      }),
    );

    const frames: (RenderStats & { frame: number; rotationDeg: number })[] = [];
    for (let f = 0; f < args.frames; f++) {
      const deg = f * args.rotate;
      if (f > 0 && args.rotate !== 0)
        about(`${camLabel} rotated by ${deg} degrees`, () => renderer.setCamera(rotateCamera(camera, deg)));
      const stats = about(`render of frame ${f + 1}`, () => renderer.render());
      frames.push({ frame: f + 1, rotationDeg: deg, ...stats });
      io.out(
        `frame ${f + 1}/${args.frames}: ${args.width}x${args.height} ${args.integrator}, ` +
          `render ${stats.renderMs.toFixed(1)} ms (sort ${stats.sortMs.toFixed(1)} ms, ` +
          `order ${stats.orderReused ? 'reused' : 'new'}), ${stats.intersections} intersections, ` +
          `${stats.cellsKept}/${stats.cellsTotal} cells` +
          (stats.threadsUsed !== undefined && stats.threadsUsed > 1 ? `, ${stats.threadsUsed} threads` : ''),
      );
    }

    const files: [string, Uint8Array | string][] = [[args.out, toPng(renderer.readPixels(), renderer.width, renderer.height)]];
    if (args.stats) {
      const doc = {
        mesh: args.mesh,
        width: args.width,
        height: args.height,
        integrator: args.integrator,
        background: args.background,
        rotateDeg: args.rotate,
        threads,
        transferFunction: tf,
        camera,
        loadReport: mesh.report,
        coreLoadReport: coreReport,
        frames,
        medianRenderMs: median(frames.map((s) => s.renderMs)),
      };
      files.push([args.stats, JSON.stringify(doc, null, 2) + '\n']);
    }
    await writeAll(files);
    io.out(`wrote ${files.map(([p]) => p).join(' and ')}`);
  } finally {
    renderer.dispose();
  }
}

/** Runs the command line; returns the exit status. Never throws. */
export async function main(
  argv: string[],
  io: Io = {
    out: (l) => process.stdout.write(l + '\n'),
    err: (l) => process.stderr.write(l + '\n'),
  },
): Promise<number> {
  const oneLine = (s: string): string => s.replace(/\s*\n\s*/g, ' ');
  try {
    const args = parseArgs(argv);
    if (args.command === 'help') {
      io.out(USAGE);
      return 0;
    }
    if (args.command === 'info') {
      const mesh = await readMesh(args, { arrayRanges: true });
      warn(io, mesh.report.warnings);
      io.out(args.json ? JSON.stringify(infoJson(args.mesh, mesh), null, 2) : formatInfo(args.mesh, mesh));
      return 0;
    }
    await render(args, io);
    return 0;
  } catch (e) {
    if (e instanceof UsageError) {
      io.err(`zsweep: ${e.message}`);
      return 2;
    }
    if (e instanceof CliError) {
      io.err(`zsweep: ${oneLine(e.message)}`);
      return e.status;
    }
    io.err(`zsweep: internal error: ${oneLine(String((e as Error)?.message ?? e))}`);
    return 1;
  }
}
