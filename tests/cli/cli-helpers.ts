/** Running the built command line as a user does (node bin/zsweep.js), for the CLI tests. */
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { PNG } from 'pngjs';

export const REPO = new URL('../../', import.meta.url).pathname;
export const BIN = join(REPO, 'bin/zsweep.js');
export const SPX = join(REPO, 'public/data/spx.off');

export interface Run {
  status: number | null;
  stdout: string;
  stderr: string;
  /** The child's peak resident memory in kB (node's process.resourceUsage().maxRSS at exit). */
  maxRssKb?: number;
}

/** Prints the peak RSS on stderr as the process exits (a data: URL module given to --import). */
const RSS_HOOK = `data:text/javascript,process.on('exit',()=>process.stderr.write('maxrss '+process.resourceUsage().maxRSS+'\\n'))`;

/** Runs zsweep with `args` in `cwd`; `timeoutMs` kills it (status null) if it runs longer. */
export function run(cwd: string, args: string[], opts: { timeoutMs?: number; rss?: boolean } = {}): Run {
  const node = opts.rss ? ['--import', RSS_HOOK, BIN] : [BIN];
  const p = spawnSync(process.execPath, [...node, ...args], { cwd, encoding: 'utf8', timeout: opts.timeoutMs ?? 60_000 });
  let stderr = p.stderr;
  let maxRssKb: number | undefined;
  if (opts.rss) {
    const m = /^maxrss (\d+)\n/m.exec(stderr);
    maxRssKb = m ? Number(m[1]) : undefined;
    stderr = stderr.replace(/^maxrss \d+\n/m, '');
  }
  return { status: p.status, stdout: p.stdout, stderr, maxRssKb };
}

/** stderr's lines, without the "warning:" lines. */
export function errorLines(stderr: string): string[] {
  return stderr.split('\n').filter((l) => l.length > 0 && !l.startsWith('warning: '));
}

export function readPng(path: string): PNG {
  return PNG.sync.read(readFileSync(path));
}

/** Pixels brighter than a dark grey: 0 for a blank image. */
export function litPixels(png: PNG): number {
  let lit = 0;
  for (let i = 0; i < png.data.length; i += 4) if (png.data[i] + png.data[i + 1] + png.data[i + 2] > 30) lit++;
  return lit;
}
