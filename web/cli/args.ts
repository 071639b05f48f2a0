/** Command-line parsing for `zsweep`. Every problem is a UsageError with one line of text. */
import { LIMITS, OPTION_DEFAULTS } from '../core/abi';
import type { IntegratorName } from '../core/types';

/** A bad argument: the CLI prints its message on one line and exits with status 2. */
export class UsageError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'UsageError';
  }
}

/** Input limits (bytes): a mesh with the files it names, and a JSON file (--tf, --camera). */
export const DEFAULT_MAX_MESH_BYTES = 2 ** 31; // 2 GiB: WebAssembly's 4 GB memory must also hold the core's copy
export const DEFAULT_MAX_JSON_BYTES = 2 ** 24; // 16 MiB
/** The largest --max-input-bytes: Node's largest Buffer. */
export const MAX_INPUT_BYTES = 2 ** 32 - 1;

export const USAGE = `Usage:
  zsweep render MESH --out OUT.png [--tf TF.json] [--camera CAM.json] [--size W H] [options]
  zsweep info MESH [--json] [options]
  zsweep --help

Renders an unstructured volume mesh exactly with the ZSweep algorithm, as the WebAssembly
module does in a browser. MESH: TOFF .off, legacy VTK .vtk, VTK XML .vtu/.vti/.vts/.vtr,
their collections .pvtu/.pvti/.pvts/.pvtr/.vtm/.pvd (the files they name are read from
disk, relative to MESH), Gmsh .msh.

Options of render:
  --out FILE             PNG to write (8-bit RGB); written only when every frame succeeds
  --tf FILE              transfer function JSON: {"points": [[s, r, g, b, tau], ...], "scale"?}
                         (default: the viewer's, over the scalar's range; printed on stderr)
  --camera FILE          camera JSON: {"eye", "target", "up", "projection": "orthographic",
                         "height"} or {..., "projection": "perspective", "fovy"}
                         (default: the viewer's, framing the mesh bounds; printed on stderr)
  --size W H             image size in pixels (default ${OPTION_DEFAULTS.width} ${OPTION_DEFAULTS.height})
  --integrator NAME      exact (default), paper (the seed paper's approximation) or
                         table (pre-integrated weights, error <= 6e-4 of a piece's opacity)
  --background R,G,B     background colour, each in [0, 1] (default 0,0,0)
  --threads N            image tiles rendered in parallel (default 1); more than the
                         WebAssembly module runs (5 with the pthread module under Node, else
                         1) is capped, with a note on stderr; a small image may use fewer
  --frames N             render N frames (default 1); the PNG is the last frame
  --rotate DEG           turn the camera by DEG degrees (-360..360) about the target, around
                         its up vector, before each frame after the first (default 0)
  --stats FILE           write JSON: load reports, TF and camera, per-frame stats, median renderMs

Options of info:
  --json                 print the load report as JSON (with the bounds and scalar range)

Options of both:
  --scalar NAME          array to render, by ParaView's label: "p", "U (Magnitude)", "U (X)"
                         (default: the first point scalar, else a vector's magnitude, else
                         the first cell array, else the constant 0)
  --time-step N          time step to read, of a file with several (.pvd, Gmsh; from 0)
  --corners-only         quadratic and higher-order cells: their corners only (default:
                         subdivided at their nodes)
  --max-input-bytes N    the most bytes read from any input file: the mesh with the files it
                         names together, and each JSON file (default 2 GiB for the mesh,
                         16 MiB for a JSON file)
  -h, --help             show this help

Warnings (cells left out, arrays converted, ...) are printed on stderr, one line each,
starting with "warning:". Exit status: 0 on success, 2 for a bad argument or input file,
1 for an internal error.`;

/** Options shared by render and info: how the mesh is read. */
export interface MeshArgs {
  mesh: string;
  scalar?: string;
  timeStep?: number;
  cornersOnly: boolean;
  /** --max-input-bytes, when given. */
  maxInputBytes?: number;
}

export interface RenderArgs extends MeshArgs {
  command: 'render';
  tf?: string;
  camera?: string;
  width: number;
  height: number;
  out: string;
  integrator: IntegratorName;
  background: [number, number, number];
  frames: number;
  rotate: number;
  threads: number;
  stats?: string;
}

export interface InfoArgs extends MeshArgs {
  command: 'info';
  json: boolean;
}

export type CliArgs = RenderArgs | InfoArgs | { command: 'help' };

function integer(flag: string, v: string | undefined, min: number, max: number): number {
  const what = min === 0 ? 'a non-negative integer' : 'a positive integer';
  if (v === undefined || !/^\d+$/.test(v)) throw new UsageError(`${flag} needs ${what}, got ${JSON.stringify(v ?? '')}`);
  const n = Number(v);
  if (n < min || n > max) throw new UsageError(`${flag} must be between ${min} and ${max}, got ${v}`);
  return n;
}

function finite(flag: string, v: string | undefined): number {
  const n = v === undefined || v.trim() === '' ? NaN : Number(v);
  if (!Number.isFinite(n)) throw new UsageError(`${flag} needs a finite number, got ${JSON.stringify(v ?? '')}`);
  return n;
}

