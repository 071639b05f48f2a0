/** Command-line parsing for `zsweep`. Every problem is a UsageError with one line of text. */
import type { IntegratorName } from '../core/types';

/** A bad argument: the CLI prints its message on one line and exits with status 2. */
export class UsageError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'UsageError';
  }
}

export const USAGE = `Usage:
  zsweep render MESH --tf TF.json --camera CAM.json --size W H --out OUT.png [options]
  zsweep --help

Renders an unstructured volume mesh (TOFF .off, legacy VTK .vtk, VTK XML .vtu)
exactly with the ZSweep algorithm, as the WebAssembly module does in a browser.

Options of render:
  --tf FILE              transfer function JSON: {"points": [[s, r, g, b, tau], ...], "scale"?}
  --camera FILE          camera JSON: {"eye", "target", "up", "projection": "orthographic",
                         "height"} or {..., "projection": "perspective", "fovy"}
  --size W H             image size in pixels
  --out FILE             PNG to write (8-bit RGB); written only when every frame succeeds
  --integrator NAME      exact (default), paper (the seed paper's approximation) or
                         table (pre-integrated weights, error <= 6e-4 of a piece's opacity)
  --background R,G,B     background colour, each in [0, 1] (default 0,0,0)
  --scalar NAME          point (or cell) array to render (default: the first point scalar)
  --threads N            image tiles rendered in parallel (default 1; under Node the
                         pthread module allows up to 5)
  --frames N             render N frames (default 1); the PNG is the last frame
  --rotate DEG           turn the camera by DEG degrees about the target, around its up
                         vector, before each frame after the first (default 0)
  --stats FILE           write JSON: load reports, per-frame stats, median renderMs
  -h, --help             show this help

Exit status: 0 on success, 2 for a bad argument or input file, 1 for other failures.`;

export interface RenderArgs {
  command: 'render';
  mesh: string;
  tf: string;
  camera: string;
  width: number;
  height: number;
  out: string;
  integrator: IntegratorName;
  background: [number, number, number];
  scalar?: string;
  frames: number;
  rotate: number;
  threads: number;
  stats?: string;
}

export type CliArgs = RenderArgs | { command: 'help' };

function positiveInt(flag: string, v: string | undefined, max: number): number {
  if (v === undefined || !/^\d+$/.test(v)) throw new UsageError(`${flag} needs a positive integer, got ${JSON.stringify(v ?? '')}`);
  const n = Number(v);
  if (n < 1 || n > max) throw new UsageError(`${flag} must be between 1 and ${max}, got ${v}`);
  return n;
}

function finite(flag: string, v: string | undefined): number {
  const n = v === undefined || v.trim() === '' ? NaN : Number(v);
  if (!Number.isFinite(n)) throw new UsageError(`${flag} needs a finite number, got ${JSON.stringify(v ?? '')}`);
  return n;
}

/** Parses argv (without node and the script). */
export function parseArgs(argv: string[]): CliArgs {
  if (argv.length === 0) throw new UsageError('missing command; try "zsweep --help"');
  if (argv.includes('-h') || argv.includes('--help')) return { command: 'help' };
  const [command, ...rest] = argv;
  if (command !== 'render') throw new UsageError(`unknown command ${JSON.stringify(command)}; try "zsweep --help"`);

  const seen = new Set<string>();
  const positional: string[] = [];
  const opt: Partial<RenderArgs> = {};
  for (let i = 0; i < rest.length; i++) {
    const a = rest[i];
    if (!a.startsWith('--')) {
      positional.push(a);
      continue;
    }
    if (seen.has(a)) throw new UsageError(`${a} given twice`);
    seen.add(a);
    const value = (): string => {
      const v = rest[++i];
      if (v === undefined || (v.startsWith('--') && v.length > 2)) throw new UsageError(`${a} needs a value`);
      return v;
    };
    switch (a) {
      case '--tf':
        opt.tf = value();
        break;
      case '--camera':
        opt.camera = value();
        break;
      case '--out':
        opt.out = value();
        break;
      case '--stats':
        opt.stats = value();
        break;
      case '--scalar':
        opt.scalar = value();
        break;
      case '--size': {
        const w = rest[i + 1];
        const h = rest[i + 2];
        i += 2;
        opt.width = positiveInt('--size W', w, 16384);
        opt.height = positiveInt('--size H', h, 16384);
        break;
      }
      case '--integrator': {
        const v = value();
        if (v !== 'exact' && v !== 'paper' && v !== 'table')
          throw new UsageError(`--integrator must be exact, paper or table, got ${JSON.stringify(v)}`);
        opt.integrator = v;
        break;
      }
      case '--background': {
        const v = value();
        const parts = v.split(',');
        if (parts.length !== 3) throw new UsageError(`--background needs r,g,b (three numbers in [0, 1]), got ${JSON.stringify(v)}`);
        const bg = parts.map((p) => finite('--background', p));
        if (bg.some((c) => c < 0 || c > 1)) throw new UsageError(`--background values must be in [0, 1], got ${JSON.stringify(v)}`);
        opt.background = bg as [number, number, number];
        break;
      }
      case '--frames':
        opt.frames = positiveInt('--frames', value(), 100000);
        break;
      case '--rotate':
        opt.rotate = finite('--rotate', value());
        break;
      case '--threads':
        opt.threads = positiveInt('--threads', value(), 64);
        break;
      default:
        throw new UsageError(`unknown option ${a}; try "zsweep --help"`);
    }
  }
  if (positional.length === 0) throw new UsageError('render needs a MESH file');
  if (positional.length > 1) throw new UsageError(`unexpected argument ${JSON.stringify(positional[1])}`);
  for (const [key, flag] of [
    ['tf', '--tf'],
    ['camera', '--camera'],
    ['width', '--size'],
    ['out', '--out'],
  ] as const) {
    if (opt[key] === undefined) throw new UsageError(`render needs ${flag}`);
  }
  if (opt.rotate !== undefined && opt.frames === undefined) {
    throw new UsageError('--rotate needs --frames N (N > 1) to have an effect');
  }
  return {
    command: 'render',
    mesh: positional[0],
    tf: opt.tf!,
    camera: opt.camera!,
    width: opt.width!,
    height: opt.height!,
    out: opt.out!,
    integrator: opt.integrator ?? 'exact',
    background: opt.background ?? [0, 0, 0],
    scalar: opt.scalar,
    frames: opt.frames ?? 1,
    rotate: opt.rotate ?? 0,
    threads: opt.threads ?? 1,
    stats: opt.stats,
  };
}