function background(v: string): [number, number, number] {
  const parts = v.split(',');
  if (parts.length !== 3) throw new UsageError(`--background needs r,g,b (three numbers in [0, 1]), got ${JSON.stringify(v)}`);
  const bg = parts.map((p) => finite('--background', p));
  if (bg.some((c) => c < 0 || c > 1)) throw new UsageError(`--background values must be in [0, 1], got ${JSON.stringify(v)}`);
  return bg as [number, number, number];
}

/** The options each command takes; flags take no value. */
const OPTIONS: Record<'render' | 'info', { values: string[]; flags: string[] }> = {
  render: {
    values: [
      '--tf',
      '--camera',
      '--size',
      '--out',
      '--stats',
      '--integrator',
      '--background',
      '--frames',
      '--rotate',
      '--threads',
    ],
    flags: [],
  },
  info: { values: [], flags: ['--json'] },
};
const MESH_VALUES = ['--scalar', '--time-step', '--max-input-bytes'];
const MESH_FLAGS = ['--corners-only'];

/** Parses argv (without node and the script). */
export function parseArgs(argv: string[]): CliArgs {
  if (argv.length === 0) throw new UsageError('missing command; try "zsweep --help"');
  if (argv.includes('-h') || argv.includes('--help')) return { command: 'help' };
  const [command, ...rest] = argv;
  if (command !== 'render' && command !== 'info')
    throw new UsageError(`unknown command ${JSON.stringify(command)}; try "zsweep --help"`);
  const takesValue = new Set([...OPTIONS[command].values, ...MESH_VALUES]);
  const isFlag = new Set([...OPTIONS[command].flags, ...MESH_FLAGS]);

  const positional: string[] = [];
  const given = new Map<string, string[]>();
  for (let i = 0; i < rest.length; i++) {
    const a = rest[i];
    if (!a.startsWith('--')) {
      positional.push(a);
      continue;
    }
    if (given.has(a)) throw new UsageError(`${a} given twice`);
    if (isFlag.has(a)) {
      given.set(a, []);
      continue;
    }
    if (!takesValue.has(a)) throw new UsageError(`unknown option ${a} for ${command}; try "zsweep --help"`);
    const n = a === '--size' ? 2 : 1;
    const values = rest.slice(i + 1, i + 1 + n);
    if (values.length < n || values.some((v) => v.startsWith('--') && v.length > 2))
      throw new UsageError(`${a} needs ${n === 2 ? 'two values' : 'a value'}`);
    given.set(a, values);
    i += n;
  }
  if (positional.length === 0) throw new UsageError(`${command} needs a MESH file`);
  if (positional.length > 1) throw new UsageError(`unexpected argument ${JSON.stringify(positional[1])}`);

  const value = (flag: string): string | undefined => given.get(flag)?.[0];
  // A file name: never empty (`--out ""` would name the current directory's nothing).
  const path = (flag: string): string | undefined => {
    const v = value(flag);
    if (v === '') throw new UsageError(`${flag} needs a file name, got ""`);
    return v;
  };
  const mesh: MeshArgs = {
    mesh: positional[0],
    scalar: value('--scalar'),
    timeStep: given.has('--time-step') ? integer('--time-step', value('--time-step'), 0, 2 ** 31 - 1) : undefined,
    cornersOnly: given.has('--corners-only'),
    maxInputBytes: given.has('--max-input-bytes')
      ? integer('--max-input-bytes', value('--max-input-bytes'), 1, MAX_INPUT_BYTES)
      : undefined,
  };
  if (mesh.mesh === '') throw new UsageError('MESH needs a file name, got ""');
  if (command === 'info') return { command, ...mesh, json: given.has('--json') };

  const out = path('--out');
  if (out === undefined) throw new UsageError('render needs --out');
  // The only image format written: a .jpg holding PNG bytes would mislead every program.
  if (!/\.png$/i.test(out))
    throw new UsageError(`--out must name a .png file (the only format written), got ${JSON.stringify(out)}`);
  const [w, h] = given.get('--size') ?? [String(OPTION_DEFAULTS.width), String(OPTION_DEFAULTS.height)];
  const integrator = value('--integrator') ?? 'exact';
  if (integrator !== 'exact' && integrator !== 'paper' && integrator !== 'table') {
    throw new UsageError(`--integrator must be exact, paper or table, got ${JSON.stringify(integrator)}`);
  }
  const rotate = given.has('--rotate') ? finite('--rotate', value('--rotate')) : 0;
  if (Math.abs(rotate) > 360) throw new UsageError(`--rotate must be between -360 and 360 degrees, got ${value('--rotate')}`);
  if (given.has('--rotate') && !given.has('--frames'))
    throw new UsageError('--rotate needs --frames N (N > 1) to have an effect');
  const stats = path('--stats');
  return {
    command,
    ...mesh,
    tf: path('--tf'),
    camera: path('--camera'),
    width: integer('--size W', w, 1, LIMITS.maxImageSize),
    height: integer('--size H', h, 1, LIMITS.maxImageSize),
    out,
    integrator,
    background: given.has('--background') ? background(value('--background')!) : [0, 0, 0],
    frames: given.has('--frames') ? integer('--frames', value('--frames'), 1, 100000) : 1,
    rotate,
    threads: given.has('--threads') ? integer('--threads', value('--threads'), 1, LIMITS.maxThreads) : OPTION_DEFAULTS.threads,
    stats,
  };
}
